"""Kernel-side cost of one m1 change of the live sweep dashboard (notebook 12) [target <= 50 ms].

The dashboard is built headless (no browser) exactly as ``widgets.live_sweep()`` builds it in
the notebook, with its ipympl canvas put in the state it has once a browser has connected
(``syncing_data_url = False``: frames go out as PNG diffs only). Then m1 is set
programmatically N times, sweeping up and down in the slider's 0.1 steps like a drag, and each
change is timed from the value change to the frame ready to send:

1. **dashboard update** (the target): NPID simulation (PID baseline cached), metrics, artist
   update, the redraw the dashboard makes (only the m1-dependent artists over the saved
   background, or a full draw when an axis has to rescale), and the PNG diff frame ipympl
   sends. The redraw is done at once in the kernel (not deferred by ``draw_idle``), so its
   cost is counted.
2. **simulation + forced full draw**: the same, but every change is drawn with
   ``fig.canvas.draw()`` (Agg renders the whole figure: axes, ticks, labels, legends), the cost
   of any non-m1 change apart from its m1 curve.
3. the parts: simulation alone, the m1 curve (simulate_batch over 21 m1 values, only when a
   non-m1 setting changes).

Run: ``.venv/bin/python benchmarks/bench_live_sweep.py [N]``. The last line prints the
median of (1) and its ratio to the 50 ms budget.
"""
from __future__ import annotations

import os
import statistics
import sys
import time

os.environ.setdefault("MPLBACKEND", "Agg")

import numpy as np  # noqa: E402

from npid_lib import widgets  # noqa: E402
from npid_lib.experiments.live_sweep import LiveSweep, SweepSetting  # noqa: E402

BUDGET_MS = 50.0


def stats(times_s) -> tuple[float, float]:
    """Median and 90th percentile [ms]."""
    ms = np.asarray(times_s) * 1e3
    return float(np.median(ms)), float(np.percentile(ms, 90))


def drag_values(n: int, start: float = 5.0) -> list[float]:
    """n slider values in 0.1 steps, back and forth within 2.5 of start (a drag)."""
    path, m, step = [], start, 0.1
    while len(path) < n:
        m = round(m + step, 1)
        if not 0.0 <= m <= 10.0 or abs(m - start) > 2.5 + 1e-9:
            step = -step
            m = round(m + 2 * step, 1)
        path.append(m)
    return path


def main(n: int = 60) -> None:
    dash = widgets.live_sweep()
    # the state of a canvas shown in a browser: the view has said "initialized" (frames go out
    # as PNG diffs, no data URL) and has asked for its first frame ("draw")
    dash.canvas.syncing_data_url = False
    dash.canvas.handle_event({"type": "draw"})
    if dash.n_browser_draws != 1:
        raise SystemExit("the dashboard did not see the view's first draw")
    values = drag_values(n)
    for m in values[:5]:  # warm up caches and code paths
        dash.controls["m1"].value = m + 0.05
    full0, fast0 = dash.n_full_draws, dash.n_fast_draws
    updates = []
    for m in values:
        t0 = time.perf_counter()
        dash.controls["m1"].value = m
        updates.append(time.perf_counter() - t0)
        if dash.error is not None:
            raise SystemExit(f"the dashboard reported an error: {dash.error}")
    n_full, n_fast = dash.n_full_draws - full0, dash.n_fast_draws - fast0

    # (2) every change with a forced full draw of the figure
    forced = []
    for m in values:
        t0 = time.perf_counter()
        setting = dash.setting_for(dict(dash.values(), m1=m))
        run = dash.model.run(setting)
        dash.artists.update(run, dash.model.curve(setting))
        dash.figure.canvas.draw()
        forced.append(time.perf_counter() - t0)

    # (3) parts
    model, base = LiveSweep(), SweepSetting()
    model.run(base)
    sims = []
    for m in values:
        t0 = time.perf_counter()
        model.run(base.with_m1(m))
        sims.append(time.perf_counter() - t0)
    curves = []
    for k in range(5):
        t0 = time.perf_counter()
        model.curve(SweepSetting(freq=2.0 + k))
        curves.append(time.perf_counter() - t0)

    med_u, p90_u = stats(updates)
    med_f, p90_f = stats(forced)
    med_s, p90_s = stats(sims)
    med_c, _ = stats(curves)
    w, h = dash.canvas.get_width_height(physical=True)
    print(f"live sweep, {len(values)} m1 changes in 0.1 steps between {min(values):.1f} and {max(values):.1f}; "
          f"figure {w} x {h} px; 10 s runs at 1 kHz; {os.cpu_count()} CPUs")
    print(f"simulation alone (NPID run + metrics, PID cached): median {med_s:.1f} ms, p90 {p90_s:.1f} ms")
    print(f"m1 curve (simulate_batch, {model.m1_grid.size} m1 values; non-m1 changes only): median {med_c:.0f} ms")
    print(f"simulation + forced full draw (fig.canvas.draw()): median {med_f:.1f} ms, p90 {p90_f:.1f} ms")
    print(f"dashboard update (simulation + redraw + PNG diff frame): median {med_u:.1f} ms, p90 {p90_u:.1f} ms, "
          f"max {1e3 * max(updates):.1f} ms; {n_fast} fast redraws, {n_full} full draws (axis rescaled)")
    print(f"dashboard update median {med_u:.1f} ms / budget {BUDGET_MS:.0f} ms = {med_u / BUDGET_MS:.2f} "
          f"(p90 {p90_u / BUDGET_MS:.2f})  [{'met' if med_u <= BUDGET_MS else 'MISSED'}]")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 60)
