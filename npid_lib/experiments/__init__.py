"""Experiments layer: the Section 6 experiments on the simulated servo (numbers only, nothing drawn).

=======================  ===========================================================
``choices``              what the paper states and the choices it leaves open
``figure4``              Figure 4: PID and NPID tracking, chatter and its sources
``figures5_7``           Figures 5-7: the m1 x frequency sweep, beside the paper's words
``table2``               Table 2: the friction residual, and its dependence on the reference
``sensitivity``          the headline numbers against each unstated assumption
``effective_gain``       why the reduction is below proportional
``no_friction``          what NPID buys without friction: the ideal k1 = m1 law beside Eqn (35)
``live_sweep``           the numbers behind the live-sweep dashboard (notebook 12)
``calibration``          unstated choices as readings, the PID-only fit, the calibrated model
``calibration_claims``   the Section 6 claims as numbers with tolerances
``hypotheses``           the hypothesis table, the winner's band, the held-out check of the selection
``calibration_report``   the report ``python -m npid_lib calibrate`` prints (notebook 14)
``controllers``          every law the paper names and linear high gain on one servo (notebook 15)
``chatter``              Kusik's chatter remedies against the Figure 4 setting (notebook 15)
=======================  ===========================================================

The public names of the first seven are gathered here (``from npid_lib import experiments as ex;
ex.table2()``), with :func:`~npid_lib.servo.metrics.chatter_index`; ``live_sweep`` is imported
as a module, and so are ``controllers`` and ``chatter``; of the calibration,
:func:`calibrated_settings`, :func:`hypothesis_table` and :func:`calibrate` are gathered here,
the rest imported from its modules.
"""
from ..servo.metrics import chatter_index
from .calibration import calibrated_settings
from .calibration_report import calibrate
from .choices import (AMPLITUDE_RAD, DURATION_S, FIGURE4_AMPLITUDE_RAD, FIGURE4_FREQ_RAD_S, FIGURE4_M1,
                      FREQUENCIES_RAD_S, GROUPED_UP_TO_RAD_S, M1_VALUES, MIDDLE_BAND_RAD_S, SEED, SETTLE_S,
                      TABLE2_AMPLITUDE_RAD, TABLE2_FREQ_RAD_S)
from .effective_gain import EffectiveGain, effective_gain, effective_gain_ratio
from .figure4 import Figure4Runs, figure4_runs
from .figures5_7 import Figure5Sweep, figure5_comparison, figure5_sweep, m1_axis
from .no_friction import (ContinuousComparison, NoFrictionComparison, continuous_ideal_loop, k1_breakdown,
                          no_friction_comparison, no_friction_runs)
from .sensitivity import SENSITIVITY_PARAMETERS, Sensitivity, all_sensitivities, default_value, sensitivity
from .hypotheses import hypothesis_table
from .table2 import (ResidualMap, Table2Result, paper_table2, table2, table2_amplitude_dependence,
                     table2_frequency_dependence)

__all__ = [
    "AMPLITUDE_RAD", "DURATION_S", "FIGURE4_AMPLITUDE_RAD", "FIGURE4_FREQ_RAD_S", "FIGURE4_M1", "FREQUENCIES_RAD_S",
    "GROUPED_UP_TO_RAD_S", "M1_VALUES", "MIDDLE_BAND_RAD_S", "SEED", "SETTLE_S", "TABLE2_AMPLITUDE_RAD",
    "TABLE2_FREQ_RAD_S", "EffectiveGain", "effective_gain", "effective_gain_ratio", "Figure4Runs", "figure4_runs",
    "Figure5Sweep", "figure5_comparison", "figure5_sweep", "m1_axis", "SENSITIVITY_PARAMETERS", "Sensitivity",
    "all_sensitivities", "default_value", "sensitivity", "ResidualMap", "Table2Result", "paper_table2", "table2",
    "table2_amplitude_dependence", "table2_frequency_dependence", "chatter_index", "ContinuousComparison",
    "NoFrictionComparison", "continuous_ideal_loop", "k1_breakdown", "no_friction_comparison", "no_friction_runs",
    "calibrated_settings", "calibrate", "hypothesis_table",
]
