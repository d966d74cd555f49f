"""book/build.py without a browser: chapters from notebooks/ and the README, the student edition's
outputs, the cross-link rewrite, the maths rewrite, nbval's directives, the dashboards' snapshots,
the landing page, the MathJax font faces, the apps of book/dashboards.py, and `make book`'s
EDITION check (and that it checks nothing for other targets)."""
from __future__ import annotations

import json
import subprocess
from pathlib import Path

import pytest

from book_helpers import book_script

REPO = Path(__file__).resolve().parents[1]


book = book_script("build")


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


def test_html_anchors_are_link_targets():
    nbs = {"01-a": _nb(_md("[s6](02-b.ipynb#section-6), [none](02-b.ipynb#section-9)")),
           "02-b": _nb(_md('<a id="section-6"></a>\n\n## 6. $Q_{k_1}$, Eqns (16) and (34)'))}
    with pytest.raises(book.BookError, match="#section-9 in 02-b, which has no such heading or anchor"):
        book.rewrite_links(nbs)
    nbs["01-a"]["cells"][0]["source"] = "[s6](02-b.ipynb#section-6)"
    assert book.rewrite_links(nbs) == 1
    assert "(02-b.ipynb#" + book.myst_anchor("6. $Q_{k_1}$, Eqns (16) and (34)") + ")" in nbs["01-a"]["cells"][0]["source"]


def test_the_cross_links_named_by_section_reach_it():
    nbs = book.instructor_editions(book.chapters())
    book.rewrite_links(nbs)  # a missing anchor would stop it
    text = {stem: "".join("".join(c["source"]) for c in nb["cells"]) for stem, nb in nbs.items()}
    assert "[notebook 01, section 6](01-srv02b-design.ipynb#6-" in text["08-figure8-sectors"]
    assert "[Notebook 04, section 7](04-theorem2-tracking.ipynb#7-" in text["10-figures5-7-frequency-sweep"]


def test_next_notebook_lines_link_the_next_notebook():
    chs = book.chapters()
    for ch, nxt in zip(chs[:13], chs[1:14]):
        text = "".join("".join(c["source"]) for c in json.loads(ch.path.read_text())["cells"]
                       if c["cell_type"] == "markdown")
        assert f"Next notebook: [**{nxt.stem[:2]} · " in text and f"]({nxt.path.name})" in text, ch.stem
        assert "This is the last notebook" not in text, ch.stem


def test_nbval_directives_are_not_in_the_book():
    nbs = {"x": _nb(_code("# NBVAL_IGNORE_OUTPUT\nd = dash()\n  # NBVAL_SKIP\nx = 1  # NBVAL_ not a directive", "a"))}
    assert book.strip_nbval(nbs) == 2
    assert nbs["x"]["cells"][0]["source"] == "d = dash()\nx = 1  # NBVAL_ not a directive"


def test_landing_page_points_only_at_what_it_holds():
    page = " ".join(book.landing_page(book.chapters(), "student").split())
    assert "## Coursework" in page and "see *Coursework* below" in page
    assert "Course site and apps" not in page and "a clone of the suite's repository" in page
    assert book.html_dir("student") == book.HTML and book.html_dir("instructor") != book.HTML


def test_mathjax_native_mml_faces_ask_for_no_file():
    book.check_native_mml_faces(book.mathjax_source())  # the shipped MathJax declares those six
    faces = book.native_mml_font_faces()
    assert len(faces) == 6 and all("url(" not in f["src"] and f["src"].startswith("local(") for f in faces.values())
    cfg = json.loads(book.config_yaml("student"))["sphinx"]["config"]["mathjax2_config"]
    assert cfg["NativeMML"]["styles"] == faces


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


def test_a_snapshot_that_repeats_the_figure_above_is_not_shown_twice():
    """Notebook 12 draws its default figure, then stores the dashboard's snapshot of the same."""
    for stem, repeated in (("12-live-sweep", True), ("13-sector-explorer", False)):
        nb = json.loads((book.NOTEBOOKS / f"{stem}.ipynb").read_text())
        pngs = sum("image/png" in o.get("data", {}) for c in nb["cells"] for o in c.get("outputs", []))
        assert book.static_dashboards(nb, f"{stem}.ipynb") == 1
        left = sum("image/png" in o.get("data", {}) for c in nb["cells"] for o in c.get("outputs", []))
        notes = [c["source"] for c in nb["cells"] if c.get("id", "").startswith("npid-book-live")]
        assert left == pngs - repeated and ("the figure above" in notes[0]) == repeated, stem


def test_an_app_is_the_dashboard_without_the_coursework(tmp_path):
    dash = book_script("dashboards")
    apps = dash.build_apps(book.NOTEBOOKS, tmp_path / "apps")
    assert sorted(p.name for p in (tmp_path / "apps").iterdir()) == sorted(p.name for p in book.dashboards())
    for app in apps:
        source = json.loads((book.NOTEBOOKS / app.name).read_text())
        cells = json.loads(app.read_text())["cells"]
        text = "".join("".join(c["source"]) for c in cells)
        assert "Exercise" not in text and "BEGIN SOLUTION" not in text and "Run All Cells" not in text
        assert not [c for c in cells if "nbgrader" in c["metadata"]] and len(cells) < len(source["cells"]) / 3
        assert cells[0]["source"] == source["cells"][0]["source"]  # the title cell
        assert dash.APP_NOTE in text
        view = [c for c in source["cells"] if c["cell_type"] == "code"
                and any(book.WIDGET_VIEW in o.get("data", {}) for o in c.get("outputs", []))]
        assert view[0]["source"] in [c["source"] for c in cells]


def test_an_app_keeps_the_cells_its_dashboard_needs_and_no_exercise():
    dash = book_script("dashboards")
    view = {"output_type": "execute_result", "metadata": {}, "data": {book.WIDGET_VIEW: {"model_id": "a"}}}
    nb = _nb(_md("# 99 · T", "t"), _code("%matplotlib inline\nimport w", "s"), _md("## Derivation", "d"),
             _code("k = 2\nprint(k)", "k"), _code("unused = 3", "u"), _md("## The dashboard\n\nIt shows k.", "x"),
             _code("w.dash(k)", "v", [view]), _md("## Exercises", "e"), _code("answer = k", "a"))
    app = dash.app_notebook(nb, "99.ipynb")
    assert [c["id"] for c in app["cells"]] == ["t", "s", "k", "x", "v"]
    nb["cells"][3]["metadata"]["nbgrader"] = {"solution": True}  # k now only in a graded cell
    with pytest.raises(dash.BookError, match=r"needs \[.k.\]"):
        dash.app_notebook(nb, "99.ipynb")


@pytest.mark.parametrize("edition", ["teacher", "student instructor", ""])
def test_make_book_refuses_a_bad_edition_in_one_line(edition):
    done = subprocess.run(["make", "--no-print-directory", "-n", "book", f"EDITION={edition}"], cwd=REPO,
                          capture_output=True, text=True)
    assert done.returncode == 2 and done.stdout == ""
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and "EDITION must be student or instructor" in lines[0] and repr(edition) in lines[0]


def test_the_edition_check_is_for_make_book_only():
    done = subprocess.run(["make", "--no-print-directory", "-n", "lab", "EDITION=teacher"], cwd=REPO,
                          capture_output=True, text=True)
    assert done.returncode == 0 and "EDITION" not in done.stderr


def test_build_refuses_a_bad_edition():
    with pytest.raises(book.BookError, match="EDITION must be one of student, instructor"):
        book.build("teacher")
