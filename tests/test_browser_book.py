"""The course book (``make book``, book/build.py) in headless Chromium, with the network blocked.

The student edition is built once (the fixture) when build/book/html/ is missing, is the other
edition, or is older than a notebook, the README or the build script; it is then served from
127.0.0.1 by a small static file server. Every request the browser makes to anything but that
server is refused and fails the test.

Each page (the landing page and one per notebook in notebooks/) must load with no failed request;
every image has loaded (naturalWidth > 0); MathJax has typeset every formula, leaving no raw TeX
in the text; every internal link resolves to a page that exists and, with a #fragment, to an
element with that id. The table of contents lists every notebook in order with its paper section,
the search page finds a term offline, the dashboards show their static snapshot and how to run
them live, and the student edition holds no solution. No page makes the theme complain of its
configuration ("invalid theme mode"), and in print media code wraps and wide maths is not clipped.
"""
from __future__ import annotations

import functools
import http.server
import json
import re
import threading
import time
import urllib.error
import urllib.parse
import urllib.request
from pathlib import Path

import pytest

from book_helpers import book_script

from browser_harness import REPO, browser, free_port  # noqa: F401 (fixture)

HTML = REPO / "build" / "book" / "html"
PAGE_TIMEOUT_MS = 30000
#: Addresses inside the page itself, never the network (MathJax 2 opens an about:blank frame).
LOCAL_SCHEMES = ("about:", "data:", "blob:")


book = book_script("build")


def _stale() -> bool:
    index = HTML / "index.html"
    if not index.exists() or "(student edition)" not in index.read_text():  # e.g. after EDITION=instructor
        return True
    inputs = [*book.NOTEBOOKS.glob("*.ipynb"), book.README, REPO / "book" / "build.py", REPO / "book" / "npid-book.css"]
    return max(p.stat().st_mtime for p in inputs) > index.stat().st_mtime


class _QuietHandler(http.server.SimpleHTTPRequestHandler):
    def log_message(self, *args):  # keep pytest's output for the report
        pass


@pytest.fixture(scope="module")
def site():
    """(base URL, chapters): the built book served on 127.0.0.1; built first if missing or stale."""
    chapters = book.chapters()
    if _stale():
        t0 = time.monotonic()
        book.build("student")
        print(f"book built for the test in {time.monotonic() - t0:.0f} s")
    port = free_port()
    server = http.server.ThreadingHTTPServer(("127.0.0.1", port), functools.partial(_QuietHandler, directory=str(HTML)))
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    try:
        yield f"http://127.0.0.1:{port}/", chapters
    finally:
        server.shutdown()
        server.server_close()


@pytest.fixture(scope="module")
def offline(browser, site):
    """A browser context that may reach only the book's server; ``offline.blocked`` lists the rest."""
    base, _ = site
    context = browser.new_context(viewport={"width": 1400, "height": 1000})
    blocked: list[str] = []
    failed: list[str] = []

    def guard(route):
        url = route.request.url
        if url.startswith(base) or url.startswith(LOCAL_SCHEMES):
            route.continue_()
        else:
            blocked.append(url)
            route.abort("blockedbyclient")

    context.route("**/*", guard)
    context.on("requestfailed", lambda r: None if r.url.startswith(LOCAL_SCHEMES) else failed.append(f"{r.url}: {r.failure}"))
    context.on("response", lambda r: failed.append(f"{r.url}: HTTP {r.status}") if r.status >= 400 else None)
    context.blocked, context.failed = blocked, failed
    yield context
    context.close()


_MATHJAX_DONE_JS = """() => new Promise((resolve) => {
  if (!window.MathJax || !window.MathJax.Hub) { resolve(false); return; }
  window.MathJax.Hub.Queue(() => resolve(true));
})"""

