"""The course book: a static site of every notebook with its stored outputs (Jupyter Book 1).

``python book/build.py [student|instructor]`` (``make book [EDITION=instructor]``)
    lays out a Jupyter Book project in ``build/book/src/`` from what is in ``notebooks/`` and
    builds it with ``jupyter-book build`` (Sphinx + myst-nb, notebooks never executed) into
    ``build/book/html/`` (``index.html``, one page per notebook, a search page that works offline;
    its snippets need the site served over HTTP), the instructor edition into
    ``build/book/instructor/html/`` so that it never replaces the student site.

What is generated here, and from where (nothing is listed by hand):

* the chapters: every ``notebooks/NN-*.ipynb``, in number order (the README's reading order);
  a chapter's title is its notebook's first heading, followed in the table of contents by the
  paper section it teaches, read from the README's *Notebooks* table (its ``paper`` column, the
  one place that says it). A notebook without a README row stops the build with that message.
* the landing page: the README's opening paragraphs, its *Reading path*, *Coursework* and *Two
  commands* sections (its pointer to *Course site and apps* reworded), a table of the chapters,
  and where to run it all: a clone of the suite's repository.
* the edition: ``student`` (default) is built from nbgrader's release editions
  (``course/build.py assignments``, solutions and hidden tests removed). nbgrader's release
  clears every output; the outputs of the cells nbgrader left unchanged (same id, same source,
  not a solution or graded cell) are copied back from the committed notebook, so the page shows
  the outputs nbval checked and nothing that a solution or an autograder test printed.
  ``instructor`` is the committed notebooks as they are, solutions and their outputs included.
* the dashboards (notebooks with a stored ipywidgets view): the view is dropped and the static
  snapshot stored beside it in the same output is shown, with a note on ``make dashboards``.
  The widget state is not rendered: it would need ``@jupyter-widgets/html-manager`` and
  ipympl's front end from a CDN, and without a kernel the canvas would stay empty anyway.
* cross-links: notebooks link to each other as JupyterLab does (``07-x.ipynb#Heading-text``);
  each such anchor is rewritten to the heading's MyST anchor (an ``<a id="x"></a>`` just above
  a heading names that heading), and a link to a heading that does not exist stops the build.
* code cells: nbval's ``# NBVAL_...`` directive lines are left out of the book's copy.
* maths: MathJax 2.7 from the PyPI package ``jupyter-server-mathjax`` (pinned in
  environment.txt), copied into the site; the pages load nothing from the web (see
  ``native_mml_font_faces`` for the one font request its combined config would make).
"""
from __future__ import annotations

import copy
import json
import os
import re
import shutil
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path

PROJECT = Path(__file__).resolve().parents[1]
NOTEBOOKS = PROJECT / "notebooks"
README = PROJECT / "README.md"
OUT = PROJECT / "build" / "book"
SRC = OUT / "src"
HTML = OUT / "html"  #: the student edition's site (make book)
INSTRUCTOR_HTML = OUT / "instructor" / "html"  #: the instructor edition's, apart so it never replaces it
COURSE = OUT / "course"  #: nbgrader course folder of the book's student edition (not build/course)
EDITIONS = ("student", "instructor")
WIDGET_VIEW = "application/vnd.jupyter.widget-view+json"
WIDGET_STATE = "application/vnd.jupyter.widget-state+json"
#: MathJax 2 inside the site, under _static/ (the package's static/ folder copied as it is).
MATHJAX_DIR = "mathjax"
MATHJAX_PATH = f"{MATHJAX_DIR}/MathJax.js?config=TeX-AMS-MML_HTMLorMML-full"
def _default_extensions() -> list[str]:
    from jupyter_book.config import get_default_sphinx_config

    return get_default_sphinx_config()["extensions"]


DEFAULT_EXTENSIONS = _default_extensions()
LIVE_NOTE = (
    "```{{note}}\nThis is the dashboard's static render at its default setting. To use it live, "
    "run `make dashboards` in a clone of the suite and open the URL it prints for "
    "`{name}` (Voila: code hidden, sliders and figures live); or `make lab`, open the notebook and "
    "run all cells.\n```"
)


