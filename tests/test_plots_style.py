"""npid_lib.plots.style: one style, one palette, one axes helper, and every plot helper following them."""
from __future__ import annotations

import ast
import pathlib
import re
from types import SimpleNamespace

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from npid_lib.plots import experiments as pe  # noqa: E402
from npid_lib.plots import live_sweep as pls  # noqa: E402
from npid_lib.plots import sectors as plots  # noqa: E402
from npid_lib.plots import servo as plots_servo  # noqa: E402
from npid_lib.plots import style  # noqa: E402
from npid_lib.plots import theory as plots_theory  # noqa: E402


from plots_helpers import close_figures, design, rc_snapshot  # noqa: E402,F401 (fixtures)


PLOTS_DIR = pathlib.Path(plots.__file__).parent
COLOR_KEYWORDS = {"color", "colors", "c", "fc", "ec", "facecolor", "edgecolor", "mfc", "mec", "markerfacecolor",
                  "markeredgecolor", "background", "foreground"}


def _colour_literals(path):
    """(line, keyword, value) of every string constant passed as a colour keyword, or as a format string."""
    found = []
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.keyword) and node.arg in COLOR_KEYWORDS and isinstance(node.value, ast.Constant):
            if node.value.value not in ("none", None):
                found.append((node.value.lineno, node.arg, node.value.value))
        if isinstance(node, ast.Call) and getattr(node.func, "attr", "") in ("plot", "semilogy", "loglog"):
            for arg in node.args:  # "k--", "C0", "ko" format strings carry a colour
                if isinstance(arg, ast.Constant) and isinstance(arg.value, str) and any(
                        ch in arg.value for ch in "kbgrcmywC"):
                    found.append((arg.lineno, "fmt", arg.value))
        if isinstance(node, ast.Constant) and isinstance(node.value, str) and re.fullmatch(
                r"#[0-9a-fA-F]{3,8}", node.value):  # a hex colour anywhere (e.g. a module's own constant)
            found.append((node.lineno, "hex", node.value))
    return found


def test_no_plots_module_writes_a_colour_of_its_own():
    """Every colour of a role comes from plots/style.py."""
    modules = [p for p in sorted(PLOTS_DIR.glob("*.py")) if p.name not in ("style.py", "__init__.py")]
    assert {p.name for p in modules} >= {"sectors.py", "experiments.py", "servo.py", "theory.py", "live_sweep.py"}
    problems = {p.name: _colour_literals(p) for p in modules}
    assert all(not v for v in problems.values()), problems
    for p in modules:
        text = p.read_text()
        assert "rc_context(" not in text and "rcParams[" not in text, p.name  # only style.style_context


def test_palette_one_colour_per_role():
    from matplotlib.colors import to_hex

    assert style.M1_COLORS[0] == style.PID_COLOR and style.M1_COLORS[-1] == style.NPID_COLOR
    assert len(set(style.M1_COLORS)) == len(style.M1_COLORS)
    # the roles that may share a figure have distinct colours (ink is the yardstick: reference, boundary, paper)
    distinct = ["pid", "npid", "reference", "high_gain", "low_gain", "time_to_arrive", "stuck", "no_friction",
                "current", "guide", "band"]
    hexes = [to_hex(style.PALETTE[r]) for r in distinct]
    assert len(set(hexes)) == len(hexes), dict(zip(distinct, hexes))
    assert set(to_hex(c) for c in style.M1_COLORS[1:-1]).isdisjoint(hexes)
    for role in ("reference", "sector_boundary", "paper", "bound"):
        assert style.PALETTE[role] == style.INK
    # the package exports the same objects
    from npid_lib import plots as pkg

    assert pkg.NPID_COLOR is style.NPID_COLOR and pkg.style_context is style.style_context


def test_new_axes_and_new_figure():
    ax = style.new_axes()
    assert tuple(ax.figure.get_size_inches()) == tuple(style.STYLE["figure.figsize"])
    assert style.new_axes(ax) is ax
    fig = plt.figure(figsize=(3, 2))
    axes = style.new_axes(fig=fig, nrows=2, sharex=True)
    assert len(axes) == 2 and all(a.figure is fig for a in axes)
    assert style.new_figure(fig) is fig
    assert style.new_figure(figsize=(4, 3), layout="constrained").get_layout_engine() is not None


def _fake_runs():
    t = np.linspace(0.0, 10.0, 1001)
    def run(m1):
        return SimpleNamespace(t=t, y_d=0.2 * np.sin(t), y=0.19 * np.sin(t), e=0.01 * np.sin(t), u=np.cos(t),
                               k1=m1 * (np.sin(t) > 0), controller=SimpleNamespace(m1=m1))
    return SimpleNamespace(pid=run(0.0), npid=run(5.0), settings={"noise": False}, amplitude=0.2, freq=1.0)


