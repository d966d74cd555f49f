"""Notebook 11's fixed-width tables of the Table 2 residual, as lines of text.

:func:`residual_map_lines` prints a :class:`~npid_lib.experiments.table2.ResidualMap` (the
residual over frequency or amplitude, friction off in brackets) and
:func:`sensitivity_lines` the residual for each assumption swept by
:func:`~npid_lib.experiments.sensitivity.sensitivity`, beside the paper's. Each returns a list
of lines; the notebook prints them (``print("\\n".join(lines))``).

This module is numbers only; it draws nothing.
"""
from __future__ import annotations

from typing import Sequence

import numpy as np

from .sensitivity import Sensitivity
from .table2 import ResidualMap

__all__ = ["residual_map_lines", "sensitivity_lines"]


def _m1_heads(m1, width: int) -> str:
    return " ".join(f"{'m1=' + format(m, 'g'):>{width}s}" for m in m1)


def residual_map_lines(rmap: ResidualMap, label: str, rows: Sequence[float] | None = None,
                       ratio: bool = False) -> list[str]:
    """The residual [mrad] for each m1 (columns) and swept value (rows), friction off in brackets.

    Parameters
    ----------
    rmap : ResidualMap
        From :func:`~npid_lib.experiments.table2.table2_frequency_dependence` or
        :func:`~npid_lib.experiments.table2.table2_amplitude_dependence`.
    label : str
        Heading of the first column, e.g. ``"w [rad/s]"``.
    rows : sequence of float, optional
        The swept values to print (default all).
    ratio : bool
        Add a last column: the largest m1's residual over the PID's (friction on) [1].

    Returns
    -------
    list of str
        A heading line, then one line per row.
    """
    width = max(len(label), 8)
    head = f"{label:>{width}s} " + _m1_heads(rmap.m1, 14)
    lines = [head + (f"   m1={rmap.m1[-1]:g}/PID" if ratio else "")]
    for j, v in enumerate(rmap.values):
        if rows is not None and v not in rows:
            continue
        on, off = 1e3 * rmap.residual_rad[:, j], 1e3 * rmap.residual_no_friction_rad[:, j]
        cells = " ".join(f"{a:6.2f} ({b:4.2f})" for a, b in zip(on, off))
        tail = f"   {rmap.residual_rad[-1, j] / rmap.residual_rad[0, j]:8.2f}" if ratio else ""
        lines.append(f"{v:{width}g} {cells}{tail}")
    return lines


def sensitivity_lines(studies: Sequence[Sensitivity], paper_residual_rad) -> list[str]:
    """Table 2's residual [mrad] for each value of each assumption swept, under the paper's row.

    Parameters
    ----------
    studies : sequence of Sensitivity
        One per assumption (:func:`~npid_lib.experiments.sensitivity.sensitivity`), all over
        the same m1 values, the first 0.
    paper_residual_rad : array_like
        Table 2 as printed, for the same m1 [rad].

    Returns
    -------
    list of str
        A heading, the paper's row, then one row per value swept; ``*`` marks the simulator's
        default and the last column is the largest m1's residual over the PID's [1].
    """
    if not studies:
        raise ValueError("studies: expected at least one Sensitivity, got none")
    m1 = studies[0].m1
    paper = np.asarray(paper_residual_rad, dtype=float)
    lines = [f"{'assumption':16s} {'value':>8s}  " + _m1_heads(m1, 7) + f"   m1={m1[-1]:g}/PID   [mrad]",
             f"{'paper':16s} {'':>8s}  " + " ".join(f"{1e3 * v:7.2f}" for v in paper)
             + f"   {paper[-1] / paper[0]:8.2f}"]
    for s in studies:
        for i, v in enumerate(s.values):
            mark = "*" if v == s.default else " "
            r = s.residual_rad[i]
            lines.append(f"{s.parameter:16s} {v:8.4g}{mark} " + " ".join(f"{1e3 * x:7.2f}" for x in r)
                         + f"   {r[-1] / r[0]:8.2f}")
    return lines
