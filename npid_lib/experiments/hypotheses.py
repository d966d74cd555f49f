"""The hypothesis table of the calibration (notebook 14): each reading of an unstated choice alone, the best combinations,
what each meets and breaks, which readings work against each other, and the winner with its band.

Built on :mod:`npid_lib.experiments.calibration` (the readings, the PID-only fit and the
claims). Every row is one :class:`~npid_lib.experiments.calibration.Outcome`: a model fitted on
PID evidence (0 or 1 parameter) and every claim simulated. Choosing the row by the claims is a
fit too: :func:`held_out` and :func:`claim_status` say which claims chose the winner's readings
("selected on") and which it predicts (held out), :func:`tie` shows the rows tied with it.

Rows, in order
    * ``table1``: the simulator's defaults (no reading changed, nothing fitted);
    * each reading alone, friction at Table 1 (0 fitted; ``friction=fitted`` is 1);
    * each reading with the friction fitted to Table 2's PID row (1 fitted);
    * every combination of the units, velocity, noise and Table 2 signal readings with the
      friction fitted (the Table 2 reference and the q1 filter at their priors), of which the best
      are listed.

The winner is the row meeting most claims with fewest fitted parameters (ties: fewer readings
changed, then the smallest sum of |error| over tolerance; :func:`select`). Its uncertainty is :func:`profile`: what the PID evidence leaves
free -- stiction between :data:`~npid_lib.experiments.calibration.STATIC_RATIO_BOUNDS`, the noise
level, the Table 2 reference -- moved point by point with the friction refitted each time, and
the band of every prediction across them.

This module is numbers only; it draws nothing.
"""
from __future__ import annotations

import itertools
from dataclasses import dataclass, replace

import numpy as np

from .calibration import (CHOICES, CLAIMS, NPID_CLAIMS, PID_CHECKS, READINGS, STATIC_RATIO_BOUNDS,
                          TABLE1_READINGS, Model, Outcome, outcome)

#: Choices combined exhaustively (with the friction fitted) for the best combinations. The q1
#: filter is left out: alone and with the friction fitted it meets the same claims as the 10 ms
#: filter (see the table), and leaving it out halves the search.
COMBINED_CHOICES = ("units", "velocity", "noise", "table2_signal")
#: Rows of the best combinations listed in the table.
N_BEST = 5
#: The profile's points: stiction ratios [1], noise levels [ADC levels] (only if the noise reading is on).
PROFILE_STATIC_RATIOS = tuple(float(v) for v in np.linspace(*STATIC_RATIO_BOUNDS, 5))
PROFILE_NOISE_LSB = (0.5, 1.0, 2.0)
#: Readings the profile combines with the noise levels (what Table 2 was measured on).
PROFILE_READINGS = ("table2_reference", "table2_signal")


def _model(**readings) -> Model:
    return Model(tuple(readings.items()))


@dataclass
class HypothesisTable:
    """The rows of the hypothesis table, the winner, and the readings that work against each other.

    Attributes
    ----------
    rows : list of (str, Outcome)
        (kind, outcome): kind is ``"baseline"``, ``"alone"``, ``"alone, friction fitted"`` or
        ``"combination"``.
    winner : Outcome
    outcomes : list of Outcome
        Every distinct model fitted and simulated (listed or not): the selection looked at all.
    exclusive : dict
        Choice -> its readings: readings of one choice exclude each other by definition.
    antagonisms : list of dict
        ``readings`` (two), ``claims`` broken together that each met alone (friction fitted).
    pid_incompatible : list of (str, str)
        (reading, PID check) where every row holding the reading breaks that PID-only bound.
    never_met : list of str
        NPID claims that no row meets.
    never_together : list of tuple
        Pairs of NPID claims, each met by some row, that no row meets together.
    """

    rows: list
    winner: Outcome
    outcomes: list
    exclusive: dict
    antagonisms: list
    pid_incompatible: list
    never_met: list
    never_together: list

    @property
    def tried(self) -> int:
        """How many distinct models the selection looked at (its look-elsewhere count)."""
        return len(self.outcomes)

    def summary(self, every: bool = False) -> list[dict]:
        """One dict per row: name, kind, fitted_parameters, claims_met, claims_total, met, broken,
        coulomb_scale, error_over_tolerance (:func:`miss` over the claims tested).

        ``every=True``: every model tried (:attr:`outcomes`), the listed rows first, then the
        combinations not listed (kind ``"combination, not listed"``) in the order of the rule.
        """
        rows = list(self.rows)
        if every:
            listed = {o.model for _, o in rows}
            rows += [("combination, not listed", o) for o in sorted(self.outcomes, key=Outcome.score)
                     if o.model not in listed]
        return [dict(name=o.model.name, kind=kind, fitted_parameters=o.model.fitted_parameters,
                     claims_met=o.claims_met, claims_total=o.claims_total,
                     met=[k for k in o.tested if o.met(k)], broken=[k for k in o.tested if not o.met(k)],
                     coulomb_scale=o.model.coulomb_scale, error_over_tolerance=miss(o, o.tested))
                for kind, o in rows]


