"""Reference trajectories: the desired state x_d(t) of Eqns (19)-(24), one type for the servo and the theory.

Every reference here is a desired output y_d(t) expressed in the servo's states
x = [ydot, y, int y] of Eqn (33), so x_d = [ydot_d, y_d, int y_d]. It is read in two ways:

* ``states(t)`` -> (ydot_d, y_d, int y_d): what :mod:`npid_lib.servo` feeds its controller;
* ``desired(t)`` -> (x_d, xdot_d), with xdot_d = [yddot_d, ydot_d, y_d]: what the ideal loop of
  :mod:`npid_lib.theory.regulator` needs for the error x~ = x_d - x (Eqn 20) and its rate.
  ``xi(t, A)`` = xdot_d - A x_d is the disturbance of Eqn (24) that Theorem 2 bounds.

Tracking in error coordinates (Eqns 19-20) needs every state of the reference, so each
reference returns all of them exactly: a sinusoid analytically; a step with ydot_d = 0 away
from the step instant (the derivative there is an impulse, which no sampled controller sees)
and int y_d exact; a ramp exactly (int y_d grows quadratically, footnote 1); a user array as
its piecewise-linear interpolant, whose slope and integral are exact for that interpolant.
Within the constant pieces of each the rate yddot_d is exact too (impulses at kinks are left out).

A reference for a state layout other than Eqn (33)'s (an n-state regulator) subclasses
:class:`Reference` and overrides ``desired(t)``; ``states(t)`` is then not needed. The exact
(sympy) form of :class:`Sinusoid` is :func:`npid_lib.symbolic.servo.sinusoid_reference`.

This module is numerical only; it draws nothing.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import _checks


class Reference:
    """Base class of the desired trajectories x_d(t) (Eqns 19-24).

    A subclass for a desired output y_d(t) in the states [ydot, y, int y] of Eqn (33) defines
    ``states(t)`` (ydot_d [rad/s], y_d [rad], int y_d [rad s]) and ``acceleration(t)``
    (yddot_d [rad/s^2]) at times t [s] (a float or an array); ``__call__``, ``desired`` and
    ``xi`` follow. A subclass for another n-state layout overrides ``desired`` instead.
    """

    #: Frequency [rad/s] of a periodic reference (used for the residual of Table 2), else None.
    freq: float | None = None
    #: (parameter, check) pairs that the dataclass references apply on construction (``_checks``).
    _CHECKS: tuple = ()

    def __post_init__(self) -> None:
        for name, check in self._CHECKS:
            check(name, getattr(self, name))

    def states(self, t) -> tuple[np.ndarray, np.ndarray, np.ndarray]:  # pragma: no cover - abstract
        raise NotImplementedError

    def acceleration(self, t) -> np.ndarray:  # pragma: no cover - abstract
        """yddot_d(t) [rad/s^2], the rate of the first state ydot_d."""
        raise NotImplementedError

    def __call__(self, t) -> np.ndarray:
        """x_d(t) as an array of shape (len(t), 3) (shape (3,) for a scalar t): columns ydot_d, y_d, int y_d."""
        return np.stack(self.states(t), axis=-1)

    def desired(self, t) -> tuple[np.ndarray, np.ndarray]:
        """(x_d(t), xdot_d(t)), each of shape (len(t), n) (shape (n,) for a scalar t).

        In the states of Eqn (33), x_d = [ydot_d, y_d, int y_d] and xdot_d = [yddot_d, ydot_d, y_d].
        This is the pair the ideal loop of :func:`npid_lib.theory.regulator.simulate` tracks.
        """
        ydot, y, Y = self.states(t)
        acc = self.acceleration(t)
        if np.ndim(ydot) == 0:  # one instant, as in every right-hand side call: np.array is much faster
            return np.array((ydot, y, Y)), np.array((acc, ydot, y))
        return np.stack((ydot, y, Y), axis=-1), np.stack((acc, ydot, y), axis=-1)

    def xi(self, t, A) -> np.ndarray:
        """xi(t) = xdot_d - A x_d of Eqn (24), the input of the error dynamics x~' = A_hat x~ + xi.

        Parameters
        ----------
        t : float or array_like
            Times [s].
        A : (n, n) array_like
            Plant matrix (Eqn 33's for the servo states; xi is then [yddot_d + a0 ydot_d, 0, 0]).

        Returns
        -------
        ndarray, shape (n,) or (len(t), n)
            [state units per second].
        """
        x_d, xdot_d = self.desired(t)
        A = _checks.square_matrix("A", A, x_d.shape[-1])
        return xdot_d - x_d @ A.T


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

    _CHECKS = (("amplitude", _checks.nonnegative), ("freq", _checks.positive), ("phase", _checks.finite_scalar),
               ("offset", _checks.finite_scalar))

    def states(self, t):
        t = np.asarray(t, dtype=float)
        A, w, p = self.amplitude, self.freq, self.phase
        ph = w * t + p
        return A * w * np.cos(ph), self.offset + A * np.sin(ph), self.offset * t + A * (np.cos(p) - np.cos(ph)) / w

    def acceleration(self, t):
        t = np.asarray(t, dtype=float)
        A, w = self.amplitude, self.freq
        return -A * w * w * np.sin(w * t + self.phase)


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

    _CHECKS = (("amplitude", _checks.finite_scalar), ("t0", _checks.nonnegative), ("initial", _checks.finite_scalar))

    def states(self, t):
        t = np.asarray(t, dtype=float)
        after = t >= self.t0
        y = self.initial + self.amplitude * after
        Y = self.initial * t + self.amplitude * np.maximum(t - self.t0, 0.0)
        return np.zeros_like(t), y, Y

    def acceleration(self, t):
        return np.zeros_like(np.asarray(t, dtype=float))


@dataclass(frozen=True)
class Ramp(Reference):
    """y_d = initial + rate t: int y_d = initial t + rate t^2 / 2 grows quadratically (footnote 1).

    In the states of Eqn (33), xi = xdot_d - A x_d = [a0 rate, 0, 0] is constant (Eqn 24), so
    Theorem 2 applies with xi-bar = a0 |rate|.

    Parameters
    ----------
    rate : float
        Slope [rad/s].
    initial : float
        y_d(0) [rad].
    """

    rate: float
    initial: float = 0.0

    _CHECKS = (("rate", _checks.finite_scalar), ("initial", _checks.finite_scalar))

    def states(self, t):
        t = np.asarray(t, dtype=float)
        v = self.rate
        return np.full_like(t, v), self.initial + v * t, self.initial * t + v * t * t / 2.0

    def acceleration(self, t):
        return np.zeros_like(np.asarray(t, dtype=float))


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

    def _interval(self, t):
        """(t as an array, t clipped to [t[0], t[-1]], index i of the interval [t_i, t_i+1] holding it)."""
        t = np.asarray(t, dtype=float)
        tk = self._t
        tc = np.clip(t, tk[0], tk[-1])
        return t, tc, np.clip(np.searchsorted(tk, tc, side="right") - 1, 0, tk.size - 2)

    def states(self, t):
        t, tc, i = self._interval(t)
        tk, yk = self._t, self._y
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

    def acceleration(self, t):
        """0 for the piecewise-linear y_d; the slope of the velocities' interpolant when ``ydot`` is given."""
        t, tc, i = self._interval(t)
        if self._ydot is None:
            return np.zeros_like(t)
        tk, vk = self._t, self._ydot
        inside = (t >= tk[0]) & (t <= tk[-1])
        return np.where(inside, (vk[i + 1] - vk[i]) / (tk[i + 1] - tk[i]), 0.0)
