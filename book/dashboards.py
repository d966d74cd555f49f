"""The dashboards as apps: Voila on 127.0.0.1 with a token (``make dashboards``).

``python book/dashboards.py PORT [ROOT]``
    serves the notebooks folder ROOT (default notebooks/) with Voila: every dashboard notebook
    (one that stores an ipywidgets view, book/build.py's ``dashboards``: 12 and 13 today) is an
    app with its code hidden and its widgets and ipympl canvases live. The URL of each, with the
    token, is printed before Voila starts.

Like ``make lab``: loopback only, a token generated at every start (a user config cannot turn it
off), ``PORT`` chosen by the caller, the server replaces this process. Voila runs as root as it
is (it has no root check, unlike JupyterLab, so no ``--allow-root`` is needed). A notebook that
fails to build shows its error and traceback in the page (``show_tracebacks``), not a blank page
or Voila's "run with --show_tracebacks" hint. The page template is Voila's ``lab`` with the
FontAwesome stylesheets it links from a CDN served by Voila itself (``book/voila-template/``,
FontAwesome 6 with its v4 shims from the pinned PyPI package ``fontawesomefree``): the apps load
nothing from the web.
"""
from __future__ import annotations

import os
import secrets
import shutil
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from build import NOTEBOOKS, PROJECT, dashboards  # noqa: E402  (book/build.py beside this file)

#: Voila's page template, ours: Voila's "lab" with FontAwesome served locally (see index.html.j2).
TEMPLATE = "npid"
TEMPLATE_SOURCE = Path(__file__).resolve().parent / "voila-template"
#: A Jupyter data folder holding only that template (put first on JUPYTER_PATH for Voila).
JUPYTER_DATA = PROJECT / "build" / "dashboards" / "jupyter"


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
            # the page comes at once and each output as its cell runs: the dashboard is there
            # before the exercises below it have run (about half the notebook's run on 12)
            "--progressive_rendering=True", f"--template={TEMPLATE}"]


def main(argv: list[str]) -> int:
    if not argv or not argv[0].isdigit() or not 0 < int(argv[0]) < 65536:
        print(f"make dashboards: PORT must be a port number (1-65535), not {argv[0] if argv else ''!r}", file=sys.stderr)
        return 2
    port = int(argv[0])
    root = Path(argv[1]).resolve() if len(argv) > 1 else NOTEBOOKS
    apps = dashboards(root)
    if not apps:
        print(f"make dashboards: no dashboard notebook in {root}", file=sys.stderr)
        return 2
    token = secrets.token_hex(24)
    print("make dashboards: Voila is starting; open", flush=True)
    for nb in apps:
        print(f"  http://127.0.0.1:{port}/voila/render/{nb.name}?token={token}", flush=True)
    install_template()
    env = dict(os.environ, JUPYTER_PATH=os.pathsep.join(p for p in (str(JUPYTER_DATA), os.environ.get("JUPYTER_PATH")) if p))
    cmd = command(port, root, token)
    os.execve(cmd[0], cmd, env)
    return 1  # not reached


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
