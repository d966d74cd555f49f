"""The settings of the Section 6 experiments: what the paper states and the choices it leaves open.

Choices the paper does not state (each is a constant here, and each has a sensitivity study in
:mod:`npid_lib.experiments.sensitivity`)

* **Table 2's reference.** The paper gives neither frequency nor amplitude. We use
  :data:`TABLE2_FREQ_RAD_S` = 1 rad/s and :data:`TABLE2_AMPLITUDE_RAD` = 0.2 rad: Figure 5's
  amplitude and its lowest frequency, where the desired velocity (at most 0.2 rad/s) is smallest
  and every reversal is slow, so that friction and stiction dominate the error left after the
  sinusoid is removed -- the condition Section 5 names ("the influence of static friction is
  greatest when desired velocities and accelerations are small") and the premise of the
  residual test of Section 6.2 ("friction ... will make the dominant contribution to this
  residual"). :func:`~npid_lib.experiments.table2.table2_frequency_dependence` and
  :func:`~npid_lib.experiments.table2.table2_amplitude_dependence` show
  how the residuals move with that choice.
* **Figure 4's run.** Not stated either. :data:`FIGURE4_FREQ_RAD_S` = 1 rad/s and 0.2 rad (the
  Table 2 reference), m1 = 5 as stated, and seeded sensor noise of one ADC level switched ON:
  Section 6.1 attributes the chatter of Figure 4 to "sensor quantization and other noise and
  sampling delay", so the run that shows it includes them.
* **The middle frequency band** of Section 6.1 is not given numerically; we take
  :data:`MIDDLE_BAND_RAD_S` = 3 to 10 rad/s (above the friction-dominated low end, below the
  top of the range where the low-gain PID itself runs out of bandwidth).
* Figures 5-7 and Table 2 use the simulator's defaults (:class:`~npid_lib.servo.settings.RunSettings`): 1 ms sampling, 12-bit ADC, 10 ms q1 filter, Coulomb friction
  0.703 V (Table 1's 0.015 N m through R / Kt), no noise, no delay, 10 s runs of which the
  first 3 s are discarded.

This module is numbers only; it draws nothing.
"""
from __future__ import annotations

from ..paper import published
from ..servo.settings import DEFAULT_DURATION_S, DEFAULT_SETTLE_S

#: m1 values of Figures 5-7 and Table 2 (m1 = 0 is the linear PID).
M1_VALUES = tuple(float(m) for m in published.FIGURE5_M1)
#: Figure 5's frequencies, 1 to 15 rad/s in 1 rad/s steps [rad/s].
FREQUENCIES_RAD_S = tuple(float(w) for w in range(1, 16))
#: Figure 5's amplitude [rad].
AMPLITUDE_RAD = float(published.FIGURE5_AMPLITUDE_RAD.value)
#: Table 2's reference frequency (our choice, see the module docstring) [rad/s].
TABLE2_FREQ_RAD_S = 1.0
#: Table 2's reference amplitude (our choice: Figure 5's) [rad].
TABLE2_AMPLITUDE_RAD = AMPLITUDE_RAD
#: Figure 4's reference frequency [rad/s] and amplitude [rad] (our choice).
FIGURE4_FREQ_RAD_S = 1.0
FIGURE4_AMPLITUDE_RAD = AMPLITUDE_RAD
#: Figure 4's m1 (stated in Section 6.1).
FIGURE4_M1 = float(published.FIGURE4_M1.value)
#: "Middle frequency range" of Section 6.1 (our reading) [rad/s].
MIDDLE_BAND_RAD_S = (3.0, 10.0)
#: Upper end of the tight grouping of RMS commands (Section 6.1) [rad/s].
GROUPED_UP_TO_RAD_S = float(published.FIGURE6_COMMANDS_GROUPED_BELOW_RAD_S.value)
#: Run length and discarded transient of every run [s] (the RunSettings defaults).
DURATION_S = DEFAULT_DURATION_S
SETTLE_S = DEFAULT_SETTLE_S
#: Seed of the sensor noise where noise is on.
SEED = 0
