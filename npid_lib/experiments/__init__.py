"""Experiments layer: the Section 6 experiments on the simulated servo (numbers only)."""
from .section6 import (AMPLITUDE_RAD, DURATION_S, FIGURE4_AMPLITUDE_RAD, FIGURE4_FREQ_RAD_S, FIGURE4_M1,
                       FREQUENCIES_RAD_S, GROUPED_UP_TO_RAD_S, M1_VALUES, MIDDLE_BAND_RAD_S, SEED,
                       SENSITIVITY_PARAMETERS, SETTLE_S, TABLE2_AMPLITUDE_RAD, TABLE2_FREQ_RAD_S, EffectiveGain,
                       Figure4Runs, Figure5Sweep, ResidualMap, Sensitivity, Table2Result, all_sensitivities,
                       chatter_index, effective_gain, effective_gain_ratio, figure4_runs, figure5_comparison,
                       figure5_sweep, paper_table2, sensitivity, table2, table2_amplitude_dependence,
                       table2_frequency_dependence)