LIVE_NOTE_ABOVE = LIVE_NOTE.replace(
    "This is the dashboard's static render at its default setting.",
    "The dashboard's default setting is the figure above (its static render, the same picture, is not "
    "repeated here).")


@dataclass(frozen=True)
class Chapter:
    """One notebook of the book."""

    path: Path  #: the committed notebook
    title: str  #: its first heading
    paper: str  #: the paper section it teaches (README's Notebooks table)
    summary: str  #: what it teaches (the same table)

    @property
    def stem(self) -> str:
        return self.path.stem

    @property
    def toc_title(self) -> str:
        return f"{self.title} [{self.paper}]"


class BookError(RuntimeError):
    """The book cannot be built as asked; the message says why."""


# ----------------------------------------------------------------------------- what is there
def first_heading(nb: dict, name: str) -> str:
    """The text of the notebook's first Markdown heading."""
    for cell in nb["cells"]:
        if cell["cell_type"] == "markdown":
            m = re.search(r"^#{1,6}\s+(.+?)\s*#*\s*$", "".join(cell["source"]), re.M)
            if m:
                return m[1]
    raise BookError(f"book: {name} has no Markdown heading to name its chapter")


def readme_rows(readme: str) -> dict[str, tuple[str, str]]:
    """``{notebook stem: (what it teaches, paper)}`` from the README's Notebooks table."""
    rows = {}
    for line in readme.splitlines():
        m = re.match(r"^\|\s*\[(\d\d-[^\]]+)\]\(notebooks/[^)]+\.ipynb\)\s*\|(.*)\|(.*)\|\s*$", line)
        if m:
            rows[m[1]] = (m[2].strip(), m[3].strip())
    return rows


def chapters(notebooks: Path = NOTEBOOKS, readme: Path = README) -> list[Chapter]:
    """Every notebook in ``notebooks`` in reading (number) order, with title and paper section."""
    rows = readme_rows(readme.read_text())
    found = []
    for path in sorted(notebooks.glob("[0-9][0-9]-*.ipynb")):
        if path.stem not in rows:
            raise BookError(f"book: {path.name} has no row in README.md's Notebooks table "
                            f"(| [{path.stem}](notebooks/{path.name}) | what it teaches | paper |); "
                            "its chapter takes the paper section from there")
        summary, paper = rows[path.stem]
        found.append(Chapter(path, first_heading(json.loads(path.read_text()), path.name), paper, summary))
    if not found:
        raise BookError(f"book: no notebooks NN-*.ipynb in {notebooks}")
    return found


def readme_section(readme: str, heading: str) -> str:
    """The body of the README section ``## heading`` (up to the next ``## ``)."""
    m = re.search(rf"^## {re.escape(heading)}\n(.*?)(?=^## |\Z)", readme, re.M | re.S)
    if not m:
        raise BookError(f"book: README.md has no section '## {heading}' for the landing page")
    return m[1].strip()


# ----------------------------------------------------------------------------- editions
def student_editions(chs: list[Chapter]) -> dict[str, dict]:
    """nbgrader's release editions, with the outputs of the cells nbgrader did not change."""
    env = dict(os.environ, NPID_COURSE_ROOT=str(COURSE), NPID_COURSE_NOTEBOOKS="")
    done = subprocess.run([sys.executable, str(PROJECT / "course" / "build.py"), "assignments"], env=env,
                          capture_output=True, text=True)
    if done.returncode != 0:
        raise BookError(f"book: the student editions (course/build.py assignments) failed: "
                        f"{(done.stderr or done.stdout).strip().splitlines()[-1:]}")
    out = {}
    for ch in chs:
        source = json.loads(ch.path.read_text())
        edition = json.loads((COURSE / "release" / "npid" / ch.path.name).read_text())
        out[ch.stem] = restore_outputs(source, edition, ch.path.name)
    return out


