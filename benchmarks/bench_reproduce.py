"""Time ``python -m npid_lib reproduce`` against its 30 s budget, and the Figure 5 grid alone.

Runs the command once with an empty numba cache (as in a fresh clone: the compiled loop is
built first), then three times with the cache warm, each in a fresh process into a new
temporary folder, and prints the times. The last line prints the ratio of the slowest warm
run to the 30 s budget (< 1 meets it).
"""
from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

BUDGET_S = 30.0


def time_command(cold: bool = False) -> float:
    with tempfile.TemporaryDirectory() as d:
        env = dict(os.environ)
        if cold:
            env["NUMBA_CACHE_DIR"] = str(Path(d) / "numba-cache")
        t0 = time.perf_counter()
        subprocess.run([sys.executable, "-m", "npid_lib", "reproduce", "--out", str(Path(d) / "out"), "--quiet"],
                       check=True, capture_output=True, env=env)
        return time.perf_counter() - t0


def time_sweep(repeats: int = 5) -> float:
    from npid_lib.experiments.figures5_7 import figure5_sweep

    figure5_sweep()  # compile / load the cache
    t0 = time.perf_counter()
    for _ in range(repeats):
        figure5_sweep()
    return (time.perf_counter() - t0) / repeats


def main() -> None:
    cold = time_command(cold=True)
    print(f"reproduce, empty numba cache (fresh clone): {cold:.2f} s ({cold / BUDGET_S:.3f} of the budget)")
    runs = [time_command() for _ in range(3)]
    for i, t in enumerate(runs, 1):
        print(f"reproduce run {i}: {t:.2f} s")
    print(f"Figure 5 grid (15 frequencies x 4 m1, 10 s runs at 1 kHz): {time_sweep() * 1e3:.1f} ms")
    print(f"slowest warm reproduce / 30 s budget: {max(runs) / BUDGET_S:.3f}")


if __name__ == "__main__":
    main()
