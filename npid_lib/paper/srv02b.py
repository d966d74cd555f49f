"""The Quanser SRV-02B motor servo of Section 6: Table 1, Eqn (32) and Eqn (33).

Everything here is the paper's data. The model is the one the paper identified by frequency
response (Eqn 32),

    theta(s) / V(s) = b0 / (s (s / a0 + 1)) = a0 b0 / (s (s + a0)),

with a0 = 2.36 1/s and b0 = 5.89 rad/(V s), put in the state coordinates of Eqn (33)
(x = [ydot, y, int y], built for integral control and tracking):

    A = [[-a0, 0, 0], [1, 0, 0], [0, 1, 0]],  B = [a0 b0, 0, 0]^T,  C = [0, 1, 0].

The paper prints B = 13.90; a0 b0 = 13.9004, which the paper rounds. We use the printed 13.90
so that every number downstream is the paper's.
"""
from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction

import numpy as np


@dataclass(frozen=True)
class Parameter:
    """One row of Table 1: a value, its unit and (where printed) its 90 % uncertainty."""

    name: str
    value: float
    unit: str
    uncertainty: float | None = None


@dataclass(frozen=True)
class Table1:
    """Parameters of the SRV-02B motor servo (Table 1), mechanical values reflected to the output."""

    torque_constant: Parameter = Parameter("Torque constant", 0.1537, "N m/A")
    resistance: Parameter = Parameter("Resistance (motor + series resistor)", 7.2, "ohm")
    inductance: Parameter = Parameter("Inductance", 0.145e-3, "H")
    inertia: Parameter = Parameter("Motor and load inertia", 0.000775, "kg m^2")
    coulomb_friction: Parameter = Parameter("Coulomb friction", 0.015, "N m")
    position_sensitivity: Parameter = Parameter("Position sensor sensitivity", 0.6044, "rad/V", 0.002)
    gear_ratio: Parameter = Parameter("Gear ratio", 14.0, "1")
    tachometer_sensitivity: Parameter = Parameter("Tachometer sensitivity", 7.48, "rad/s/V", 0.01)
    rated_power: Parameter = Parameter("Rated average power", 0.05, "hp")
    a0: Parameter = Parameter("Transfer function pole a0", 2.36, "1/s", 0.15)
    b0: Parameter = Parameter("Transfer function gain b0", 5.89, "rad/(V s)", 0.3)

    def rows(self) -> list[Parameter]:
        """All parameters in the order of Table 1."""
        return [getattr(self, f) for f in self.__dataclass_fields__]


TABLE1 = Table1()

#: Identified pole of Eqn (32) [1/s].
A0 = TABLE1.a0.value
#: Identified gain of Eqn (32) [rad/(V s)].
B0 = TABLE1.b0.value
#: Input gain of Eqn (33) as printed, B[0] = a0 b0 rounded [rad/(V s^2)].
B_PRINTED = 13.90

#: Low-gain PID K0 = [kd, kp, ki] as printed in Section 6 [V s/rad, V/rad, V/(rad s)].
K0_PRINTED = np.array([2.778, 33.33, 100.0])
#: The same PID exactly: a double zero at s = -6 with ki = 100 gives kd (s + 6)^2,
#: kd = 100/36 = 25/9, kp = 12 kd = 100/3.
K0_EXACT_FRACTIONS = (Fraction(25, 9), Fraction(100, 3), Fraction(100))
K0_EXACT = np.array([float(f) for f in K0_EXACT_FRACTIONS])
#: High-gain direction K1 of Section 6: stiffness to position error only [V/rad].
K1 = np.array([0.0, 33.33, 0.0])
#: Q_L chosen as the identity (Section 6).
Q_L = np.eye(3)
#: Zeros of the low-gain PID compensator [1/s].
PID_ZERO = -6.0
#: Actuator saturation of the experimental hardware (Section 6.1, Figure 7) [V].
U_MAX = 10.0
#: State names of Eqn (33), in order.
STATE_NAMES = ("ydot", "y", "int_y")
STATE_UNITS = ("rad/s", "rad", "rad s")


def state_matrices(a0: float = A0, b: float = B_PRINTED) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A, B, C of Eqn (33) for x = [ydot, y, int y].

    Parameters
    ----------
    a0 : float
        Motor pole of Eqn (32) [1/s].
    b : float
        Input gain a0 b0 [rad/(V s^2)]; default the paper's printed 13.90.

    Returns
    -------
    A : (3, 3) ndarray, B : (3, 1) ndarray, C : (1, 3) ndarray
    """
    A = np.array([[-a0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
    B = np.array([[b], [0.0], [0.0]])
    C = np.array([[0.0, 1.0, 0.0]])
    return A, B, C


def transfer_function(a0: float = A0, b0: float = B0):
    """theta(s)/V(s) = b0 / (s (s/a0 + 1)) of Eqn (32) as a python-control ``TransferFunction``.

    Parameters
    ----------
    a0 : float
        Pole [1/s].
    b0 : float
        Velocity gain [rad/(V s)].
    """
    import control

    return control.tf([a0 * b0], [1.0, a0, 0.0])


def state_space(a0: float = A0, b: float = B_PRINTED):
    """The model of Eqn (33) as a python-control ``StateSpace`` (states ydot, y, int y).

    Parameters
    ----------
    a0 : float
        Pole [1/s].
    b : float
        Input gain a0 b0 [rad/(V s^2)]; default the printed 13.90.
    """
    import control

    A, B, C = state_matrices(a0, b)
    return control.ss(A, B, C, 0.0, inputs=["V"], outputs=["theta"], states=list(STATE_NAMES))
