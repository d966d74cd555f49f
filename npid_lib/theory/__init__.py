"""theory layer: the paper's NPID design and its numerical theory (numpy and scipy; draws nothing).

* :mod:`.design` - NPIDDesign: K0, P (Eqn 13), Q_k (Eqn 16), the switch test (Eqn 17), Eqn (27).
* :mod:`.sectors` - Figure 8 slices of the high-gain sector and their boundary lines.
* :mod:`.sector_fraction` - the share of state space where high gain is allowed.
* :mod:`.references` - Reference trajectories x_d(t) (Sinusoid, Step, Ramp, ArrayReference).
* :mod:`.regulator` - simulate: the ideal continuous-time NPID loop (Theorems 1 and 2), built on
  :mod:`.ideal_loop` (its right-hand side) and :mod:`.switching` (crossings and Filippov sliding).
* :mod:`.phase_rule` - the phase-based rule of Eqn (3) on a mass-spring-damper.
* :mod:`.linear_high_gain` - the PID with kp = 33.33 (1 + m1) as a linear loop: poles, margins,
  overshoot, tracking and noise-to-command gains (python-control).
* :mod:`.segments` - one solve_ivp segment up to its first event, shared by the switched simulators.
"""
