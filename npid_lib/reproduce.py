"""Regenerate Section 6's results (Figures 4-8, Table 2) from the simulated servo into a folder.

``reproduce(out)`` runs the experiments of :mod:`npid_lib.experiments` and writes, into ``out``:

* figures as PNG and SVG: ``figure4``, ``figure5``, ``figure6``, ``figure7``, ``figure8``
  (Figure 8 through :func:`npid_lib.plots.plot_sectors`), ``table2`` (bars) and
  ``table2_frequency`` (the residual against the reference frequency);
* tables as CSV and JSON: ``figure4`` (summary of the two runs and the chatter sources),
  ``figure5`` (the Figure 5-7 grid: ``frequency_rad_s``, ``m1``, ``rms_error_rad``,
  ``rms_command_V``, ``max_command_V`` as lists per m1 of lists per frequency, plus
  ``reduction_db`` and ``residual_rad``), ``figure5_comparison`` (the paper's statements
  beside ours), ``table2`` (``m1``, ``residual_rad``, ``paper_residual_rad``,
  ``residual_no_friction_rad``, plus the reference used), ``table2_frequency``,
  ``table2_amplitude`` and ``sensitivity``.

Figures are drawn on ``matplotlib.figure.Figure`` objects (Agg canvas, no pyplot), so the
command never touches the interactive backend. SVG files are reproducible: a fixed
``svg.hashsalt`` and no date in the metadata. Progress goes to stderr as a tqdm bar, the step
just finished after the count.

Every file is written whole or not at all: to a hidden temporary name in the same folder
(``.figure4.svg.<pid>.part``), renamed over the final name (``os.replace``) only once complete.
An interrupted or failed run leaves only complete files, and its exception carries a note
(PEP 678) listing the files this run did not write (:data:`STEP_FILES` names them per step).
"""
from __future__ import annotations

import contextlib
import csv
import json
import os
import sys
from pathlib import Path
from typing import Callable, Iterator, TextIO

from tqdm import tqdm

import numpy as np

from . import _checks
from . import experiments as ex

#: Salt for SVG element ids, so that SVG files do not change between runs.
SVG_HASHSALT = "npid-notebooks"


# ===================================================================== writers
def check_out_dir(out) -> Path:
    """Create ``out`` (and parents) if needed and check it is a writable folder.

    Raises
    ------
    ValueError
        Naming ``--out`` when ``out`` is empty, is a file, cannot be created (a name too long,
        no permission), or is not writable.
    """
    if isinstance(out, str) and not out:
        raise ValueError("--out: expected a folder name, got an empty string")
    if not isinstance(out, (str, os.PathLike)):
        raise ValueError(f"--out: expected a folder name, got {_checks.short(out)}")
    path = Path(out)
    try:
        if path.exists() and not path.is_dir():
            raise ValueError(f"--out: expected a folder, got the existing file {str(path)!r}")
        path.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise ValueError(f"--out: cannot create folder {str(path)!r} ({exc.strerror or exc})") from None
    if not os.access(path, os.W_OK | os.X_OK):
        raise ValueError(f"--out: folder {str(path)!r} is not writable")
    probe = path / ".npid-write-test"
    try:
        probe.write_text("")
        probe.unlink()
    except OSError as exc:
        raise ValueError(f"--out: folder {str(path)!r} is not writable ({exc.strerror or exc})") from None
    return path


#: Files completed by the running :func:`reproduce` (what an interrupted run did write).
_written: list[Path] = []


@contextlib.contextmanager
def atomic_path(path: Path) -> Iterator[Path]:
    """A temporary name beside ``path`` to write to; renamed to ``path`` when the block completes.

    On any exception (a full disk, KeyboardInterrupt) the temporary file is removed and
    ``path`` is left as it was. An OSError is raised again naming ``path`` itself.
    """
    path = Path(path)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.part")
    try:
        yield tmp
        os.replace(tmp, path)
    except BaseException as exc:
        with contextlib.suppress(OSError):
            tmp.unlink()
        if isinstance(exc, OSError):
            raise OSError(exc.errno, exc.strerror or str(exc), str(path)) from None
        raise
    _written.append(path)


def _plain(value):
    """JSON-ready copy: numpy arrays and scalars as lists and floats."""
    if isinstance(value, dict):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if isinstance(value, np.ndarray):
        return _plain(value.tolist())
    if isinstance(value, (np.floating, float)):
        return None if not np.isfinite(value) else float(value)
    if isinstance(value, (np.integer,)):
        return int(value)
    return value