def restore_outputs(source: dict, edition: dict, name: str) -> dict:
    """The edition with the stored outputs of every cell nbgrader left as it was.

    A cell keeps its committed outputs when the edition has the cell with the same id and the
    same source, and nbgrader marks it neither as a solution nor as graded (an autograder test
    prints "right" only after a solution). Every other cell stays as nbgrader left it: no output.
    """
    by_id = {c.get("id"): c for c in source["cells"]}
    edition = copy.deepcopy(edition)
    for cell in edition["cells"]:
        orig = by_id.get(cell.get("id"))
        nbg = cell.get("metadata", {}).get("nbgrader", {})
        if (cell["cell_type"] != "code" or orig is None or nbg.get("solution") or nbg.get("grade")
                or "".join(orig["source"]) != "".join(cell["source"])):
            continue
        cell["outputs"] = copy.deepcopy(orig.get("outputs", []))
        cell["execution_count"] = orig.get("execution_count")
    edition["metadata"] = copy.deepcopy(source["metadata"])  # widget state, kernelspec, language
    if len(edition["cells"]) != len(source["cells"]):
        raise BookError(f"book: nbgrader's edition of {name} has {len(edition['cells'])} cells, "
                        f"the notebook {len(source['cells'])}")
    return edition


def instructor_editions(chs: list[Chapter]) -> dict[str, dict]:
    """The committed notebooks as they are (solutions and their outputs)."""
    return {ch.stem: json.loads(ch.path.read_text()) for ch in chs}


# ----------------------------------------------------------------------------- page rewrites
def lab_anchor(heading: str) -> str:
    """The anchor JupyterLab gives a heading (its text, spaces as '-')."""
    return heading.strip().replace(" ", "-")


def headings(nb: dict) -> list[str]:
    return [m[1] for c in nb["cells"] if c["cell_type"] == "markdown"
            for m in re.finditer(r"^#{1,6}\s+(.+?)\s*$", "".join(c["source"]), re.M)]


def myst_anchor(heading: str) -> str:
    """The anchor MyST gives the heading (``myst_heading_anchors``)."""
    from myst_parser.mdit_to_docutils.base import default_slugify

    text = re.sub(r"[*_`]", "", re.sub(r"\$[^$]*\$", "", heading))  # inline markup is not in the id
    return default_slugify(text)


#: An anchor written into a notebook's Markdown just above a heading (whose text, maths or
#: brackets in it, makes a poor JupyterLab anchor): ``<a id="section-6"></a>`` then ``## 6. ...``.
HTML_ANCHOR = re.compile(r'<a id="([\w.-]+)"></a>\s*\n(?:\s*\n)*#{1,6}\s+(.+?)\s*$', re.M)


def html_anchors(nb: dict) -> dict[str, str]:
    """``{anchor: the heading just below it}`` of the notebook's ``<a id>`` anchors."""
    return {m[1]: m[2] for c in nb["cells"] if c["cell_type"] == "markdown"
            for m in HTML_ANCHOR.finditer("".join(c["source"]))}


def rewrite_links(nbs: dict[str, dict]) -> int:
    """Rewrite JupyterLab heading anchors (``x.ipynb#Some-heading``) to MyST's; return the count.

    An ``<a id="name"></a>`` just above a heading in the target notebook is an anchor too; the
    book links the heading's own anchor (Sphinx resolves only those across pages).
    """
    anchors = {stem: {**{lab_anchor(h): myst_anchor(h) for h in headings(nb)},
                      **{a: myst_anchor(h) for a, h in html_anchors(nb).items()}}
               for stem, nb in nbs.items()}
    count = 0
    for stem, nb in nbs.items():
        def fix(m: re.Match) -> str:
            nonlocal count
            target, anchor = m[1], m[2]
            tstem = target[:-len(".ipynb")] if target else stem
            if target and tstem not in nbs:
                raise BookError(f"book: {stem} links to {target}, which is not a notebook of the book")
            if anchor is None:
                return m[0]
            if anchor not in anchors[tstem]:
                raise BookError(f"book: {stem} links to #{anchor} in {tstem}, which has no such heading or anchor")
            count += 1
            return f"]({target}#{anchors[tstem][anchor]})"

        for cell in nb["cells"]:
            if cell["cell_type"] == "markdown":
                text = "".join(cell["source"])
                new = re.sub(r"\]\(((?:\d\d-[^)#\s]+\.ipynb)?)(?:#([^)\s]+))?\)", fix, text)
                cell["source"] = new
    return count


