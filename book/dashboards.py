"""The dashboards as apps: Voila on 127.0.0.1 with a token (``make dashboards``).

``python book/dashboards.py PORT [ROOT [APPS]]``
    builds an app of every dashboard notebook in ROOT (default notebooks/; one that stores an
    ipywidgets view, book/build.py's ``dashboards``: 12 and 13 today) into APPS (default
    build/apps/, emptied first), and serves APPS, and nothing else, with Voila: code hidden,
    widgets and ipympl canvases live. The URL of each app, with the token, is printed first.

An app is its notebook without the coursework: it keeps the title cell, the text just above
the dashboard cell (what the dashboard shows; its "start JupyterLab and Run All Cells" sentence
reworded for the app), the first code cell (the kernel's setup: imports, backend, seed) and the
code cells the dashboard cell needs, found from the names it uses (every other code cell is
dropped, and so are the derivation's Markdown and everything from the ``## Exercises`` heading
on). A cell nbgrader marks (solution, test, model answer) is never in an app. So neither an
exercise, a check's "right." nor a model answer can be seen or run in the app, and no other
notebook can be opened with the app's token.

Like ``make lab``: loopback only, a token generated at every start (a user config cannot turn it
off), ``PORT`` chosen by the caller, the server replaces this process. Voila runs as root as it
is (it has no root check, unlike JupyterLab, so no ``--allow-root`` is needed). A notebook that
fails to build shows its error and traceback in the page (``show_tracebacks``), not a blank page
or Voila's "run with --show_tracebacks" hint. The page template is Voila's ``lab`` with the
FontAwesome stylesheets it links from a CDN served by Voila itself (``book/voila-template/``,
FontAwesome 6 with its v4 shims from the pinned PyPI package ``fontawesomefree``): the apps load
nothing from the web. Of the JupyterLab extensions installed, the page does not load nbgrader's,
Notebook 7's or Voila's JupyterLab preview (APP_WITHOUT), which are of no use there.
"""
from __future__ import annotations

import ast
import builtins
import copy
import json
import os
import re
import secrets
import shutil
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from build import NOTEBOOKS, PROJECT, WIDGET_VIEW, BookError, dashboards  # noqa: E402  (book/build.py)

#: Voila's page template, ours: Voila's "lab" with FontAwesome served locally (see index.html.j2).
TEMPLATE = "npid"
TEMPLATE_SOURCE = Path(__file__).resolve().parent / "voila-template"
#: A Jupyter data folder holding only that template (put first on JUPYTER_PATH for Voila).
JUPYTER_DATA = PROJECT / "build" / "dashboards" / "jupyter"
#: The folder of the apps, the only one Voila serves.
APPS = PROJECT / "build" / "apps"
#: The installed JupyterLab extensions an app page does not load: nothing of them is used there
#: (nbgrader's, Notebook 7's, Voila's own JupyterLab preview), and in the page they only log
#: version conflicts. (An allowlist of the widget managers instead also drops the plugin that
#: provides their widget registry: the sliders never appear.)
APP_WITHOUT = ("@jupyter/nbgrader", "@jupyter-notebook/lab-extension", "@voila-dashboards/jupyterlab-preview")
#: Where the coursework starts: this heading and every cell after it are not in an app.
EXERCISES = re.compile(r"^##\s+Exercises\s*$", re.M)
#: The notebook's sentence on running it in JupyterLab, and what an app says instead.
RUN_IN_LAB = re.compile(r"To use it, start\s+JupyterLab.*?use\s+it\s+live\.", re.S)
APP_NOTE = ("This app has run the dashboard's cells in a live kernel: move a control and the figure is "
            "redrawn. The derivation behind it and the exercises are in the notebook itself "
            "(`make lab`) and in the course book (`make book`).")


# ----------------------------------------------------------------------------- the apps
def _text(cell: dict) -> str:
    return "".join(cell["source"])


def _graded(cell: dict) -> bool:
    """nbgrader marks the cell (solution, autograder test, model answer, locked)."""
    nbg = cell.get("metadata", {}).get("nbgrader", {})
    return bool(nbg.get("solution") or nbg.get("grade") or nbg.get("task") or nbg.get("grade_id"))


def _names(cell: dict) -> tuple[set[str], set[str]]:
    """(names the code cell defines, names it reads), IPython magics and shell lines left out."""
    code = "\n".join(ln for ln in _text(cell).splitlines() if not ln.lstrip().startswith(("%", "!")))
    tree = ast.parse(code)
    defined, used = set(), set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Name):
            (defined if isinstance(node.ctx, (ast.Store, ast.Del)) else used).add(node.id)
        elif isinstance(node, (ast.Import, ast.ImportFrom)):
            defined |= {(a.asname or a.name).split(".")[0] for a in node.names}
        elif isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
            defined.add(node.name)
    return defined, used - set(dir(builtins))


