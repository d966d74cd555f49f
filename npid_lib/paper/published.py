"""The numbers the paper publishes, as data with their sources.

Armstrong, Neevel & Kusik, "New Results in NPID Control", ICRA 1999. Every value records where
it is printed and how precisely it can be read. Tests and notebooks compare the library's
results with these; nothing here is computed.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any


@dataclass(frozen=True)
class Published:
    """A published value, where it appears, and how precisely it is given."""

    value: Any
    source: str
    precision: str


# ---------------------------------------------------------------- Section 6 design
CLOSED_LOOP_POLES = Published(
    (-24.2, -12.0, -4.8), "Section 6, text after Eqn (33)", "printed to 3 significant figures (+-0.05)"
)
K0 = Published((2.778, 33.33, 100.0), "Section 6, text after Eqn (33)", "printed to 4 significant figures")
K1 = Published((0.0, 33.33, 0.0), "Section 6, before Eqn (34)", "printed to 4 significant figures")
PID_ZEROS = Published((-6.0, -6.0), "Section 6: 'compensator zeros were set at s = -6.0'", "exact by design")
Q_K1 = Published(
    ((0.0, 0.1582, 0.0), (0.1582, 0.9750, 0.004201), (0.0, 0.004201, 0.0)),
    "Eqn (34), Q_k1 scaled to norm 1, Q_L = I",
    "printed to 4 significant figures; the (2,3) entry disagrees with the Lyapunov solution "
    "(0.004308): it equals 0.004308 x 0.9750, as if scaled twice",
)
CPB = Published(0.5658, "Section 6.2, test of Proposition 3", "printed to 4 significant figures")
TIME_TO_ARRIVE_S = Published(0.324, "Section 6.1, discussion of Figure 8", "printed to 3 significant figures [s]")
M1_MAX = Published(5.0, "Section 6, k1(x) maximum; proportional gain 33.33 -> 200 V/rad", "exact")
Q0 = Published(0.006, "Section 6.1, tuned transition width of Eqn (35)", "exact as printed")
U_SATURATION_V = Published(10.0, "Section 6.1, 'The experimental hardware saturates at 10 [volts]'", "exact [V]")

# ---------------------------------------------------------------- Section 6 experiments
TABLE2_M1 = (0.0, 1.0, 2.0, 5.0)
TABLE2_RESIDUAL_RAD = Published(
    (0.0154, 0.0116, 0.0081, 0.0069),
    "Table 2: motion error residual after removing the sinusoid at the reference frequency",
    "printed to 3 significant figures [rad]; reference frequency and amplitude of the runs not stated",
)
FIGURE5_M1 = (0.0, 1.0, 2.0, 5.0)
FIGURE5_FREQUENCY_RANGE_RAD_S = Published((1.0, 15.0), "Figure 5 caption", "exact [rad/s]")
FIGURE5_AMPLITUDE_RAD = Published(0.2, "Figure 5 caption", "exact [rad]")
FIGURE5_MAX_REDUCTION_DB = Published(
    15.0, "Section 6.1: 'm1 = 5.0 giving as much as a 15 dB reduction of tracking error'",
    "read from the text, 'as much as' [dB]",
)
FIGURE5_MIDDLE_BAND_PROPORTIONAL = Published(
    True, "Section 6.1: 'In the middle frequency range, reduction of tracking error is approximately "
    "proportional to the increase in k_p'", "qualitative; the middle band is not given numerically",
)
FIGURE6_COMMANDS_GROUPED_BELOW_RAD_S = Published(
    10.0, "Section 6.1: 'Up to 10.0 [rad/sec] the RMS commands are very tightly grouped'",
    "qualitative grouping, upper frequency exact [rad/s]",
)
FIGURE6_M1_1_LOWER_BAND_RAD_S = Published(
    (1.0, 2.0), "Section 6.1: 'in the range 1.0 to 2.0 [rad/sec] the NPID command levels with m1 = 1.0 "
    "are lower than the corresponding PID command levels'", "qualitative [rad/s]",
)
FIGURE7_M1_5_PEAK_RATIO_LOW_FREQ = Published(
    2.0, "Section 6.1: 'Choosing m1 = 5.0 approximately doubles the peak control action at low frequencies'",
    "'approximately' [ratio]",
)
FIGURE7_M1_1_2_PEAK_LITTLE_CHANGE = Published(
    True, "Section 6.1: 'doubling or tripling the proportional gain (m1 = 1.0 or 2.0) results in very "
    "little increase of the peak command, and possibly a reduction'", "qualitative",
)
CHATTER_REDUCTION = Published(
    0.75, "Section 6.1: Kusik found chatter could be reduced by 75 % (sensor and sample-rate changes)",
    "reported from [16]",
)
FIGURE4_M1 = Published(
    5.0, "Section 6.1: 'The maximum high-gain coefficient of NPID control, m1, is 5.0 for the trial of figure 4'",
    "exact",
)
FIGURE4_SHOWS_CHATTER = Published(
    True, "Section 6.1: 'The control effort seen in figure 4 shows chatter'; attributed to 'sensor quantization "
    "and other noise and sampling delay'", "qualitative; the reference of Figure 4 is not stated",
)
