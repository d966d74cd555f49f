"""Build the cells of a self-checking exercise with the nbgrader metadata the course needs.

An exercise in an instructor notebook is, in order:

1. ``question(text)``: a markdown cell stating the exercise (what to compute, in which variable);
2. ``answer(exercise_id, code)``: the student's code cell; ``code`` holds the solution between
   ``### BEGIN SOLUTION`` / ``### END SOLUTION`` (nbgrader replaces that region by
   ``raise NotImplementedError()`` in the student edition);
3. ``check(exercise_id, variable)``: the locked, autograded cell ``assert check("NN.k", variable)``
   (1 point), which prints "right" or "not yet" with a hint;

or, for a free-text exercise, ``question(text)`` then ``explain(exercise_id, model_answer)``: a
markdown cell with the model answer, graded by hand with 0 points (so it never changes a score),
replaced by "YOUR ANSWER HERE" in the student edition.

Use from a notebook-editing script::

    import nbformat, sys; sys.path.insert(0, "course"); import cells
    nb = nbformat.read(path, as_version=4)
    nb.cells += [cells.question("..."), cells.answer("01.1", "..."), cells.check("01.1", "answer_1")]
    nbformat.write(nb, path)
"""
from __future__ import annotations

import nbformat


def _grade_id(exercise_id: str, part: str) -> str:
    return f"ex{exercise_id.replace('.', '-')}-{part}"


def _meta(grade_id: str, *, grade: bool, solution: bool, locked: bool, points: float | None = None) -> dict:
    meta = {"grade": grade, "grade_id": grade_id, "locked": locked, "schema_version": 3, "solution": solution,
            "task": False}
    if points is not None:
        meta["points"] = points
    return {"nbgrader": meta}


def question(text: str) -> nbformat.NotebookNode:
    """The markdown cell that states an exercise."""
    return nbformat.v4.new_markdown_cell(text)


def answer(exercise_id: str, code: str) -> nbformat.NotebookNode:
    """The student's code cell; ``code`` must hold a ``### BEGIN SOLUTION`` ... ``### END SOLUTION`` region."""
    if "### BEGIN SOLUTION" not in code or "### END SOLUTION" not in code:
        raise ValueError(f"code: expected a '### BEGIN SOLUTION' ... '### END SOLUTION' region, got {code!r}")
    return nbformat.v4.new_code_cell(code, metadata=_meta(_grade_id(exercise_id, "answer"), grade=False,
                                                            solution=True, locked=False))


def check(exercise_id: str, variable: str, points: float = 1.0, extra: str = "") -> nbformat.NotebookNode:
    """The locked autograder cell ``assert check("NN.k", variable)`` (``extra``: more lines after it)."""
    code = f'assert check("{exercise_id}", {variable})' + (f"\n{extra}" if extra else "")
    return nbformat.v4.new_code_cell(code, metadata=_meta(_grade_id(exercise_id, "check"), grade=True,
                                                            solution=False, locked=True, points=points))


def explain(exercise_id: str, model_answer: str) -> nbformat.NotebookNode:
    """The free-text answer cell: the model answer here, "YOUR ANSWER HERE" for students (0 points)."""
    return nbformat.v4.new_markdown_cell(model_answer, metadata=_meta(_grade_id(exercise_id, "explain"), grade=True,
                                                                      solution=True, locked=False, points=0))