def tagged_display_maths(nbs: dict[str, dict]) -> int:
    """Write a tagged multi-line ``$$...\\tag{n}$$`` as an amsmath ``equation*``; return the count.

    Sphinx wraps display maths that holds a line break in ``\\begin{split}``, where MathJax refuses
    ``\\tag`` (JupyterLab's MathJax takes it as it is). An unnumbered ``equation*`` block is passed on unwrapped,
    so the paper's own equation number stays beside the formula.
    """
    count = 0

    def fix(m: re.Match) -> str:
        nonlocal count
        if "\\tag{" not in m[1] or "\\\\" not in m[1] or "$$" in m[1]:
            return m[0]
        count += 1
        return "\n\\begin{equation*}\n" + m[1].strip() + "\n\\end{equation*}\n"

    for nb in nbs.values():
        for cell in nb["cells"]:
            if cell["cell_type"] == "markdown":
                cell["source"] = re.sub(r"^\$\$(.+?)\$\$[ \t]*$", fix, "".join(cell["source"]), flags=re.S | re.M)
    return count


#: nbval's directive comments (``# NBVAL_IGNORE_OUTPUT`` ...): for the test run, not for the reader.
NBVAL_LINE = re.compile(r"^[ \t]*# *NBVAL_\w+[ \t]*\n?", re.M)


def strip_nbval(nbs: dict[str, dict]) -> int:
    """Drop nbval's directive lines from the book's copy of the code cells; return the count."""
    count = 0
    for nb in nbs.values():
        for cell in nb["cells"]:
            if cell["cell_type"] == "code":
                text, n = NBVAL_LINE.subn("", "".join(cell["source"]))
                cell["source"], count = text, count + n
    return count


#: Two figures look the same when their 120 x 80 grey thumbnails differ by less than this (0 to 1).
SAME_FIGURE = 0.05


def _thumb(png_b64: str):
    import base64
    import io

    import numpy as np
    from PIL import Image

    im = Image.open(io.BytesIO(base64.b64decode(png_b64))).convert("RGBA")
    flat = Image.new("RGBA", im.size, "white")
    flat.alpha_composite(im)
    return np.asarray(flat.convert("L").resize((120, 80), Image.LANCZOS), dtype=float) / 255


def same_figure(a: str, b: str) -> bool:
    """Whether two base64 PNGs show the same figure (drawn at other sizes or palettes)."""
    return float(abs(_thumb(a) - _thumb(b)).mean()) < SAME_FIGURE


def static_dashboards(nb: dict, name: str) -> int:
    """Drop the widget views (the snapshot stored with each stays) and say how to run it live."""
    found = 0
    cells = []
    last_png = None  # the figure shown last above, with only Markdown after it
    for cell in nb["cells"]:
        cells.append(cell)
        outs = cell.get("outputs", [])
        if any(WIDGET_VIEW in o.get("data", {}) for o in outs):
            note = LIVE_NOTE
            for o in outs:
                data = o.get("data", {})
                data.pop(WIDGET_VIEW, None)
                # in JupyterLab the live dashboard stands where its snapshot is stored; in the book
                # the snapshot would repeat a figure the notebook has just drawn at the same setting
                if last_png and "image/png" in data and same_figure(last_png, data["image/png"]):
                    del data["image/png"]
                    note = LIVE_NOTE_ABOVE
            cell["outputs"] = [o for o in outs if o.get("output_type") not in ("display_data", "execute_result")
                               or set(o.get("data", {})) - {"text/plain"}]
            found += 1
            cells.append({"cell_type": "markdown", "id": f"npid-book-live-{found}", "metadata": {},
                          "source": note.format(name=name)})
        if cell["cell_type"] == "code":
            pngs = [o["data"]["image/png"] for o in cell.get("outputs", []) if "image/png" in o.get("data", {})]
            last_png = pngs[-1] if pngs else None
    nb["cells"] = cells
    nb["metadata"].pop("widgets", None)
    return found


