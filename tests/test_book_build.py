"""book/build.py without a browser: chapters from notebooks/ and the README, the student edition's
outputs, the cross-link rewrite, the maths rewrite, and `make book`'s EDITION check."""
from __future__ import annotations

import importlib.util
import json
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]


def _book_module():
    spec = importlib.util.spec_from_file_location("npid_book_build", REPO / "book" / "build.py")
    mod = sys.modules.get(spec.name)
    if mod is None:
        mod = importlib.util.module_from_spec(spec)
        sys.modules[spec.name] = mod
        spec.loader.exec_module(mod)
    return mod


book = _book_module()


def _nb(*cells) -> dict:
    return {"cells": list(cells), "metadata": {}, "nbformat": 4, "nbformat_minor": 5}


def _md(text, id="m"):
    return {"cell_type": "markdown", "id": id, "metadata": {}, "source": text}


def _code(src, id, outputs=(), nbgrader=None):
    meta = {"nbgrader": nbgrader} if nbgrader else {}
    return {"cell_type": "code", "id": id, "metadata": meta, "source": src, "outputs": list(outputs),
            "execution_count": 1 if outputs else None}


def test_every_notebook_is_a_chapter_in_number_order_with_its_paper_section():
    chs = book.chapters()
    on_disk = sorted(p.stem for p in (REPO / "notebooks").glob("[0-9][0-9]-*.ipynb"))
    assert [c.stem for c in chs] == on_disk
    by = {c.stem: c for c in chs}
    assert by["03-theorem1-regulator"].paper == "§2.1, Eqns (4)-(18)"
    assert by["03-theorem1-regulator"].title.startswith("03 · Theorem 1")
    assert by["03-theorem1-regulator"].toc_title.endswith("[§2.1, Eqns (4)-(18)]")
    toc = book.toc_yaml(chs)
    assert toc.count("- file: ") == len(on_disk)


def test_a_new_notebook_without_a_readme_row_stops_the_build(tmp_path):
    nbs = tmp_path / "notebooks"
    nbs.mkdir()
    (nbs / "14-calibration.ipynb").write_text(json.dumps(_nb(_md("# 14 · Calibration"))))
    readme = tmp_path / "README.md"
    readme.write_text("| notebook | what | paper |\n|---|---|---|\n")
    with pytest.raises(book.BookError, match="14-calibration.ipynb has no row in README.md"):
        book.chapters(nbs, readme)
    readme.write_text("| [14-calibration](notebooks/14-calibration.ipynb) | identify the plant | §6, Eqn (32) |\n")
    (ch,) = book.chapters(nbs, readme)
    assert (ch.title, ch.paper, ch.summary) == ("14 · Calibration", "§6, Eqn (32)", "identify the plant")


def test_student_edition_keeps_the_outputs_of_untouched_cells_only():
    out = [{"output_type": "stream", "name": "stdout", "text": "42\n"}]
    source = _nb(_code("x = 1\nprint(42)", "a", out),
                 _code("# answer\n### BEGIN SOLUTION\nanswer = 3\n### END SOLUTION", "b", out, {"solution": True}),
                 _code('assert check("1.1", answer)', "c", out, {"grade": True, "solution": False}),
                 _code("print(answer)", "d", out))
    edition = _nb(_code("x = 1\nprint(42)", "a"), _code("# answer\n# YOUR CODE HERE\nraise NotImplementedError()", "b"),
                  _code('assert check("1.1", answer)', "c", nbgrader={"grade": True, "solution": False}),
                  _code("print(answer)  # changed", "d"))
    edition["cells"][1]["metadata"] = {"nbgrader": {"solution": True}}
    got = book.restore_outputs(source, edition, "x.ipynb")
    assert [len(c["outputs"]) for c in got["cells"]] == [1, 0, 0, 0]


def test_lab_anchors_become_myst_anchors_and_a_missing_heading_stops_the_build():
    nbs = {"01-a": _nb(_md("See [there](02-b.ipynb#5.-Friction-compensation-on-the-servo) and [up](#Intro)."),
                       _md("## Intro", "h")),
           "02-b": _nb(_md("## 5. Friction compensation on the servo"))}
    assert book.rewrite_links(nbs) == 2
    text = nbs["01-a"]["cells"][0]["source"]
    assert "(02-b.ipynb#5-friction-compensation-on-the-servo)" in text and "(#intro)" in text
    bad = {"01-a": _nb(_md("[x](02-b.ipynb#No-such-heading)")), "02-b": _nb(_md("## Other"))}
    with pytest.raises(book.BookError, match="no such heading"):
        book.rewrite_links(bad)


def test_tagged_multiline_display_maths_becomes_an_unnumbered_equation():
    nbs = {"x": _nb(_md("Rule:\n\n$$a = \\begin{cases}1\\\\2\\end{cases} \\tag{3}$$\n\nText $$b$$ and $$c$$."))}
    assert book.tagged_display_maths(nbs) == 1
    text = nbs["x"]["cells"][0]["source"]
    assert "\\begin{equation*}\na = \\begin{cases}1\\\\2\\end{cases} \\tag{3}\n\\end{equation*}" in text
    assert "Text $$b$$ and $$c$$." in text


def test_dashboards_keep_their_snapshot_and_say_how_to_run_live():
    view = {"output_type": "execute_result", "execution_count": 1, "metadata": {},
            "data": {book.WIDGET_VIEW: {"model_id": "abc"}, "image/png": "iVBOR", "text/plain": "Dashboard"}}
    nb = _nb(_code("d = dash()", "a", [view]))
    nb["metadata"]["widgets"] = {book.WIDGET_STATE: {}}
    assert book.static_dashboards(nb, "12-live-sweep.ipynb") == 1
    assert set(nb["cells"][0]["outputs"][0]["data"]) == {"image/png", "text/plain"}
    assert "make dashboards" in nb["cells"][1]["source"] and "widgets" not in nb["metadata"]
    assert {"12", "13"} <= {p.name[:2] for p in book.dashboards()}


@pytest.mark.parametrize("edition", ["teacher", "student instructor", ""])
def test_make_book_refuses_a_bad_edition_in_one_line(edition):
    done = subprocess.run(["make", "--no-print-directory", "-n", "book", f"EDITION={edition}"], cwd=REPO,
                          capture_output=True, text=True)
    assert done.returncode == 2 and done.stdout == ""
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and "EDITION must be student or instructor" in lines[0] and repr(edition) in lines[0]


def test_build_refuses_a_bad_edition():
    with pytest.raises(book.BookError, match="EDITION must be one of student, instructor"):
        book.build("teacher")
