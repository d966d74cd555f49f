"""The course: student editions and autograding of the notebooks with nbgrader.

The notebooks in ``notebooks/`` are the instructor sources: each exercise has a solution region
(``### BEGIN SOLUTION`` ... ``### END SOLUTION``) in a cell nbgrader marks as a solution, and an
autograder test cell (``assert check("NN.k", answer)``, locked, with points). nbgrader does the
work; this script only lays out its course folder and reads its gradebook.

``python course/build.py assignments``
    copies the sources into ``build/course/source/npid/`` and runs ``nbgrader
    generate_assignment``: the student editions land in ``build/course/release/npid/`` (solutions
    and hidden tests removed, outputs cleared). Fails if an edition still holds a solution
    region or a hidden test.
``python course/build.py grade-check``
    submits the instructor sources (student ``solution``) and the untouched student editions
    (student ``blank``), runs ``nbgrader autograde`` on both, and writes
    ``build/course/grades.json``: one object per notebook with ``notebook``, ``max_score``,
    ``solution_score``, ``blank_score`` and ``tests`` (autograded test cells). Fails unless every
    notebook has ``solution_score == max_score > 0``, ``blank_score == 0`` and ``tests >= 3``.
``python course/build.py student [DIR]``
    copies the student editions into DIR (default ``student/``, git-ignored) without overwriting
    a notebook already there, so a student's work is never lost.
"""
from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

PROJECT = Path(__file__).resolve().parents[1]
NOTEBOOKS = PROJECT / "notebooks"
#: The course folder (``NPID_COURSE_ROOT`` overrides it, e.g. to grade a few notebooks on the side).
ROOT = Path(os.environ.get("NPID_COURSE_ROOT") or PROJECT / "build" / "course").resolve()
#: Notebook numbers to include (``NPID_COURSE_NOTEBOOKS=02,03``); all by default.
ONLY = tuple(n.strip() for n in os.environ.get("NPID_COURSE_NOTEBOOKS", "").split(",") if n.strip())
ASSIGNMENT = "npid"
STUDENTS = ("solution", "blank")
#: Markers that must never reach a student edition.
FORBIDDEN = ("BEGIN SOLUTION", "END SOLUTION", "BEGIN HIDDEN TESTS", "END HIDDEN TESTS")
#: Seconds one notebook cell may run under the autograder.
CELL_TIMEOUT_S = 600


def nbgrader(*args: str) -> None:
    """Run one nbgrader command on the course folder; its log goes to build/course/nbgrader.log."""
    cmd = [sys.executable, "-m", "nbgrader", *args, f"--CourseDirectory.root={ROOT}",
           f"--CourseDirectory.db_url=sqlite:///{ROOT / 'gradebook.db'}"]
    with (ROOT / "nbgrader.log").open("a") as log:
        log.write("$ " + " ".join(cmd) + "\n")
        log.flush()
        # nbgrader runs the `alembic` command it installed: the interpreter's bin folder goes first on PATH
        env = dict(os.environ, PATH=os.pathsep.join([str(Path(sys.executable).parent), os.environ.get("PATH", "")]))
        done = subprocess.run(cmd, stdout=log, stderr=subprocess.STDOUT, cwd=ROOT, env=env)
    if done.returncode != 0:
        raise SystemExit(f"course: nbgrader {args[0]} failed (exit {done.returncode}); see {ROOT / 'nbgrader.log'}")


def sources() -> list[Path]:
    """The instructor notebooks, in reading order."""
    return [p for p in sorted(NOTEBOOKS.glob("[0-9][0-9]-*.ipynb")) if not ONLY or p.name[:2] in ONLY]