def dashboards(notebooks: Path = NOTEBOOKS) -> list[Path]:
    """The notebooks that hold a stored dashboard (an ipywidgets view among their outputs)."""
    return [p for p in sorted(notebooks.glob("[0-9][0-9]-*.ipynb"))
            if WIDGET_VIEW in p.read_text() and any(
                WIDGET_VIEW in o.get("data", {}) for c in json.loads(p.read_text())["cells"]
                for o in c.get("outputs", []))]


# ----------------------------------------------------------------------------- the project
def landing_page(chs: list[Chapter], edition: str) -> str:
    readme = README.read_text()
    intro = readme.split("\n## ", 1)[0].split("\n", 1)[1].strip()  # below the title, above the first section
    rows = "\n".join(f"| [{ch.title}]({ch.stem}.ipynb) | {ch.summary} | {ch.paper} |" for ch in chs)
    other = "instructor" if edition == "student" else "student"
    edition_line = (
        "This is the **student edition**: the exercises are blank and their checks have not run; "
        "every other output is the one stored in the notebook (checked by `make test`)."
        if edition == "student" else
        "This is the **instructor edition**: the exercises carry their solutions and model answers.")
    return f"""# NPID control: the course book

{intro}

{edition_line} (`make book EDITION={other}` builds the {other} edition.) Every page shows the
notebook's stored outputs; nothing was re-executed to build this site. To run the notebooks,
the exercises and the dashboards yourself you need a clone of the suite's repository (the
folder holding `README.md`, `Makefile` and `notebooks/`); the commands below run inside it.

## Chapters

| chapter | what it teaches | paper |
|---|---|---|
{rows}

## Reading path

{readme_section(readme, "Reading path")}

## Coursework

{readme_section(readme, "Coursework")}

## Running the suite

{readme_section(readme, "Two commands").replace(SITE_AND_APPS, "(described below)")}

{SITE_NOTE}
"""


#: The README's pointer to its own section on the book and the apps, reworded on the landing page.
SITE_AND_APPS = "(see *Course site and apps*)"
SITE_NOTE = """`make book` builds this site into `build/book/html/` (`make book EDITION=instructor` into
`build/book/instructor/html/`). The dashboards (12, 13) are shown here as their static render. To
use them live without code, `make dashboards` serves them as Voila apps on 127.0.0.1 and prints
their URLs; an app is the dashboard alone, without the notebook's derivation and exercises."""


#: The ``@font-face`` rules of MathJax 2.7's NativeMML stylesheet, by their key there: family, weight.
NATIVE_MML_FACES = {1: ("MathJax_Caligraphic", None), 2: ("MathJax_Caligraphic", "bold"), 3: ("MathJax_AMS", None),
                    4: ("MathJax_Script", None), 5: ("MathJax_Fraktur", None), 6: ("MathJax_Fraktur", "bold")}


def native_mml_font_faces() -> dict:
    """NativeMML's TeX web-font faces, each pointed at the installed font of that name (no URL)."""
    faces = {}
    for key, (family, weight) in NATIVE_MML_FACES.items():
        face = {"font-family": f"{family}-WEB", "src": f"local('{family}')"}
        if weight:
            face["font-weight"] = weight
        faces[f"@font-face /*{key}*/"] = face
    return faces