_PAGE_STATE_JS = """() => {
  const body = document.querySelector('article.bd-article') || document.body;
  const copy = body.cloneNode(true);
  copy.querySelectorAll('pre, code, script, style, .MathJax_Preview, .MJX_Assistive_MathML').forEach(e => e.remove());
  const imgs = [...document.querySelectorAll('img')];
  return {
    text: copy.textContent,
    fullText: body.innerText,
    images: imgs.map(i => ({src: i.getAttribute('src'), ok: i.complete && i.naturalWidth > 0})),
    mathNodes: document.querySelectorAll('.math.notranslate').length,
    typeset: document.querySelectorAll('script[type^="math/tex"]').length,
    mathErrors: document.querySelectorAll('.MathJax_Error, merror, .mjx-merror').length,
    links: [...document.querySelectorAll('a[href]')].map(a => a.href),
    ids: [...document.querySelectorAll('[id]')].map(e => e.id),
    title: document.title,
  };
}"""

#: TeX that MathJax leaves in the text only if it did not typeset it.
RAW_TEX = re.compile(r"\$\$|\\\(|\\\)|\\\[|\\\]|\\begin\{|\\[A-Za-z]{2,}\b")


#: Console messages of the theme's own that say its configuration is wrong.
THEME_COMPLAINTS = ("invalid theme mode",)


def _visit(context, url: str, shots: Path | None = None) -> dict:
    page = context.new_page()
    page.set_default_timeout(PAGE_TIMEOUT_MS)
    complaints: list[str] = []
    page.on("console", lambda m: complaints.append(m.text) if any(c in m.text for c in THEME_COMPLAINTS) else None)
    try:
        page.goto(url, wait_until="load")
        mathjax = page.evaluate(_MATHJAX_DONE_JS)
        page.wait_for_function("() => [...document.images].every(i => i.complete)")
        state = page.evaluate(_PAGE_STATE_JS)
        state["mathjax"] = mathjax
        state["complaints"] = complaints
        if shots is not None:
            page.screenshot(path=str(shots), full_page=False)
        return state
    finally:
        page.close()


