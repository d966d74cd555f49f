"""servo layer: the simulated SRV-02B in closed loop (numpy and numba; draws nothing).

* :mod:`.plant` - ServoParams (Table 1, friction in model volts, sensors) and the exact stick-slip
  propagation of Eqn (32)'s plant; open-loop runs.
* :mod:`.controller` - ControllerParams and the sampled NPID law of Section 6.1 (Eqns 6, 19-20, 35).
* :mod:`.laws` - the laws the loop can run (Eqns 35, 17, 3, 2) and the near-zero-error chatter
  remedies, compiled (``control_law``).
* :mod:`.settings` - RunSettings: everything one run depends on, each default written once and
  each rule checked once.
* :mod:`.loop` - simulate and simulate_batch: the compiled closed loop.
* :mod:`.metrics` - the steady-state window, RMS error and command, peak, Table 2's residual,
  chatter index, high-gain share.
"""