def check_native_mml_faces(mathjax: Path) -> None:
    """Stop the build if the shipped MathJax declares other NativeMML TeX faces than NATIVE_MML_FACES."""
    text = (mathjax / "config" / MATHJAX_PATH.split("?config=")[1]).with_suffix(".js").read_text()
    found = {int(k): (fam[:-len("-WEB")], w or None) for k, fam, w in re.findall(
        r'"@font-face /\*(\d+)\*/":\{"font-family":"([^"]+)",(?:"font-weight":"(\w+)",)?src:"url', text)}
    if found != NATIVE_MML_FACES:
        raise BookError(f"book: MathJax's NativeMML font faces are {found}, book/build.py expects "
                        f"{NATIVE_MML_FACES} (NATIVE_MML_FACES)")


def config_yaml(edition: str) -> str:
    mathjax2 = {
        "tex2jax": {"inlineMath": [["\\(", "\\)"]], "displayMath": [["\\[", "\\]"]],
                    "processRefs": False, "processEnvironments": False},
        # the package ships the STIX-Web web fonts only
        "HTML-CSS": {"availableFonts": [], "preferredFont": None, "webFont": "STIX-Web", "imageFont": None,
                     "scale": 92,  # STIX sits large beside the theme's text
                     "linebreaks": {"automatic": True}},  # long sympy results wrap, not cut off
        "CommonHTML": {"linebreaks": {"automatic": True}},
        # the combined config also starts the NativeMML output jax (unused: HTML-CSS renders), and
        # its stylesheet gives [mathvariant] and .MJX-tex-* elements TeX web fonts from
        # fonts/HTML-CSS/TeX/otf/, which the package does not ship; the AssistiveMML extension's
        # hidden MathML is such an element, and Chromium lays MathML out natively, so a \mathbb
        # made it fetch MathJax_AMS-Regular.otf (404). Those faces take installed fonts only.
        "NativeMML": {"styles": native_mml_font_faces()},
        "menuSettings": {"zoom": "None"},
        "showMathMenu": False,
        "messageStyle": "none",
    }
    sphinx = {
        "config": {
            "mathjax_path": MATHJAX_PATH,
            "mathjax2_config": mathjax2,
            "nb_ipywidgets_js": {},  # no require.js or widget manager from a CDN (see module docstring)
            "myst_heading_anchors": 4,
            # the notebooks write display maths as $$...$$ inside a paragraph, as JupyterLab allows
            "myst_dmath_double_inline": True,
            "html_show_copyright": False,
            "html_last_updated_fmt": None,
            "html_theme_options": {
                "use_download_button": False, "use_fullscreen_button": False,
                "use_repository_button": False, "show_toc_level": 2,
                "search_bar_text": "Search this book...",
            },
            # unset, the theme's page script starts from mode "" and logs "invalid theme mode"
            # (pydata-sphinx-theme reads it from the context; sphinx-book-theme has no option for it)
            "html_context": {"default_mode": "light"},
            # no _static/ folder in the source: Jupyter Book would add every .js found under the
            # static paths to every page (all of MathJax); _vendor/ is copied to _static/ as it is
            "html_static_path": ["_vendor"],
            "html_css_files": ["npid-book.css"],
            # Jupyter Book's list less sphinx_thebe: its pages would carry thebe's CDN address
            # (there are no launch buttons; sphinx_comments adds nothing unless configured)
            "extensions": [e for e in DEFAULT_EXTENSIONS if e != "sphinx_thebe"],
            "myst_update_mathjax": False,  # its MathJax 3 options; MathJax 2 is configured above
            "suppress_warnings": ["mystnb.unknown_mime_type"],
        },
    }
    cfg = {
        "title": f"NPID control ({edition} edition)",
        "author": "npid-notebooks",
        "copyright": "",
        "only_build_toc_files": True,
        "execute": {"execute_notebooks": "off"},
        "parse": {"myst_enable_extensions": ["dollarmath", "amsmath", "colon_fence"]},
        "html": {"use_issues_button": False, "use_edit_page_button": False, "use_repository_button": False,
                 "use_multitoc_numbering": False, "home_page_in_navbar": True},
        "launch_buttons": {"notebook_interface": "classic", "binderhub_url": "", "colab_url": "",
                           "thebe": False},
        "latex": {"latex_documents": {"targetname": "book.tex"}},
        "sphinx": sphinx,
    }
    return json.dumps(cfg, indent=2) + "\n"  # JSON is YAML


