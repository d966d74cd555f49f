"""Wall time of ``python -m npid_lib calibrate --json`` (issue 12) [target <= 60 s on 2 cores].

Runs the command N times in fresh processes (the numba cache of this checkout is used; a new
clone compiles the loop once, some 10-15 s of CPU more) and prints each wall time, the load
average (the cores may be shared), and on its last line the median and its ratio to the budget.

Run: ``.venv/bin/python benchmarks/bench_calibrate.py [N]``.
"""
from __future__ import annotations

import os
import statistics
import subprocess
import sys
import time

BUDGET_S = 60.0


def main(n: int = 3) -> None:
    times = []
    for i in range(n):
        t0 = time.perf_counter()
        subprocess.run([sys.executable, "-m", "npid_lib", "calibrate", "--json"], check=True, capture_output=True)
        times.append(time.perf_counter() - t0)
        print(f"run {i + 1}: {times[-1]:.1f} s (load average {os.getloadavg()[0]:.2f}, {os.cpu_count()} cores)")
    med = statistics.median(times)
    print(f"calibrate --json: median {med:.1f} s, {med / BUDGET_S:.2f} of the {BUDGET_S:.0f} s budget")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 3)