def _fake_sweep():
    f = np.arange(1.0, 16.0)
    m1 = np.array([0.0, 1.0, 2.0, 5.0])
    grid = np.outer(1 + m1, f) * 1e-3
    return SimpleNamespace(frequency_rad_s=f, m1=m1, rms_error_rad=grid, rms_command_V=grid * 1e3,
                           max_command_V=grid * 2e3, reduction_db=np.outer(m1, np.ones_like(f)),
                           proportional_db=20 * np.log10(1 + m1), settings={"amplitude": 0.2})


def _is_artist(a):
    from matplotlib.artist import Artist
    from matplotlib.container import Container

    return isinstance(a, (Artist, Container))


def test_every_helper_returns_a_list_of_its_artists():
    runs, sweep = _fake_runs(), _fake_sweep()
    rmap = SimpleNamespace(m1=sweep.m1, values=sweep.frequency_rad_s, residual_rad=sweep.rms_error_rad,
                           residual_no_friction_rad=sweep.rms_error_rad / 2, parameter="frequency", unit="rad/s")
    t2 = SimpleNamespace(m1=sweep.m1, paper_residual_rad=np.ones(4) * 1e-3, residual_rad=np.ones(4) * 1e-3,
                         residual_no_friction_rad=np.ones(4) * 5e-4, amplitude=0.2, freq=1.0)
    fig, ax = plt.subplots()
    sim = SimpleNamespace(t=runs.pid.t, e=runs.pid.e, k_p=1 + runs.npid.k1, crossing_energies=np.array([1.0, 0.5]))
    calls = {
        "figure4": lambda: pe.figure4(runs),
        "figure5": lambda: pe.figure5(sweep),
        "figure6": lambda: pe.figure6(sweep, ratio_ax=plt.subplots()[1]),
        "figure7": lambda: pe.figure7(sweep),
        "residual_map": lambda: pe.residual_map(rmap),
        "table2_bars": lambda: pe.table2_bars(t2),
        "plot_signals": lambda: plots_servo.plot_signals(runs.pid.t, {"y": runs.pid.y}),
        "plot_phase_response": lambda: plots_theory.plot_phase_response(sim),
        "plot_half_cycle_energy": lambda: plots_theory.plot_half_cycle_energy(sim),
        "plot_lyapunov": lambda: plots_theory.plot_lyapunov(sim.t, 1 + sim.t),
        "plot_error_norm": lambda: plots_theory.plot_error_norm(sim.t, 1 + sim.t, x_bar=2.0, ultimate=3.0),
        "plot_curves": lambda: plots_theory.plot_curves(sim.t, [sim.e], ["e"], ax=ax, marks=[(1.0, 0.0, "p")]),
    }
    before = rc_snapshot()
    for name, call in calls.items():
        out = call()
        assert isinstance(out, list) and out, name
        assert all(_is_artist(a) for a in out), (name, [type(a) for a in out if not _is_artist(a)])
    assert rc_snapshot() == before


def test_figures_draw_in_the_palette():
    from matplotlib.colors import same_color

    out = pe.figure4(_fake_runs())
    by_label = {ln.get_label(): ln for ln in out}
    assert same_color(by_label["PID ($m_1$ = 0)"].get_color(), style.PID_COLOR)
    assert same_color(by_label["NPID ($m_1$ = 5)"].get_color(), style.NPID_COLOR)
    assert same_color(by_label["reference $y_d$"].get_color(), style.REFERENCE_COLOR)
    lines = pe.figure7(_fake_sweep())
    assert [ln.get_color() for ln in lines[:4]] == list(style.M1_COLORS)
    bars = pe.table2_bars(SimpleNamespace(m1=np.arange(4.0), paper_residual_rad=np.ones(4), residual_rad=np.ones(4),
                                          residual_no_friction_rad=np.ones(4), amplitude=0.2, freq=1.0))
    colours = [b.patches[0].get_facecolor() for b in bars]
    for got, want in zip(colours, (style.PAPER_COLOR, style.NPID_COLOR, style.NO_FRICTION_COLOR)):
        assert same_color(got, want)


def test_sector_panel_in_the_palette(design):
    from matplotlib.colors import same_color

    art = plots.plot_sectors(design)
    line = next(ln for ln in art.lines if ln.get_visible())
    assert same_color(line.get_color(), style.TIME_TO_ARRIVE_COLOR)
    cmap = art.region.get_cmap()
    assert same_color(cmap(1.0), style.HIGH_GAIN_COLOR) and same_color(cmap(0.0), style.LOW_GAIN_COLOR)


def test_live_sweep_artists_follow_the_convention():
    assert isinstance(pls.LiveSweepArtists.artists, property)
    assert callable(pls.LiveSweepArtists.update)
    assert isinstance(plots.SectorArtists.artists, property) and callable(plots.SectorArtists.update)