def toc_yaml(chs: list[Chapter]) -> str:
    lines = ["format: jb-book", "root: index", "chapters:"]
    for ch in chs:
        lines += [f"- file: {ch.stem}", f"  title: {json.dumps(ch.toc_title)}"]
    return "\n".join(lines) + "\n"


def mathjax_source() -> Path:
    import jupyter_server_mathjax

    return Path(jupyter_server_mathjax.__file__).parent / "static"


def lay_out(edition: str) -> list[Chapter]:
    """Write build/book/src/ for ``edition``; return the chapters."""
    chs = chapters()
    nbs = student_editions(chs) if edition == "student" else instructor_editions(chs)
    rewrite_links(nbs)
    tagged_display_maths(nbs)
    strip_nbval(nbs)
    if SRC.exists():
        shutil.rmtree(SRC)
    (SRC / "_vendor").mkdir(parents=True)
    for ch in chs:
        static_dashboards(nbs[ch.stem], ch.path.name)
        (SRC / ch.path.name).write_text(json.dumps(nbs[ch.stem], indent=1, ensure_ascii=False) + "\n")
    (SRC / "index.md").write_text(landing_page(chs, edition))
    (SRC / "_config.yml").write_text(config_yaml(edition))
    (SRC / "_toc.yml").write_text(toc_yaml(chs))
    check_native_mml_faces(mathjax_source())
    shutil.copytree(mathjax_source(), SRC / "_vendor" / MATHJAX_DIR)
    shutil.copy2(Path(__file__).with_name("npid-book.css"), SRC / "_vendor" / "npid-book.css")
    return chs


def html_dir(edition: str) -> Path:
    """Where the edition's site is written."""
    return HTML if edition == "student" else INSTRUCTOR_HTML


def build(edition: str = "student") -> Path:
    """Build the book; return the path of its index.html."""
    if edition not in EDITIONS:
        raise BookError(f"make book: EDITION must be one of {', '.join(EDITIONS)}, not {edition!r}")
    t0 = time.monotonic()
    chs = lay_out(edition)
    work = OUT / "work"
    jb = Path(sys.executable).parent / "jupyter-book"
    log = OUT / "jupyter-book.log"
    with log.open("w") as f:
        done = subprocess.run([str(jb), "build", str(SRC), "--path-output", str(work), "--builder", "html",
                               "--all", "--keep-going"], stdout=f, stderr=subprocess.STDOUT, cwd=PROJECT)
    built = work / "_build" / "html"
    if done.returncode != 0 or not (built / "index.html").exists():
        raise BookError(f"book: jupyter-book build failed (exit {done.returncode}); see {log}")
    warnings = [ln for ln in log.read_text().splitlines() if "WARNING" in ln]
    html = html_dir(edition)
    if html.exists():
        shutil.rmtree(html)
    html.parent.mkdir(parents=True, exist_ok=True)
    shutil.move(str(built), str(html))
    (html / ".nojekyll").write_text("")  # GitHub Pages: serve _static/ as it is
    missing = [ch.stem for ch in chs if not (html / f"{ch.stem}.html").exists()]
    if missing:
        raise BookError(f"book: no page written for {', '.join(missing)}; see {log}")
    for w in warnings:
        print(w)
    if warnings:
        raise BookError(f"book: Sphinx reported {len(warnings)} warning(s) (above); see {log}")
    print(f"book: {edition} edition, {len(chs)} chapters, in {time.monotonic() - t0:.0f} s: {html / 'index.html'}")
    return html / "index.html"


def main(argv: list[str]) -> int:
    edition = argv[0] if argv else "student"
    try:
        build(edition)
    except BookError as e:
        print(e, file=sys.stderr)
        return 2 if edition not in EDITIONS else 1
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