def assignments() -> list[Path]:
    """Generate the student editions; return their paths."""
    if ROOT.exists():
        shutil.rmtree(ROOT)
    src = ROOT / "source" / ASSIGNMENT
    src.mkdir(parents=True)
    for nb in sources():
        shutil.copy2(nb, src / nb.name)
    nbgrader("db", "assignment", "add", ASSIGNMENT)
    nbgrader("generate_assignment", ASSIGNMENT, "--force")
    editions = sorted((ROOT / "release" / ASSIGNMENT).glob("*.ipynb"))
    if [p.name for p in editions] != [p.name for p in sources()]:
        raise SystemExit(f"course: expected a student edition of every notebook, got {[p.name for p in editions]}")
    leaks = [f"{p.name}: {m}" for p in editions for m in FORBIDDEN if m in p.read_text()]
    if leaks:
        raise SystemExit("course: a student edition still holds " + "; ".join(leaks))
    print(f"course: {len(editions)} student editions in {editions[0].parent}")
    return editions


def _test_cells(nb_path: Path) -> int:
    """Autograded test cells of a notebook: code cells nbgrader grades."""
    cells = json.loads(nb_path.read_text())["cells"]
    return sum(1 for c in cells if c["cell_type"] == "code" and c.get("metadata", {}).get("nbgrader", {}).get("grade"))


def grade_check() -> list[dict]:
    """Autograde the solutions and the blank editions; write and check build/course/grades.json."""
    assignments()  # always from the current sources (a stale gradebook would not match them)
    for student in STUDENTS:
        folder = ROOT / "submitted" / student / ASSIGNMENT
        if folder.exists():
            shutil.rmtree(folder)
        folder.mkdir(parents=True)
        origin = ROOT / ("source" if student == "solution" else "release") / ASSIGNMENT
        for nb in sorted(origin.glob("*.ipynb")):
            shutil.copy2(nb, folder / nb.name)
        nbgrader("db", "student", "add", student)
    nbgrader("autograde", ASSIGNMENT, "--force", f"--ExecutePreprocessor.timeout={CELL_TIMEOUT_S}")

    from nbgrader.api import Gradebook

    rows = []
    with Gradebook(f"sqlite:///{ROOT / 'gradebook.db'}") as gb:
        for nb in sources():
            name = nb.stem
            score = {s: gb.find_submission_notebook(name, ASSIGNMENT, s) for s in STUDENTS}
            rows.append(dict(notebook=name, max_score=float(score["solution"].max_score),
                             solution_score=float(score["solution"].score), blank_score=float(score["blank"].score),
                             tests=_test_cells(nb)))
    (ROOT / "grades.json").write_text(json.dumps(rows, indent=2) + "\n")
    bad = [r for r in rows if not (r["solution_score"] == r["max_score"] > 0 and r["blank_score"] == 0
                                   and r["tests"] >= 3)]
    for r in rows:
        flag = "" if r not in bad else "   <- expected solution = max > 0, blank = 0, tests >= 3"
        print(f"{r['notebook']:42s} max {r['max_score']:4.1f}  solution {r['solution_score']:4.1f}  "
              f"blank {r['blank_score']:4.1f}  tests {r['tests']:2d}{flag}")
    if bad:
        raise SystemExit(f"course: {len(bad)} notebook(s) do not grade as expected; see {ROOT / 'grades.json'}")
    print(f"course: every notebook grades as expected; wrote {ROOT / 'grades.json'}")
    return rows


def student(target: str = "student") -> Path:
    """Copy the student editions into ``target`` (never overwriting a notebook already there)."""
    editions = ROOT / "release" / ASSIGNMENT
    if not editions.is_dir():
        assignments()
    dest = PROJECT / target
    dest.mkdir(exist_ok=True)
    new = [p for p in sorted(editions.glob("*.ipynb")) if not (dest / p.name).exists()]
    for p in new:
        shutil.copy2(p, dest / p.name)
    kept = len(list(editions.glob("*.ipynb"))) - len(new)
    print(f"course: {len(new)} student notebooks copied to {dest.relative_to(PROJECT)}/"
          + (f", {kept} already there left as they were" if kept else ""))
    return dest


def main(argv: list[str]) -> int:
    commands = {"assignments": assignments, "grade-check": grade_check, "student": student}
    if not argv or argv[0] not in commands:
        print(f"usage: python course/build.py {{{','.join(commands)}}} [DIR]", file=sys.stderr)
        return 2
    commands[argv[0]](*argv[1:])
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
