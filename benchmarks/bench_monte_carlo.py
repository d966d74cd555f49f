"""Throughput of the Monte Carlo over Table 1's box: 10,000 plants, serial against two worker processes.

Each plant is 4 runs (m1 = 0, 1, 2, 5) of 10 s at 1 kHz at Table 2's reference
(:func:`npid_lib.experiments.monte_carlo.simulate_plants`). Printed: plants per second serially
(in this process, one numba thread), on a pool of two spawned workers (``mc.process_pool(2)``;
with and without the pool's start-up), that the two results are identical, the machine's core
count and load average (the figures are only as good as the cores were free), the CPU time per
plant of each (which a busy machine does not change much: equal CPU per plant means the work
divides, and the wall-clock ratio then measures only how free the cores were), and on the last
line the speed-up ratio (target: near 2 on two free cores).

Run: ``.venv/bin/python benchmarks/bench_monte_carlo.py [--plants N]``.
"""
from __future__ import annotations

import argparse
import os
import resource
import time

import numpy as np

from npid_lib.experiments import monte_carlo as mc


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n", 1)[0])
    parser.add_argument("--plants", type=int, default=10_000)
    parser.add_argument("--workers", type=int, default=2)
    args = parser.parse_args()
    plants = mc.sample_plants(args.plants, seed=0, distribution="uniform")
    mc.warm_up()  # compile or load the simulator before timing
    print(f"{args.plants} plants x 4 runs of 10 s at 1 kHz; {os.cpu_count()} cores, "
          f"load average before {os.getloadavg()[0]:.2f}")

    t0, c0 = time.perf_counter(), time.process_time()
    serial = mc.simulate_plants(plants)
    t_serial, c_serial = time.perf_counter() - t0, time.process_time() - c0
    print(f"serial      {t_serial:8.2f} s  {args.plants / t_serial:8.1f} plants/s  "
          f"(CPU {1e3 * c_serial / args.plants:.2f} ms per plant)")

    t0 = time.perf_counter()
    with mc.process_pool(args.workers) as pool:
        t1 = time.perf_counter()
        pool.submit(int, 0).result()  # one round trip: the workers are up
        t2 = time.perf_counter()
        parallel = mc.simulate_plants(plants, executor=pool)
        t3 = time.perf_counter()
    total = t3 - t0
    children = resource.getrusage(resource.RUSAGE_CHILDREN)
    c_workers = children.ru_utime + children.ru_stime  # the workers, reaped at the pool's shutdown
    print(f"{args.workers} workers   {total:8.2f} s  {args.plants / total:8.1f} plants/s (with the pool's start-up "
          f"{t2 - t0:.2f} s); {args.plants / (t3 - t2):.1f} plants/s once started (workers' CPU "
          f"{1e3 * c_workers / args.plants:.2f} ms per plant, start-up included)")
    same = all(np.array_equal(parallel.metrics[k], serial.metrics[k]) for k in serial.metrics)
    print(f"results identical: {same}; load average after {os.getloadavg()[0]:.2f}")
    print(f"speed-up {args.workers} workers / serial: {t_serial / total:.2f} x "
          f"(steady state {t_serial / (t3 - t2):.2f} x)")


if __name__ == "__main__":
    main()
