"""Time ``python -m npid_lib reproduce`` against its 30 s budget, and the Figure 5 grid alone.

Runs the command three times in fresh processes (the first may include numba compilation
when the cache is cold), each into a new temporary folder, and prints the times. The last
line prints the ratio of the slowest run to the 30 s budget (< 1 meets it).
"""
from __future__ import annotations

import subprocess
import sys
import tempfile
import time
from pathlib import Path

BUDGET_S = 30.0


def time_command() -> float:
    with tempfile.TemporaryDirectory() as d:
        t0 = time.perf_counter()
        subprocess.run([sys.executable, "-m", "npid_lib", "reproduce", "--out", str(Path(d) / "out"), "--quiet"],
                       check=True, capture_output=True)
        return time.perf_counter() - t0


def time_sweep(repeats: int = 5) -> float:
    from npid_lib.experiments import figure5_sweep

    figure5_sweep()  # compile / load the cache
    t0 = time.perf_counter()
    for _ in range(repeats):
        figure5_sweep()
    return (time.perf_counter() - t0) / repeats


def main() -> None:
    runs = [time_command() for _ in range(3)]
    for i, t in enumerate(runs, 1):
        print(f"reproduce run {i}: {t:.2f} s")
    print(f"Figure 5 grid (15 frequencies x 4 m1, 10 s runs at 1 kHz): {time_sweep() * 1e3:.1f} ms")
    print(f"slowest reproduce / 30 s budget: {max(runs) / BUDGET_S:.3f}")


if __name__ == "__main__":
    main()
