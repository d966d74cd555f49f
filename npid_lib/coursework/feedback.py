"""Checks that tell a student "right" or "not yet" (with a hint), never the answer itself.

Each exercise of a notebook is registered once, in the coursework module of its notebook
(``npid_lib.coursework.nb01`` ... ``nb13``), as an :class:`Exercise`: an id such as ``"01.2"``,
what kind of answer it wants, how the expected answer is **computed** from the library (never
typed in), the tolerance, and a hint. A notebook's check cell calls :func:`check`:

>>> check("01.2", answer_2)          # doctest: +SKIP
Exercise 01.2: right.

which prints one line and returns True or False; the nbgrader test cell of the exercise is
``assert check("01.2", answer_2)``, so the autograder counts it.

Kinds of answer
---------------
``number``      a float (or an array) compared with the expected value to ``rel``/``abs``;
``expression``  a sympy expression: right when ``simplify(answer - expected) == 0``
                (``sympy.Matrix`` too: every entry);
``choice``      one of a few strings (a prediction such as ``"larger"``), compared exactly
                after ``strip().lower()``.

A wrong answer prints the exercise's hint and, for numbers, only which way it is off (the sign,
too large or too small in magnitude, or close but outside the tolerance): never by how much,
since a factor together with the student's own number would give the answer away.

This module is numbers only; it draws nothing.
"""
from __future__ import annotations

import importlib
from dataclasses import dataclass
from typing import Any, Callable

import numpy as np

#: Kinds of answer an exercise may want.
KINDS = ("number", "expression", "choice")
#: Notebook numbers whose exercises live in ``npid_lib.coursework.nbNN``.
NOTEBOOKS = tuple(f"{i:02d}" for i in range(1, 15))


class ExerciseError(ValueError):
    """An unknown exercise id, or an answer of the wrong kind (a mistake in the cell, not the answer)."""


@dataclass(frozen=True)
class Exercise:
    """One self-checking exercise.

    Parameters
    ----------
    id : str
        ``"NN.k"``: notebook NN, exercise k.
    kind : {"number", "expression", "choice"}
        What the answer is.
    expected : callable
        Computes the expected answer from the library (called at check time, never stored).
    hint : str
        Printed with "not yet": where to look, not the answer.
    rel, abs : float
        Tolerances of a ``number`` answer (``numpy.isclose``).
    choices : tuple of str
        The allowed answers of a ``choice`` exercise.
    """

    id: str
    kind: str
    expected: Callable[[], Any]
    hint: str
    rel: float = 1e-3
    abs: float = 0.0
    choices: tuple = ()

    def __post_init__(self) -> None:
        if self.kind not in KINDS:
            raise ExerciseError(f"kind: expected one of {KINDS}, got {self.kind!r}")

    def is_right(self, answer) -> tuple[bool, str]:
        """(right?, the extra words of a "not yet" line) for ``answer``."""
        if self.kind == "number":
            return _number(answer, self.expected(), self.rel, self.abs)
        if self.kind == "expression":
            return _expression(answer, self.expected())
        return _choice(answer, self.expected(), self.choices)


def _number(answer, expected, rel: float, abs_: float) -> tuple[bool, str]:
    try:
        a = np.asarray(answer, dtype=float)
    except (TypeError, ValueError):
        raise ExerciseError(f"expected a number (or an array of numbers), got {answer!r}") from None
    e = np.asarray(expected, dtype=float)
    if a.shape != e.shape:
        raise ExerciseError(f"expected an answer of shape {e.shape}, got shape {a.shape}")
    if not np.all(np.isfinite(a)):
        return False, "the answer is not a finite number"
    if np.all(np.isclose(a, e, rtol=rel, atol=abs_)):
        return True, ""
    if a.shape == () and e != 0 and a != 0:
        ratio = float(a / e)
        if ratio < 0:
            return False, "the sign is wrong"
        if abs(ratio - 1) <= 0.1:
            return False, "close, but not within the tolerance"
        return False, "too large in magnitude" if ratio > 1 else "too small in magnitude"
    return False, ""


def _expression(answer, expected) -> tuple[bool, str]:
    import sympy as sp

    try:
        diff = sp.simplify(sp.sympify(answer) - sp.sympify(expected))
    except (sp.SympifyError, TypeError, ValueError):
        raise ExerciseError(f"expected a sympy expression, got {answer!r}") from None
    zero = diff.is_zero_matrix if isinstance(diff, sp.MatrixBase) else diff == 0
    if zero:
        return True, ""
    given, wanted = sp.sympify(answer).free_symbols, sp.sympify(expected).free_symbols
    same_names = {s.name for s in given} == {s.name for s in wanted}
    if same_names and given != wanted:  # e.g. sp.symbols("k") where the question says positive=True
        return False, "your symbols lack the assumptions the question gives them, e.g. positive=True"
    return False, ""


def _choice(answer, expected, choices: tuple) -> tuple[bool, str]:
    if not isinstance(answer, str):
        raise ExerciseError(f"expected one of {list(choices)} as a string, got {answer!r}")
    given = answer.strip().lower()
    if choices and given not in choices:
        raise ExerciseError(f"expected one of {list(choices)}, got {answer!r}")
    return given == str(expected).strip().lower(), ""


def exercise(exercise_id: str) -> Exercise:
    """The registered exercise ``"NN.k"`` (from ``npid_lib.coursework.nbNN``)."""
    if not isinstance(exercise_id, str) or "." not in exercise_id:
        raise ExerciseError(f"exercise_id: expected 'NN.k' (notebook, exercise), got {exercise_id!r}")
    nb = exercise_id.split(".", 1)[0]
    if nb not in NOTEBOOKS:
        raise ExerciseError(f"exercise_id: no notebook {nb!r}; expected one of {NOTEBOOKS[0]}..{NOTEBOOKS[-1]}")
    try:
        module = importlib.import_module(f"npid_lib.coursework.nb{nb}")
    except ModuleNotFoundError:
        raise ExerciseError(f"exercise_id: notebook {nb} has no exercises yet") from None
    found = {e.id: e for e in module.EXERCISES}
    if exercise_id not in found:
        raise ExerciseError(f"exercise_id: expected one of {sorted(found)}, got {exercise_id!r}")
    return found[exercise_id]


def check(exercise_id: str, answer) -> bool:
    """Print whether ``answer`` to exercise ``exercise_id`` is right, with a hint when not; return it.

    The answer itself is never printed. A mistake in the cell (an unknown exercise id, an
    answer of the wrong kind or shape) raises :class:`ExerciseError` saying what was expected.
    """
    ex = exercise(exercise_id)
    right, detail = ex.is_right(answer)
    if right:
        print(f"Exercise {ex.id}: right.")
    else:
        print(f"Exercise {ex.id}: not yet" + (f" ({detail})" if detail else "") + f". Hint: {ex.hint}")
    return right

