"""coursework layer: the notebooks' exercises, each checked against an answer the library computes.

* :mod:`.feedback` - :func:`check` ("right" / "not yet" + hint, never the answer), :class:`Exercise`.
* :mod:`.nb01` ... :mod:`.nb13`, :mod:`.nb15` - each notebook's exercises (``EXERCISES``), the expected answer of
  each computed from the maths layers.

The instructor sources are the notebooks themselves (solution regions and nbgrader test cells);
``make assignments`` makes the student editions and ``make grade-check`` autogrades both.
"""
from .feedback import Exercise, ExerciseError, check, exercise

__all__ = ["Exercise", "ExerciseError", "check", "exercise"]
