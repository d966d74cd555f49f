"""Shared assertions of the coursework tests: a wrong answer gets "not yet" and never the answer."""
from __future__ import annotations

from npid_lib.coursework import check


def printed_forms(value: float) -> list[str]:
    """How a student would write the number: a few roundings."""
    return [f"{value:.2f}", f"{value:.3f}", f"{value:.3g}", f"{value:.4g}"]


def not_yet_line(capsys, exercise_id: str, wrong) -> str:
    """The one line ``check`` prints for ``wrong``, asserted to be a "not yet"."""
    capsys.readouterr()
    assert not check(exercise_id, wrong)
    line = capsys.readouterr().out
    assert line.startswith(f"Exercise {exercise_id}: not yet"), line
    return line


def assert_not_yet_without(exercise_id: str, answer, *shown: str, capsys) -> None:
    """``answer`` is not yet right, and none of the texts ``shown`` is in the message."""
    line = not_yet_line(capsys, exercise_id, answer)
    for text in shown:
        assert text not in line


def not_yet_without_answer(capsys, exercise_id: str, wrong, value=None) -> None:
    """``wrong`` is not yet right, and the message holds no rounding of the expected ``value``."""
    line = not_yet_line(capsys, exercise_id, wrong)
    if value is not None:
        for form in printed_forms(value):
            assert form not in line