def app_notebook(nb: dict, name: str) -> dict:
    """The app of a dashboard notebook: title, what the dashboard shows, the code it needs."""
    cells = nb["cells"]
    end = next((i for i, c in enumerate(cells) if c["cell_type"] == "markdown" and EXERCISES.search(_text(c))),
               len(cells))
    body = [(i, c) for i, c in enumerate(cells[:end]) if not _graded(c)]
    views = [i for i, c in body if c["cell_type"] == "code"
             and any(WIDGET_VIEW in o.get("data", {}) for o in c.get("outputs", []))]
    if not views:
        raise BookError(f"make dashboards: {name} has no dashboard cell (a stored widget view) "
                        "above its exercises")
    code = [i for i, c in body if c["cell_type"] == "code"]
    keep = {code[0], *views}  # the kernel's setup, and the dashboards
    needed = set().union(*(_names(cells[i])[1] for i in views))
    for i in reversed([i for i in code if i < views[-1]]):  # who defines what the kept cells read
        defined, used = _names(cells[i])
        if i in keep or defined & needed:
            keep.add(i)
            needed = (needed - defined) | used
    known = set().union(*(_names(cells[i])[0] for i in keep))
    missing = set().union(*(_names(cells[i])[1] for i in keep)) - known
    if missing:
        raise BookError(f"make dashboards: {name}'s dashboard needs {sorted(missing)}, "
                        "which no cell above its exercises defines")
    title = next(i for i, c in body if c["cell_type"] == "markdown")
    shows = {max(j for j, c in body if c["cell_type"] == "markdown" and j < v) for v in views}
    app = copy.deepcopy(nb)
    app["cells"] = []
    for i in sorted(keep | shows | {title}):
        cell = copy.deepcopy(cells[i])
        if cell["cell_type"] == "code":
            cell["outputs"], cell["execution_count"] = [], None
        elif i in shows:
            cell["source"] = RUN_IN_LAB.sub(APP_NOTE, _text(cell))
        cell.get("metadata", {}).pop("nbgrader", None)
        app["cells"].append(cell)
    app["metadata"].pop("widgets", None)
    return app


def build_apps(root: Path = NOTEBOOKS, apps: Path = APPS) -> list[Path]:
    """Write the app of every dashboard notebook in ``root`` into ``apps`` (emptied first)."""
    found = dashboards(root)
    if not found:
        raise BookError(f"make dashboards: no dashboard notebook in {root}")
    if apps.exists():
        shutil.rmtree(apps)
    apps.mkdir(parents=True)
    out = []
    for nb in found:
        app = app_notebook(json.loads(nb.read_text()), nb.name)
        (apps / nb.name).write_text(json.dumps(app, indent=1, ensure_ascii=False) + "\n")
        out.append(apps / nb.name)
    return out


def install_template(data: Path = JUPYTER_DATA) -> Path:
    """Lay out the template ``npid`` under ``data``/voila/templates/, with FontAwesome from the
    pinned PyPI package fontawesomefree (css/ and webfonts/); return the template folder."""
    import fontawesomefree

    fa = Path(fontawesomefree.__file__).parent / "static" / "fontawesomefree"
    dest = data / "voila" / "templates" / TEMPLATE
    if dest.exists():
        shutil.rmtree(dest)
    shutil.copytree(TEMPLATE_SOURCE, dest)
    for sub in ("css", "webfonts"):
        shutil.copytree(fa / sub, dest / "static" / "fontawesome" / sub)
    return dest


def command(port: int, root: Path, token: str) -> list[str]:
    """The Voila command line."""
    voila = Path(sys.executable).parent / "voila"
    return [str(voila), str(root), "--no-browser", f"--port={port}", "--Voila.ip=127.0.0.1",
            "--Voila.port_retries=0", f"--token={token}", "--show_tracebacks=True",
            # the page comes at once and each output as its cell runs
            "--progressive_rendering=True", f"--template={TEMPLATE}",
            *(f"--VoilaConfiguration.extension_denylist={e}" for e in APP_WITHOUT)]


def main(argv: list[str]) -> int:
    if not argv or not argv[0].isdigit() or not 0 < int(argv[0]) < 65536:
        print(f"make dashboards: PORT must be a port number (1-65535), not {argv[0] if argv else ''!r}", file=sys.stderr)
        return 2
    port = int(argv[0])
    root = Path(argv[1]).resolve() if len(argv) > 1 else NOTEBOOKS
    apps_dir = Path(argv[2]).resolve() if len(argv) > 2 else APPS
    try:
        apps = build_apps(root, apps_dir)
    except BookError as e:
        print(e, file=sys.stderr)
        return 2
    token = secrets.token_hex(24)
    print(f"make dashboards: {len(apps)} apps built in {apps_dir}; Voila is starting; open", flush=True)
    for nb in apps:
        print(f"  http://127.0.0.1:{port}/voila/render/{nb.name}?token={token}", flush=True)
    install_template()
    env = dict(os.environ, JUPYTER_PATH=os.pathsep.join(p for p in (str(JUPYTER_DATA), os.environ.get("JUPYTER_PATH")) if p))
    cmd = command(port, apps_dir, token)
    os.execve(cmd[0], cmd, env)
    return 1  # not reached


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
