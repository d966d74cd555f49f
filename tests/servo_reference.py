"""Independent reference for the servo tests: one held-input interval of the Coulomb plant.

scipy's solve_ivp (DOP853, rtol 1e-12) with an event at each velocity zero crossing, deciding
stick or reverse there; it shares no code with npid_lib.servo's closed-form propagation.
"""
from __future__ import annotations

import math

from scipy.integrate import solve_ivp


def reference_interval(x, u, h, fc, fs, a, b):
    """Propagate x = (v, y, int y) over h [s] with the input u [V] held.

    fc, fs: Coulomb and static friction levels [V]; a [1/s], b [rad/(V s^2)]: the plant.
    """
    v, y, iy = x
    t = 0.0
    while t < h:
        if v == 0.0:
            if abs(u) <= fs:
                return 0.0, y, iy + y * (h - t)
            s = math.copysign(1.0, u)
        else:
            s = math.copysign(1.0, v)

        def rhs(_t, z, s=s):
            return [-a * z[0] + b * (u - s * fc), z[0], z[1]]

        def zero(_t, z):
            return z[0]

        zero.terminal, zero.direction = True, -s
        sol = solve_ivp(rhs, (t, h), [v, y, iy], method="DOP853", rtol=1e-12, atol=1e-14, events=zero)
        v, y, iy = sol.y[:, -1]
        if sol.status == 1:  # crossed zero: at rest, decide at the next pass of the loop
            t, v = sol.t_events[0][0], 0.0
        else:
            t = h
    return v, y, iy
