"""The sector explorer dashboard, built headless (no browser): controls drive figure and readout."""
from __future__ import annotations

import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from npid_lib import widgets  # noqa: E402


@pytest.fixture
def explorer():
    return widgets.sector_explorer(num=101, n_samples=5000)


def _mask(ex):
    return np.asarray(ex.panel.region.get_array()).copy()


def test_builds_with_paper_defaults(explorer):
    text = explorer.readout.value
    assert "CPB = 0.5658" in text and "holds" in text
    assert "time to arrive (int e = 0): 0.3242 s" in text
    assert "0.9002 exact" in text and "Monte Carlo" in text and "N = 5000" in text
    assert explorer.error is None and explorer.message.layout.display == "none"
    assert explorer.n_updates == 1
    nbagg = sys.modules["ipympl.backend_nbagg"]
    assert isinstance(explorer.canvas, nbagg.Canvas)
    assert explorer.canvas in explorer.children[1].children
    assert set(explorer.controls) == {"q_edot", "q_e", "q_int", "k1_edot", "k1_e", "k1_int", "int_e"}


def test_figure_is_not_a_pyplot_figure(explorer):
    assert all(plt.figure(n) is not explorer.figure for n in plt.get_fignums())


def test_int_e_changes_figure_in_place(explorer):
    image, before = explorer.panel.region, _mask(explorer)
    explorer.controls["int_e"].value = -15.0
    assert explorer.panel.region is image
    assert np.any(_mask(explorer) != before)
    assert "slice int e = -15 rad s" in explorer.readout.value
    assert explorer.n_updates == 2


def test_q_l_changes_cpb_and_line(explorer):
    before_text, before = explorer.readout.value, _mask(explorer)
    explorer.controls["q_edot"].value = 100.0
    text = explorer.readout.value
    assert text != before_text and "CPB = 0.5658" not in text
    assert "Q_L = diag(100, 1, 1)" in text
    assert np.any(_mask(explorer) != before)
    line = next(ln for ln in explorer.panel.lines if ln.get_visible())
    e, edot = line.get_data()
    d = explorer.design_for(explorer.values())
    np.testing.assert_allclose(np.asarray(edot), -np.asarray(e) / d.time_to_arrive()[0])


def test_negative_k1_position_breaks_friction_compensation(explorer):
    explorer.controls["k1_e"].value = -33.33
    assert "rest axis edot = 0, e != 0 in the sector for this K1: no" in explorer.readout.value


def test_invalid_k1_shows_a_message_and_recovers(explorer):
    explorer.controls["k1_e"].value = 0.0  # K1 = [0, 0, 0]
    assert explorer.error is not None and "K1" in explorer.error
    assert "Invalid setting" in explorer.message.value and explorer.message.layout.display == "block"
    n = explorer.n_updates
    explorer.controls["k1_e"].value = 10.0
    assert explorer.error is None and explorer.message.layout.display == "none"
    assert explorer.n_updates == n + 1


def test_dashboard_pattern_is_reusable():
    """A second dashboard needs only controls and render(); ValueError becomes a message."""
    import ipywidgets

    class Demo(widgets.Dashboard):
        def __init__(self):
            super().__init__({"a": ipywidgets.FloatSlider(value=1.0, min=-2, max=2)}, "demo", figsize=(3, 2))
            self.ax = self.figure.add_subplot()
            (self.line,) = self.ax.plot([0, 1], [0, 1])
            self.refresh()

        def render(self, values):
            if values["a"] < 0:
                raise ValueError(f"a: expected >= 0, got {values['a']}")
            self.line.set_ydata([0, values["a"]])
            self.set_readout([f"a = {values['a']:.2f}"])

    demo = Demo()
    assert "a = 1.00" in demo.readout.value
    demo.controls["a"].value = 0.5
    assert list(demo.line.get_ydata()) == [0, 0.5] and "a = 0.50" in demo.readout.value
    demo.controls["a"].value = -1.0
    assert demo.error == "a: expected >= 0, got -1.0"
    assert "a: expected &gt;= 0" in demo.message.value  # shown HTML-escaped


def test_import_leaves_the_backend_and_figures_alone():
    code = (
        "import matplotlib; matplotlib.use('agg'); import matplotlib.pyplot as plt\n"
        "fig = plt.figure()\n"
        "import npid_lib.widgets as w; ex = w.sector_explorer(num=21, n_samples=200)\n"
        "assert plt.get_backend().lower() == 'agg', plt.get_backend()\n"
        "assert plt.get_fignums() == [1], plt.get_fignums()\n"
        "print('ok')\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "ok"


def test_readout_key_uses_the_palette(explorer):
    from npid_lib.plots import style

    text = explorer.readout.value
    assert f"background:{style.HIGH_GAIN_COLOR}" in text
    assert f"color:{style.TIME_TO_ARRIVE_COLOR}" in text


def test_package_layout():
    """One module per dashboard, none named like an exported function, imports only at the top."""
    import ast
    import pathlib

    import npid_lib.widgets as pkg

    assert set(pkg.__all__) == {"sector_explorer", "live_sweep", "SectorExplorer", "LiveSweepDashboard",
                                "Dashboard", "ipympl_figure", "with_snapshot"}
    folder = pathlib.Path(pkg.__file__).parent
    names = {p.stem for p in folder.glob("*.py")}
    # snapshot: a dashboard displayed with its figure stored (notebooks 12 and 13)
    assert names == {"__init__", "base", "sector_dashboard", "sweep_dashboard", "snapshot"}
    assert not names & set(pkg.__all__)
    assert callable(pkg.live_sweep) and callable(pkg.sector_explorer)  # not shadowed by a module
    for path in sorted(folder.glob("*.py")) + sorted((folder.parent / "plots").glob("*.py")):
        text = path.read_text()
        assert len(text.splitlines()) <= 400, path.name
        body = ast.parse(text).body
        kinds = [isinstance(n, (ast.Import, ast.ImportFrom)) for n in body]
        first_other = next((i for i, (n, k) in enumerate(zip(body, kinds))
                            if not k and not (i == 0 and isinstance(n, ast.Expr))), len(body))
        assert not any(kinds[first_other:]), f"{path.name}: an import after the first statement"