def hypothesis_table() -> HypothesisTable:
    """Build the table (44 fitted-and-simulated models, about 5-20 s on 2 cores; each model's outcome is
    cached per process by :func:`~npid_lib.experiments.calibration.outcome`)."""
    cache: dict = {}

    def run(model: Model) -> Outcome:
        if model not in cache:
            cache[model] = outcome(model)
        return cache[model]

    rows = [("baseline", run(Model()))]
    for c in CHOICES:
        for r in READINGS[c][1:]:
            rows.append(("alone", run(_model(**{c: r.name}))))
    for c in CHOICES:
        for r in READINGS[c][1:]:
            if c != "friction":
                rows.append(("alone, friction fitted", run(_model(**{c: r.name}, friction="fitted"))))
    combos = []
    for names in itertools.product(*(tuple(r.name for r in READINGS[c]) for c in COMBINED_CHOICES)):
        readings = dict(zip(COMBINED_CHOICES, names))
        if sum(n != TABLE1_READINGS[c] for c, n in readings.items()) >= 2:
            combos.append(run(_model(**readings, friction="fitted")))
    combos.sort(key=Outcome.score)
    rows += [("combination", o) for o in combos[:N_BEST]]
    every = list(cache.values())
    winner = min(every, key=Outcome.score)
    exclusive = {c: [r.name for r in rs] for c, rs in READINGS.items()}
    return HypothesisTable(rows=rows, winner=winner, outcomes=every, exclusive=exclusive,
                           antagonisms=_antagonisms(cache), pid_incompatible=_pid_incompatible(every),
                           never_met=_never_met(every),
                           never_together=_never_together(every))


def _antagonisms(cache: dict) -> list[dict]:
    """Pairs of readings (friction fitted) that break together claims each met alone."""
    single = {}
    for m, o in cache.items():
        ch = {c: n for c, n in m.changed.items() if c != "friction"}
        if m["friction"] == "fitted" and len(ch) == 1 and m.static_ratio == 1.0:
            single[next(iter(ch.items()))] = o
    found = []
    for m, o in cache.items():
        ch = {c: n for c, n in m.changed.items() if c != "friction"}
        if m["friction"] != "fitted" or len(ch) != 2:
            continue
        a, b = ch.items()
        if a in single and b in single:
            lost = [k for k in o.tested if single[a].met(k) and single[b].met(k) and not o.met(k)]
            if lost:
                found.append(dict(readings=[f"{a[0]}={a[1]}", f"{b[0]}={b[1]}"], claims=lost))
    return found


def _pid_incompatible(outcomes: list) -> list[tuple]:
    found = []
    for c in CHOICES:
        for r in READINGS[c]:
            holding = [o for o in outcomes if o.model[c] == r.name]
            for check in PID_CHECKS:
                if holding and not any(o.met(check.key) for o in holding):
                    found.append((f"{c}={r.name}", check.key))
    return found


def _never_met(outcomes: list) -> list[str]:
    return [c.key for c in NPID_CLAIMS if not any(o.met(c.key) for o in outcomes)]


def _never_together(outcomes: list) -> list[tuple]:
    keys = [k for k in (c.key for c in NPID_CLAIMS) if k not in _never_met(outcomes)]
    return [(a, b) for a, b in itertools.combinations(keys, 2)
            if not any(o.met(a) and o.met(b) for o in outcomes)]


#: Groups of NPID claims for the leave-one-group-out check of the selection (:func:`held_out`):
#: one per printed result, so each group's status (:func:`claim_status`) is its own.
CLAIM_GROUPS = {
    "table2": ("table2_m1_1", "table2_m1_2", "table2_m1_5"),
    "figure5": ("figure5_max_reduction_db", "figure5_mid_band_db_m1_1", "figure5_mid_band_db_m1_2",
                "figure5_mid_band_db_m1_5"),
    "figure6": ("figure6_m1_1_command_ratio",),
    "figure7": ("figure7_peak_ratio_m1_5",),
}
#: Claim statuses: fitted (the fit target), selected on (a reading was chosen by it), predicted
#: (held out: the selection without it picks the same model).
STATUSES = ("fitted", "selected_on", "predicted")


def miss(o: Outcome, keys) -> float:
    """Summed |error| / tolerance of ``o`` over the claims ``keys`` (0.25 for one-sided claims):
    the last tie-break of :meth:`Outcome.score`."""
    return sum(abs(CLAIMS[k].error(o.values[k])) / (CLAIMS[k].tolerance or 0.25) for k in keys)


def select(outcomes: list, left_out=()) -> Outcome:
    """The selection rule with the claims ``left_out`` unseen: most claims met among the others,
    then fewer fitted parameters, fewer readings changed from the Table 1 model, and the smaller
    summed |error| / tolerance (:func:`miss`). With nothing left out it is :meth:`Outcome.score`."""
    def key(o):
        used = [k for k in o.tested if k not in left_out]
        return (-sum(o.met(k) for k in used), o.model.fitted_parameters, len(o.model.changed), miss(o, used))
    return min(outcomes, key=key)