def test_book_in_browser_offline(offline, site, tmp_path, record_property):
    base, chapters = site
    pages = ["index.html"] + [f"{ch.stem}.html" for ch in chapters]
    states, t0 = {}, time.monotonic()
    shots = tmp_path / "screenshots"
    shots.mkdir()
    for name in pages:
        before = len(offline.failed)
        states[name] = st = _visit(offline, base + name, shots / name.replace(".html", ".png"))
        assert offline.blocked == [], f"{name} asked for something outside the book: {offline.blocked}"
        assert offline.failed[before:] == [], f"{name}: failed requests {offline.failed[before:]}"
        bad = [i["src"] for i in st["images"] if not i["ok"]]
        assert not bad, f"{name}: images not loaded: {bad}"
        if st["mathNodes"]:
            assert st["mathjax"], f"{name} has maths but MathJax did not load"
            assert st["typeset"] >= st["mathNodes"], f"{name}: {st['mathNodes']} formulas, {st['typeset']} typeset"
        assert st["mathErrors"] == 0, f"{name}: {st['mathErrors']} MathJax errors"
        assert not st["complaints"], f"{name}: the theme logged {st['complaints']}"
        raw = sorted({m[0] for m in RAW_TEX.finditer(st["text"])})
        assert not raw, f"{name}: raw TeX left in the text: {raw}"
    seconds = time.monotonic() - t0

    # every chapter has its figures, and the whole book has MathJax-typeset maths
    for ch in chapters:
        stored = sum("image/png" in o.get("data", {}) for c in json.loads(ch.path.read_text())["cells"]
                     for o in c.get("outputs", []) if c.get("metadata", {}).get("nbgrader", {}).get("grade") is not True)
        shown = sum("/_images/" in (i["src"] or "") or "_images/" in (i["src"] or "") for i in states[f"{ch.stem}.html"]["images"])
        assert shown >= min(stored, 1), f"{ch.stem}: {stored} stored figures, {shown} shown"
    assert sum(s["typeset"] for s in states.values()) > 100

    # internal links: the target exists, and a #fragment names an element of the target page
    ids = {name: set(st["ids"]) for name, st in states.items()}
    checked, broken = set(), []
    for name, st in states.items():
        for href in st["links"]:
            if not href.startswith(base):
                continue
            url, _, frag = href.partition("#")
            path = urllib.parse.urlparse(url).path.lstrip("/") or "index.html"
            if (path, frag) in checked:
                continue
            checked.add((path, frag))
            if path not in ids:
                try:
                    with urllib.request.urlopen(url, timeout=10) as r:
                        ok = r.status == 200
                except urllib.error.URLError:
                    ok = False
                if not ok:
                    broken.append(f"{name} -> {href} (404)")
                continue
            if frag and urllib.parse.unquote(frag) not in ids[path]:
                broken.append(f"{name} -> {href} (no id {frag!r} there)")
    assert not broken, "broken internal links:\n" + "\n".join(broken)
    cross = [(p, f) for p, f in checked if f and p.startswith(tuple(ch.stem for ch in chapters))]
    assert len(cross) >= 5, "the notebooks' cross-links to each other's sections were expected"

    # the table of contents: every notebook, in order, titled with the paper section it teaches
    page = offline.new_page()
    page.goto(base + "index.html", wait_until="load")
    nav = page.locator("nav.bd-links a.reference").all_inner_texts()
    page.close()
    titles = [" ".join(t.split()) for t in nav]
    want = [" ".join(ch.toc_title.split()) for ch in chapters]
    assert [t for t in titles if t in want] == want, f"table of contents {titles} != {want}"
    landing = states["index.html"]["fullText"]
    assert "Reading path" in landing and "make lab" in landing and "make dashboards" in landing
    assert "student edition" in landing

    # the student edition: no solution, and the dashboards as their static render with a live note
    for ch in chapters:
        assert "BEGIN SOLUTION" not in states[f"{ch.stem}.html"]["fullText"]
    for nb in book.dashboards():
        st = states[f"{nb.stem}.html"]
        assert "make dashboards" in st["fullText"], f"{nb.stem}: no line on how to run the dashboard live"
        assert any(i["ok"] for i in st["images"])

    # search works offline
    page = offline.new_page()
    page.goto(base + "search.html?q=Proposition", wait_until="load")
    page.wait_for_selector("#search-results ul.search li", timeout=PAGE_TIMEOUT_MS)
    hits = page.locator("#search-results ul.search li a").all_inner_texts()
    page.close()
    assert any("Proposition 3" in h for h in hits), f"search for 'Proposition' found {hits}"
    assert offline.blocked == [] and offline.failed == [], (offline.blocked, offline.failed)

    # print: code and printouts wrap, and wide maths and tables are not cut by their scroll boxes
    page = offline.new_page()
    page.goto(base + "16-robust-npid.html", wait_until="load")
    page.emulate_media(media="print")
    printed = page.evaluate("""() => ({
      pre: [...document.querySelectorAll('article pre')].map(e => getComputedStyle(e).whiteSpace),
      math: [...document.querySelectorAll('article div.math')].map(e => getComputedStyle(e).overflowX),
      cells: [...document.querySelectorAll('article td')].slice(0, 50).map(e => getComputedStyle(e).whiteSpace),
    })""")
    page.close()
    assert printed["pre"] and set(printed["pre"]) == {"pre-wrap"}, printed["pre"]
    assert printed["math"] and set(printed["math"]) == {"visible"}, printed["math"]
    assert "nowrap" not in printed["cells"], printed["cells"]

    record_property("book_pages", len(pages))
    print(f"book: {len(pages)} pages loaded offline in {seconds:.1f} s, {len(checked)} internal links checked, "
          f"{sum(len(s['images']) for s in states.values())} images, "
          f"{sum(s['typeset'] for s in states.values())} formulas typeset; screenshots in {shots}")