def write_json(path: Path, data: dict) -> Path:
    """Write ``data`` as indented JSON (numpy converted; NaN as null), whole or not at all."""
    text = json.dumps(_plain(data), indent=2, allow_nan=False) + "\n"
    with atomic_path(path) as tmp:
        tmp.write_text(text)
    return path


def write_csv(path: Path, header: list[str], rows: list[list]) -> Path:
    """Write one header line and the rows (floats with 6 significant figures), whole or not at all."""
    with atomic_path(path) as tmp, tmp.open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(header)
        for row in rows:
            w.writerow([f"{v:.6g}" if isinstance(v, (float, np.floating)) else v for v in row])
    return path


def save_figure(fig, stem: Path) -> list[Path]:
    """Save a Figure as ``stem.png`` and a reproducible ``stem.svg``, each whole or not at all."""
    import matplotlib as mpl

    png, svg = stem.with_suffix(".png"), stem.with_suffix(".svg")
    with atomic_path(png) as tmp:
        fig.savefig(tmp, format="png", dpi=100, bbox_inches="tight", metadata={"Software": None})
    with mpl.rc_context({"svg.hashsalt": SVG_HASHSALT}), atomic_path(svg) as tmp:
        fig.savefig(tmp, format="svg", bbox_inches="tight", metadata={"Date": None, "Creator": None})
    return [png, svg]


def _figure(figsize):
    from matplotlib.figure import Figure

    return Figure(figsize=figsize)


# ===================================================================== the steps
def _figure4_step(out: Path, store: dict) -> list[Path]:
    from .plots import experiments as pe

    runs = ex.figure4_runs(settings=store["settings"])
    fig = _figure((8.0, 8.2))
    pe.figure4(runs, fig=fig)
    files = save_figure(fig, out / "figure4")
    keys = list(runs.summary["pid"])
    summary = {"model": store["model"], "frequency_rad_s": runs.freq, "amplitude_rad": runs.amplitude, "m1": runs.settings["m1"],
               "noise": runs.settings["noise"], "window_start_s": runs.window_start_s,
               "pid": runs.summary["pid"], "npid": runs.summary["npid"],
               "chatter_sources_V": {k: {"pid": v[0], "npid": v[1]} for k, v in runs.chatter_sources.items()}}
    files.append(write_json(out / "figure4.json", summary))
    rows = [[k, runs.summary["pid"][k], runs.summary["npid"][k]] for k in keys]
    rows += [[f"chatter_V ({k})", v[0], v[1]] for k, v in runs.chatter_sources.items()]
    files.append(write_csv(out / "figure4.csv", ["quantity", "pid", "npid"], rows))
    return files


def _figure5_step(out: Path, store: dict) -> list[Path]:
    sweep = ex.figure5_sweep(settings=store["settings"])
    store["sweep"] = sweep
    data = {"frequency_rad_s": sweep.frequency_rad_s, "m1": sweep.m1, "rms_error_rad": sweep.rms_error_rad,
            "rms_command_V": sweep.rms_command_V, "max_command_V": sweep.max_command_V,
            "reduction_db": sweep.reduction_db, "residual_rad": sweep.residual_rad,
            "amplitude_rad": ex.AMPLITUDE_RAD, "model": store["model"]}
    files = [write_json(out / "figure5.json", data)]
    rows = [[float(m), float(w), sweep.rms_error_rad[i, j], sweep.rms_command_V[i, j], sweep.max_command_V[i, j],
             sweep.reduction_db[i, j], sweep.residual_rad[i, j]]
            for i, m in enumerate(sweep.m1) for j, w in enumerate(sweep.frequency_rad_s)]
    files.append(write_csv(out / "figure5.csv", ["m1", "frequency_rad_s", "rms_error_rad", "rms_command_V",
                                                 "max_command_V", "reduction_db", "residual_rad"], rows))
    comp = ex.figure5_comparison(sweep)
    files.append(write_json(out / "figure5_comparison.json", {"rows": comp}))
    files.append(write_csv(out / "figure5_comparison.csv", ["statement", "paper", "ours", "source"],
                           [[r["statement"], r["paper"], r["ours"], r["source"]] for r in comp]))
    return files