def held_out(table: HypothesisTable) -> list[dict]:
    """Choosing a hypothesis by its claims is itself a fit: check it by leaving one group of claims out.

    For each group of :data:`CLAIM_GROUPS`, pick the row meeting most of the *other* claims
    (:func:`select`) and count how many of the held-out group it meets. A selection that only
    works on the claims it was chosen on fails here.

    Returns
    -------
    list of dict
        ``held_out`` (group), ``selected`` (model name), ``met``, ``total`` (held-out claims),
        ``same_as_winner`` (the group did not take part in choosing the winner: its claims are
        predicted) and ``decides`` (the winner's readings the selection without the group does
        not hold: what the group selected).
    """
    rows = []
    win = dict(table.winner.model.readings)
    for group, keys in CLAIM_GROUPS.items():
        best = select(table.outcomes, keys)
        got = dict(best.model.readings)
        decides = [f"{c}={n}" for c, n in win.items() if got[c] != n and c != "friction"]
        rows.append(dict(held_out=group, selected=best.model.name, met=sum(best.met(k) for k in keys),
                         total=len(keys), same_as_winner=best.model == table.winner.model, decides=decides))
    return rows


def claim_status(table: HypothesisTable) -> dict:
    """Claim key -> status (:data:`STATUSES`) for the winner, from :func:`held_out`.

    ``"fitted"``: a fit target of the winner; ``"selected_on"``: its group, left out, changes the
    selected model (some reading was chosen on it); ``"predicted"``: left out, the same model is
    selected, so the winner never depended on it.
    """
    out = {k: "fitted" for k in table.winner.fitted}
    for row in held_out(table):
        for k in CLAIM_GROUPS[row["held_out"]]:
            out[k] = "predicted" if row["same_as_winner"] else "selected_on"
    return out


def tie(table: HypothesisTable) -> list[dict]:
    """The rows that meet as many claims as the winner with as few fitted parameters, and how the
    rule orders them: readings changed, then summed |error| / tolerance, in total and per group.

    Returns
    -------
    list of dict, in the order of the rule
        ``name``, ``claims_met``, ``claims_total``, ``readings_changed``, ``error_over_tolerance``
        (the sum), ``by_group`` (group -> its part of the sum).
    """
    w = table.winner
    tied = [o for o in table.outcomes if o.claims_met == w.claims_met
            and o.model.fitted_parameters == w.model.fitted_parameters]
    tied.sort(key=Outcome.score)
    return [dict(name=o.model.name, claims_met=o.claims_met, claims_total=o.claims_total,
                 readings_changed=len(o.model.changed), error_over_tolerance=miss(o, o.tested),
                 by_group={**{g: miss(o, [k for k in keys if k in o.tested]) for g, keys in CLAIM_GROUPS.items()},
                           "pid_check": miss(o, [c.key for c in PID_CHECKS])})
            for o in tied]


@dataclass
class Profile:
    """The winner's predictions across what the PID evidence leaves free.

    Attributes
    ----------
    points : list of Outcome
        The winner re-fitted at each profile point (stiction, noise level, Table 2 reference).
    labels : list of str
        What each point moved (``"static_ratio=1.5"``).
    low, high : dict
        Claim key -> smallest and largest value over the points.
    coulomb_scale : (float, float)
        Range of the fitted Coulomb level over the points [x Table 1].
    """

    points: list
    labels: list
    low: dict
    high: dict
    coulomb_scale: tuple


def profile(winner: Outcome) -> Profile:
    """Move what the PID evidence does not pin, refit the friction at each point, and collect the band.

    The points: stiction ratio F_s / F_c over :data:`PROFILE_STATIC_RATIOS` (physical bound
    1-2), the rest at the winner's; and every combination of the noise level (over
    :data:`PROFILE_NOISE_LSB` when the winner's noise reading is on), the Table 2 reference and
    the Table 2 signal readings (:data:`PROFILE_READINGS`), which the PID row cannot tell apart
    once the friction is refitted.
    """
    base = winner.model
    moved = [(f"static_ratio={v:g}", replace(base, static_ratio=v)) for v in PROFILE_STATIC_RATIOS]
    levels = PROFILE_NOISE_LSB if base["noise"] != "none" else (base.noise_lsb,)
    for lsb in levels:
        for names in itertools.product(*(tuple(r.name for r in READINGS[c]) for c in PROFILE_READINGS)):
            readings = {**dict(base.readings), **dict(zip(PROFILE_READINGS, names))}
            label = ", ".join([f"noise_lsb={lsb:g}"] * (base["noise"] != "none")
                              + [f"{c}={n}" for c, n in zip(PROFILE_READINGS, names)])
            moved.append((label, replace(base, noise_lsb=lsb, readings=tuple(readings.items()))))
    labels = [label for label, _ in moved]
    models = [m for _, m in moved]
    points = [outcome(replace(m, coulomb_scale=1.0)) for m in models]
    keys = list(CLAIMS)
    low = {k: min(p.values[k] for p in points) for k in keys}
    high = {k: max(p.values[k] for p in points) for k in keys}
    scales = [p.model.coulomb_scale for p in points]
    return Profile(points=points, labels=labels, low=low, high=high, coulomb_scale=(min(scales), max(scales)))
