"""The paper's Section 6 statements as numbers with tolerances: what the calibration fits and what it predicts.

:data:`FIT_CLAIMS` are PID-only and may be fitted; :data:`PID_CHECKS` are PID-only bounds,
never fitted; :data:`NPID_CLAIMS` are scored, never fitted continuously; some of them select the
discrete readings, the others are predicted (:func:`~npid_lib.experiments.hypotheses.claim_status`). Printed values come from :mod:`npid_lib.paper.published`;
the tolerances are the calibration's (Table 2 and Figure 7 within 25 %, Figure 5 within 2 dB).

This module is numbers only; it draws nothing.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from ..paper import published


@dataclass(frozen=True)
class Claim:
    """One statement of the paper as a number: key, printed value, tolerance and its unit.

    ``error_unit`` is ``"relative"`` ((ours - paper) / paper) or ``"dB"`` (ours - paper);
    ``sense`` is ``"within"`` (|error| <= tolerance) or ``"below"`` (ours < paper, a one-sided
    statement; tolerance 0).
    """

    key: str
    paper: float
    error_unit: str
    tolerance: float
    source: str
    sense: str = "within"

    def error(self, predicted: float) -> float:
        return predicted - self.paper if self.error_unit == "dB" else (predicted - self.paper) / self.paper

    def met(self, predicted: float) -> bool:
        if self.sense == "below":
            return bool(predicted < self.paper)
        return bool(abs(self.error(predicted)) <= self.tolerance)


_T2 = dict(zip(published.TABLE2_M1, published.TABLE2_RESIDUAL_RAD.value))
_SRC_T2 = published.TABLE2_RESIDUAL_RAD.source
#: PID-only statements that may be fitted: Table 2's m1 = 0 row.
FIT_CLAIMS = (Claim("table2_m1_0", _T2[0.0], "relative", 0.25, _SRC_T2),)
#: PID-only statements used as checks (bounds), never fitted.
PID_CHECKS = (Claim("pid_peak_command_V", published.U_SATURATION_V.value, "relative", 0.0,
                    "Section 6: the PID 'remains within the actuator limits over the range of test motions'",
                    sense="below"),)
#: The NPID claims: scored with no continuous parameter fitted (selected on or predicted, see above).
NPID_CLAIMS = (
    *(Claim(f"table2_m1_{m:g}", _T2[m], "relative", 0.25, _SRC_T2) for m in (1.0, 2.0, 5.0)),
    Claim("figure5_max_reduction_db", published.FIGURE5_MAX_REDUCTION_DB.value, "dB", 2.0,
          published.FIGURE5_MAX_REDUCTION_DB.source),
    *(Claim(f"figure5_mid_band_db_m1_{m:g}", 20.0 * math.log10(1.0 + m), "dB", 2.0,
            published.FIGURE5_MIDDLE_BAND_PROPORTIONAL.source + " (read as 20 log10(1 + m1))")
      for m in (1.0, 2.0, 5.0)),
    Claim("figure7_peak_ratio_m1_5", published.FIGURE7_M1_5_PEAK_RATIO_LOW_FREQ.value, "relative", 0.25,
          published.FIGURE7_M1_5_PEAK_RATIO_LOW_FREQ.source + " (at 1 rad/s)"),
    Claim("figure6_m1_1_command_ratio", 1.0, "relative", 0.0,
          published.FIGURE6_M1_1_LOWER_BAND_RAD_S.source + " (largest m1 = 1 / PID RMS command over 1-2 rad/s)",
          sense="below"),
)
CLAIMS = {c.key: c for c in (*FIT_CLAIMS, *PID_CHECKS, *NPID_CLAIMS)}