def _plot_sweep_step(number: int) -> Callable:
    def step(out: Path, store: dict) -> list[Path]:
        from .plots import experiments as pe

        sweep = store["sweep"] if "sweep" in store else ex.figure5_sweep(settings=store.get("settings"))
        if number == 5:
            fig = _figure((8.4, 6.6))
            pe.figure5(sweep, fig=fig)
        else:
            fig = _figure((7.0, 4.2))
            ax = fig.add_subplot()
            (pe.figure6 if number == 6 else pe.figure7)(sweep, ax=ax)
            fig.tight_layout()
        return save_figure(fig, out / f"figure{number}")
    step.__name__ = f"figure{number}"
    return step


def _figure8_step(out: Path, store: dict) -> list[Path]:
    from .plots import sectors as plots
    from .theory.design import paper_design

    fig = _figure((7.6, 4.6))
    ax = fig.add_subplot()
    plots.plot_sectors(paper_design(), ax=ax)
    ax.set_title("Paper Figure 8: sectors of high gain, slice $\\int e$ = 0")
    fig.tight_layout()
    return save_figure(fig, out / "figure8")


def _table2_step(out: Path, store: dict) -> list[Path]:
    from .plots import experiments as pe

    t2 = ex.table2(settings=store["settings"])
    data = {"m1": t2.m1, "residual_rad": t2.residual_rad, "paper_residual_rad": t2.paper_residual_rad,
            "residual_no_friction_rad": t2.residual_no_friction_rad, "rms_error_rad": t2.rms_error_rad,
            "frequency_rad_s": t2.freq, "amplitude_rad": t2.amplitude, "model": store["model"]}
    files = [write_json(out / "table2.json", data)]
    files.append(write_csv(out / "table2.csv", ["m1", "residual_rad", "paper_residual_rad", "residual_no_friction_rad",
                                                "ratio_to_pid", "paper_ratio_to_pid"],
                           [[t2.m1[i], t2.residual_rad[i], t2.paper_residual_rad[i], t2.residual_no_friction_rad[i],
                             t2.ratio_to_pid[i], t2.paper_ratio_to_pid[i]] for i in range(t2.m1.size)]))
    fig = _figure((7.0, 3.8))
    pe.table2_bars(t2, ax=fig.add_subplot())
    fig.tight_layout()
    return files + save_figure(fig, out / "table2")


def _residual_maps_step(out: Path, store: dict) -> list[Path]:
    from .plots import experiments as pe

    files = []
    for name, rmap in (("table2_frequency", ex.table2_frequency_dependence(settings=store["settings"])),
                       ("table2_amplitude", ex.table2_amplitude_dependence(settings=store["settings"]))):
        key = f"{rmap.parameter}_{rmap.unit.replace('/', '_')}"
        files.append(write_json(out / f"{name}.json", {key: rmap.values, "m1": rmap.m1, "residual_rad": rmap.residual_rad,
                                                       "residual_no_friction_rad": rmap.residual_no_friction_rad}))
        rows = [[float(m), float(v), rmap.residual_rad[i, j], rmap.residual_no_friction_rad[i, j]]
                for i, m in enumerate(rmap.m1) for j, v in enumerate(rmap.values)]
        files.append(write_csv(out / f"{name}.csv", ["m1", key, "residual_rad", "residual_no_friction_rad"], rows))
        if rmap.parameter == "frequency":
            fig = _figure((7.0, 3.8))
            pe.residual_map(rmap, ax=fig.add_subplot())
            fig.tight_layout()
            files += save_figure(fig, out / name)
    return files


def _sensitivity_step(out: Path, store: dict) -> list[Path]:
    sens = ex.all_sensitivities(settings=store["settings"])
    data = {}
    rows = []
    for name, s in sens.items():
        data[name] = {"unit": s.unit, "values": s.values, "default": s.default, "m1": s.m1,
                      "residual_rad": s.residual_rad, "middle_band_reduction_db": s.middle_band_reduction_db,
                      "max_reduction_db": s.max_reduction_db, "command_spread": s.command_spread,
                      "low_freq_peak_ratio": s.low_freq_peak_ratio, "max_command_V": s.max_command_V}
        for i, v in enumerate(s.values):
            rows.append([name, float(v), s.unit] + [float(r) for r in s.residual_rad[i]]
                        + [float(s.middle_band_reduction_db[i, -1]), float(s.max_reduction_db[i]),
                           float(s.command_spread[i]), float(s.low_freq_peak_ratio[i]), float(s.max_command_V[i])])
    m1 = next(iter(sens.values())).m1
    header = (["parameter", "value", "unit"] + [f"residual_rad_m1_{m:g}" for m in m1]
              + [f"middle_band_reduction_db_m1_{m1[-1]:g}", "max_reduction_db", "command_spread",
                 "low_freq_peak_ratio", "max_command_V"])
    return [write_json(out / "sensitivity.json", data), write_csv(out / "sensitivity.csv", header, rows)]


