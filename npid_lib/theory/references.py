"""Reference trajectories giving the desired state x_d = [ydot_d, y_d, int y_d] of Eqn (33).

Tracking in error coordinates (Eqns 19-20) needs every state of the reference, so each
reference returns all three exactly: a sinusoid analytically; a step with ydot_d = 0 away from
the step instant (the derivative there is an impulse, which no sampled controller sees) and
int y_d exact; a user array as its piecewise-linear interpolant, whose slope and integral are
exact for that interpolant.

This module is numerical only; it draws nothing.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import _checks


class Reference:
    """Base class: ``states(t)`` returns (ydot_d [rad/s], y_d [rad], int y_d [rad s]) at times t [s]."""

    #: Frequency [rad/s] of a periodic reference (used for the residual of Table 2), else None.
    freq: float | None = None

    def states(self, t) -> tuple[np.ndarray, np.ndarray, np.ndarray]:  # pragma: no cover - abstract
        raise NotImplementedError

    def __call__(self, t) -> np.ndarray:
        """x_d(t) as an array of shape (len(t), 3): columns ydot_d, y_d, int y_d."""
        return np.stack(self.states(t), axis=-1)


@dataclass(frozen=True)
class Sinusoid(Reference):
    """y_d = offset + amplitude sin(freq t + phase).

    Parameters
    ----------
    amplitude : float
        [rad], >= 0 (Figure 5: 0.2 rad).
    freq : float
        [rad/s], > 0 (Figure 5: 1 to 15 rad/s).
    phase : float
        [rad].
    offset : float
        [rad].
    """

    amplitude: float = 0.2
    freq: float = 1.0
    phase: float = 0.0
    offset: float = 0.0

    def __post_init__(self) -> None:
        _checks.nonnegative("amplitude", self.amplitude)
        _checks.positive("freq", self.freq)
        _checks.finite_scalar("phase", self.phase)
        _checks.finite_scalar("offset", self.offset)

    def states(self, t):
        t = np.asarray(t, dtype=float)
        A, w, p = self.amplitude, self.freq, self.phase
        ph = w * t + p
        return A * w * np.cos(ph), self.offset + A * np.sin(ph), self.offset * t + A * (np.cos(p) - np.cos(ph)) / w


@dataclass(frozen=True)
class Step(Reference):
    """y_d = initial + amplitude for t >= t0, initial before.

    Parameters
    ----------
    amplitude : float
        Step size [rad].
    t0 : float
        Step time [s], >= 0.
    initial : float
        Level before the step [rad].
    """

    amplitude: float = 0.1
    t0: float = 0.0
    initial: float = 0.0

    def __post_init__(self) -> None:
        _checks.finite_scalar("amplitude", self.amplitude)
        _checks.nonnegative("t0", self.t0)
        _checks.finite_scalar("initial", self.initial)

    def states(self, t):
        t = np.asarray(t, dtype=float)
        after = t >= self.t0
        y = self.initial + self.amplitude * after
        Y = self.initial * t + self.amplitude * np.maximum(t - self.t0, 0.0)
        return np.zeros_like(t), y, Y


class ArrayReference(Reference):
    """A user trajectory given at times ``t`` [s] with positions ``y`` [rad].

    Between the given points y_d is linear; ydot_d is its slope (or, if ``ydot`` is given, the
    linear interpolant of those values [rad/s]), and int y_d is the exact integral of the
    linear interpolant from t[0]. Outside [t[0], t[-1]] the end values are held (slope 0).

    Parameters
    ----------
    t : array_like, shape (M,)
        Strictly increasing times [s], M >= 2.
    y : array_like, shape (M,)
        Positions [rad].
    ydot : array_like, shape (M,), optional
        Velocities [rad/s].
    freq : float, optional
        Frequency [rad/s] to use for the residual, if the trajectory is periodic.
    """

    def __init__(self, t, y, ydot=None, freq: float | None = None) -> None:
        t = _checks.finite_array("t", t).ravel()
        y = _checks.finite_array("y", y).ravel()
        if t.size < 2 or y.shape != t.shape:
            raise ValueError(f"y: expected as many positions as times (at least 2), got {y.size} and {t.size}")
        if np.any(np.diff(t) <= 0):
            raise ValueError("t: expected strictly increasing times")
        if ydot is not None:
            ydot = _checks.finite_array("ydot", ydot).ravel()
            if ydot.shape != t.shape:
                raise ValueError(f"ydot: expected {t.size} velocities, got {ydot.size}")
        self.freq = None if freq is None else _checks.positive("freq", freq)
        self._t, self._y, self._ydot = t, y, ydot
        self._Y = np.concatenate([[0.0], np.cumsum(0.5 * (y[1:] + y[:-1]) * np.diff(t))])

    def states(self, t):
        t = np.asarray(t, dtype=float)
        tk, yk = self._t, self._y
        tc = np.clip(t, tk[0], tk[-1])
        i = np.clip(np.searchsorted(tk, tc, side="right") - 1, 0, tk.size - 2)
        slope = (yk[i + 1] - yk[i]) / (tk[i + 1] - tk[i])
        dt = tc - tk[i]
        y = yk[i] + slope * dt
        Y = self._Y[i] + yk[i] * dt + 0.5 * slope * dt * dt
        Y = Y + np.where(t < tk[0], (t - tk[0]) * yk[0], 0.0) + np.where(t > tk[-1], (t - tk[-1]) * yk[-1], 0.0)
        inside = (t >= tk[0]) & (t <= tk[-1])
        if self._ydot is None:
            ydot = np.where(inside, slope, 0.0)
        else:
            ydot = np.where(inside, np.interp(tc, tk, self._ydot), 0.0)
        return ydot, y, Y
