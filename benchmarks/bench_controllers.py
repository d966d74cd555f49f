"""Speed of every compared controller in the compiled servo loop, and of ``compare --json``.

1. one 10 s run at 1 kHz (friction, quantization and seeded noise on: the Figure 4 setting)
   per controller of :data:`npid_lib.experiments.controllers.CONTROLLER_NAMES` and per
   near-zero-error remedy [each <= 3 ms median]: wall-clock median and minimum, and the median
   CPU time of the process (the cores are shared; the target is checked on CPU time);
2. ``python -m npid_lib compare --json`` in a fresh process (the simulator loaded from the
   numba cache) [<= 60 s].

Run: ``.venv/bin/python benchmarks/bench_controllers.py``. The last line prints the ratio of
the slowest controller's run time to the 3 ms target.
"""
from __future__ import annotations

import os
import statistics
import subprocess
import sys
import time
from dataclasses import replace

from npid_lib.experiments.controllers import CONTROLLER_NAMES, controller
from npid_lib.servo.controller import ControllerParams
from npid_lib.servo.loop import simulate

TARGET_S = 3e-3
REMEDIES = {"dead_zone_e": 0.00295, "dead_zone_q1": 0.006, "hysteresis_q1": 0.006, "q0_growth_error": 0.00295}


def median_times(fn, repeat: int) -> tuple[float, float, float]:
    """Median wall time, minimum wall time and median CPU time of this process [s].

    The machine's cores are shared: the wall-clock median includes time the process waited
    for a core; the CPU time (``time.process_time``) counts only the work of the run.
    """
    wall, cpu = [], []
    for _ in range(repeat):
        t0, c0 = time.perf_counter(), time.process_time()
        fn()
        wall.append(time.perf_counter() - t0)
        cpu.append(time.process_time() - c0)
    return statistics.median(wall), min(wall), statistics.median(cpu)


def main() -> None:
    print(f"machine: {os.cpu_count()} cores (shared); one 10 s run at 1 kHz, friction + quantization + noise")
    ctrls = {n: controller(n) for n in CONTROLLER_NAMES}
    ctrls.update({f"smoothed_eqn35 + {k}": replace(ControllerParams(m1=5.0), **{k: v}) for k, v in REMEDIES.items()})
    worst = 0.0
    for name, c in ctrls.items():
        kw = dict(freq=1.0, amplitude=0.2, duration=10.0, noise=True, seed=0, controller=c)
        simulate(**kw)
        wall, best, cpu = median_times(lambda: simulate(**kw), 201)
        worst = max(worst, cpu)
        print(f"{name:<40s} wall median {wall * 1e3:5.2f} ms, min {best * 1e3:5.2f} ms, CPU median "
              f"{cpu * 1e3:5.2f} ms  [target <= 3 ms: {'met' if cpu <= TARGET_S else 'MISSED'}]")
    t0 = time.perf_counter()
    p = subprocess.run([sys.executable, "-m", "npid_lib", "compare", "--json"], capture_output=True, text=True)
    wall = time.perf_counter() - t0
    if p.returncode:
        raise SystemExit(p.stderr)
    print(f"compare --json in a fresh process: {wall:.1f} s  [target <= 60 s: {'met' if wall <= 60 else 'MISSED'}]")
    print(f"slowest controller run (CPU median) / 3 ms target: {worst / TARGET_S:.2f}")


if __name__ == "__main__":
    main()