#: (label, function) of every step, in order.
STEPS = (
    ("figure4", _figure4_step),
    ("figure5 sweep", _figure5_step),
    ("figure5", _plot_sweep_step(5)),
    ("figure6", _plot_sweep_step(6)),
    ("figure7", _plot_sweep_step(7)),
    ("figure8", _figure8_step),
    ("table2", _table2_step),
    ("table2 vs reference", _residual_maps_step),
    ("sensitivity", _sensitivity_step),
)

#: The files each step of :data:`STEPS` writes (28 in all), by its label.
STEP_FILES = {
    "figure4": ("figure4.png", "figure4.svg", "figure4.json", "figure4.csv"),
    "figure5 sweep": ("figure5.json", "figure5.csv", "figure5_comparison.json", "figure5_comparison.csv"),
    "figure5": ("figure5.png", "figure5.svg"),
    "figure6": ("figure6.png", "figure6.svg"),
    "figure7": ("figure7.png", "figure7.svg"),
    "figure8": ("figure8.png", "figure8.svg"),
    "table2": ("table2.json", "table2.csv", "table2.png", "table2.svg"),
    "table2 vs reference": ("table2_frequency.json", "table2_frequency.csv", "table2_frequency.png",
                            "table2_frequency.svg", "table2_amplitude.json", "table2_amplitude.csv"),
    "sensitivity": ("sensitivity.json", "sensitivity.csv"),
}


#: The models ``reproduce`` can write: the simulator's defaults (Table 1) or the calibrated servo.
MODELS = ("table1", "calibrated")


def model_settings(model: str):
    """The settings of a model of :data:`MODELS`: None (the simulator's defaults) or
    :func:`~npid_lib.experiments.calibration.calibrated_settings`; ValueError naming ``--model``."""
    if model not in MODELS:
        raise ValueError(f"--model: expected one of {', '.join(MODELS)}, got {_checks.short(model)}")
    if model == "table1":
        return None
    from .experiments.calibration import calibrated_settings

    return calibrated_settings()


def reproduce(out, progress: bool = True, stream: TextIO | None = None, model: str = "table1") -> list[Path]:
    """Run every Section 6 experiment and write its figures and tables into ``out``.

    Parameters
    ----------
    out : str or Path
        Output folder (created if missing).
    progress : bool
        Show a progress bar on ``stream``.
    stream : text stream, optional
        Where the progress goes (default ``sys.stderr``).
    model : {"table1", "calibrated"}
        The servo model every experiment runs on: the simulator's defaults (Table 1, the
        default) or the servo calibrated on PID evidence (notebook 14,
        :func:`~npid_lib.experiments.calibration.calibrated_settings`). ``figure4.json``,
        ``figure5.json`` and ``table2.json`` name it under ``model``.

    Returns
    -------
    list of Path
        Every file written.

    Raises
    ------
    ValueError
        Naming ``--out`` for a bad folder, before any work is done.
    OSError, KeyboardInterrupt, ...
        Whatever stops a run midway (a full disk names the file), with a note listing the
        files of :data:`STEP_FILES` this run did not write. Files already written are complete;
        no temporary file is left.
    """
    progress = _checks.boolean("progress", progress)
    settings = model_settings(model)
    path = check_out_dir(out)
    store: dict = {"model": model, "settings": settings}
    files: list[Path] = []
    _written.clear()
    try:
        with tqdm(total=len(STEPS), desc="reproduce", unit="step", file=sys.stderr if stream is None else stream,
                  disable=not progress, mininterval=0.0, dynamic_ncols=True) as bar:
            for label, fn in STEPS:
                files += fn(path, store)
                bar.set_postfix_str(label, refresh=False)
                bar.update(1)
    except BaseException as exc:
        expected = [name for label, _ in STEPS for name in STEP_FILES.get(label, ())]
        done = {p.name for p in _written}
        missing = [name for name in expected if name not in done]
        if missing:
            exc.add_note(f"{len(missing)} of {len(expected)} files not written by this run: {', '.join(missing)}")
        raise
    finally:
        _written.clear()
    return files
