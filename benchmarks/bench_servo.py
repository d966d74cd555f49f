"""Speed of the simulated SRV-02B servo loop (issue targets in brackets).

1. one 10 s run at 1 kHz sampling, friction and quantization on [<= 10 ms median];
2. the Figure 5 grid, 15 frequencies x m1 in {0, 1, 2, 5}, 10 s runs [<= 1 s];
3. against python-control's discrete-time ``nlsys`` + ``input_output_response`` running the
   identical sampled NPID loop (friction off, ideal sensors, m1 = 5) [>= 40 x faster], with
   the two outputs shown to agree.

Run: ``.venv/bin/python benchmarks/bench_servo.py``. The last line prints the ratio.
"""
from __future__ import annotations

import math
import os
import statistics
import time

import control
import numpy as np

from npid_lib.servo.controller import ControllerParams
from npid_lib.servo.loop import simulate, simulate_batch
from npid_lib.paper.srv02b import state_space


def median_time(fn, repeat: int) -> float:
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def peer_system(ts: float, ctrl: ControllerParams) -> control.NonlinearIOSystem:
    """The sampled NPID loop as a discrete-time python-control nlsys.

    State [ydot, y, int y, int e, q1f]; inputs [ydot_d, y_d]; outputs [y, u]. The plant is
    the exact ZOH discretisation of Eqn (33) (c2d), so without friction it is the same
    sampled loop as :func:`npid_lib.simulate.simulate`.
    """
    pd = control.c2d(state_space(), ts, method="zoh")
    Ad, Bd = np.asarray(pd.A), np.asarray(pd.B).ravel()
    K0, K1, Q, _ = ctrl.arrays()  # x_scale is (1, 1, 1) here
    alpha = ctrl.alpha(ts)
    m1, q0, u_max = ctrl.m1, ctrl.q0, 10.0

    def law(x, r):
        xe = np.array([r[0] - x[0], r[1] - x[1], x[3]])
        nrm = math.sqrt(xe @ xe)
        q1 = (xe @ Q @ xe) / nrm if nrm > 0 else 0.0
        q1f = x[4] + alpha * (q1 - x[4])
        k1 = m1 * q1f / (q1f + q0) if q1f > 0 else 0.0
        u = min(max((K0 + k1 * K1) @ xe, -u_max), u_max)
        return u, q1f, xe[1]

    def updfcn(t, x, r, params):
        u, q1f, e = law(x, r)
        xp = Ad @ x[:3] + Bd * u
        return np.array([xp[0], xp[1], xp[2], x[3] + ts * e, q1f])

    def outfcn(t, x, r, params):
        u, _, _ = law(x, r)
        return np.array([x[1], u])

    return control.nlsys(updfcn, outfcn, inputs=2, outputs=2, states=5, dt=ts, name="npid_loop")


def main() -> None:
    print(f"machine: {os.cpu_count()} cores; numba-compiled loop, exact piecewise stick-slip plant")
    simulate(freq=2.0, m1=5.0)  # load the compiled loop from the cache (or compile it)
    simulate_batch(freq=[1.0], m1=[0.0])

    t_run = median_time(lambda: simulate(freq=2.0, m1=5.0, duration=10.0, ts=1e-3), 101)
    print(f"one 10 s run at 1 kHz (10,000 samples, friction + quantization, m1 = 5): "
          f"median {t_run * 1e3:.2f} ms  [target <= 10 ms: {'met' if t_run <= 0.010 else 'MISSED'}]")

    freqs = [float(w) for w in range(1, 16)]
    t_grid = median_time(lambda: simulate_batch(m1=[0.0, 1.0, 2.0, 5.0], freq=freqs, duration=10.0), 7)
    print(f"Figure 5 grid (15 frequencies x 4 m1 = 60 runs of 10 s at 1 kHz): "
          f"median {t_grid:.3f} s  [target <= 1 s: {'met' if t_grid <= 1.0 else 'MISSED'}]")

    ts, duration = 1e-3, 10.0
    ctrl = ControllerParams(m1=5.0)
    ours = simulate(freq=5.0, m1=5.0, duration=duration, ts=ts, friction=False, quantization=False)
    sys = peer_system(ts, ctrl)
    U = np.vstack([ours.ydot_d, ours.y_d])
    peer = control.input_output_response(sys, ours.t, U, X0=np.zeros(5))
    y_peer, u_peer = peer.outputs
    dy, du = np.max(np.abs(ours.y - y_peer)), np.max(np.abs(ours.u - u_peer))
    print(f"agreement with python-control nlsys on the identical loop (friction off, ideal sensors, m1 = 5, "
          f"5 rad/s): max |dy| = {dy:.2e} rad, max |du| = {du:.2e} V")
    if dy > 1e-9 or du > 1e-7:
        raise SystemExit("the two simulations disagree")
    t_ours = median_time(lambda: simulate(freq=5.0, m1=5.0, duration=duration, ts=ts, friction=False,
                                          quantization=False), 101)
    t_peer = median_time(lambda: control.input_output_response(sys, ours.t, U, X0=np.zeros(5)), 3)
    print(f"10 s run, friction off: npid_lib.simulate median {t_ours * 1e3:.2f} ms; "
          f"python-control nlsys + input_output_response median {t_peer * 1e3:.0f} ms")
    ratio = t_peer / t_ours
    print(f"speed-up over python-control nlsys: {ratio:.0f}x  [target >= 40x: {'met' if ratio >= 40 else 'MISSED'}]")


if __name__ == "__main__":
    main()
