"""Layers of npid_lib, checked by reading the source with ``ast`` (nothing is imported).

Layers, lowest first (a module may import package modules only from its own layer or
a layer below it)::

    _checks      base: input checks shared by everything
    paper        maths: published numbers, SRV-02B data
    theory       maths: NPIDDesign, sectors, regulator, phase rule, references
    symbolic     maths: sympy derivations
    servo        maths: plant, controller, loop, metrics (numba)
    experiments  maths: Section 6 experiments, live-sweep numbers
    coursework   maths: the exercises' answers and their checks (right / not yet + hint)
    plots        matplotlib
    widgets      ipywidgets dashboards
    reproduce    experiments + plots -> files
    cli          command line, plus ``npid_lib/__main__.py`` and ``npid_lib/__init__.py``

Every import counts, including lazy ones inside functions and relative ones (resolved to
absolute names).  Only import-time imports (not inside a ``def``, not under
``if TYPE_CHECKING:``) make edges for the import-cycle check.

The checker functions take the package root (the folder holding ``__init__.py``) so
they can be run on another copy: ``NPID_LAYER_ROOT=/tmp/copy/npid_lib pytest
tests/test_layers.py``.
"""
from __future__ import annotations

import ast
import functools
import os
from dataclasses import dataclass
from pathlib import Path

import pytest

DEFAULT_ROOT = Path(__file__).resolve().parents[1] / "npid_lib"
ROOT = Path(os.environ.get("NPID_LAYER_ROOT") or DEFAULT_ROOT).resolve()

#: Layers, lowest first.
LAYERS = ("_checks", "paper", "theory", "symbolic", "servo", "experiments", "coursework",
          "plots", "widgets", "reproduce", "cli")
#: The base and maths layers: numbers only, importable without any GUI stack.
MATHS = ("_checks", "paper", "theory", "symbolic", "servo", "experiments", "coursework")

# What the maths layers must never import ("{pkg}" is the package's own name), and why.
MATHS_FORBIDDEN = {
    "matplotlib": "plotting",
    "ipywidgets": "widgets",
    "ipympl": "widgets",
    "IPython": "IPython",
    "{pkg}.plots": "plotting",
    "{pkg}.widgets": "widgets",
    "{pkg}.reproduce": "the reproduce layer",
    "{pkg}.cli": "the command line",
}
# What plots must never import.
PLOTS_FORBIDDEN = {
    "ipywidgets": "widgets",
    "ipympl": "widgets",
    "{pkg}.widgets": "widgets",
    "{pkg}.reproduce": "the reproduce layer",
    "{pkg}.cli": "the command line",
}


# --------------------------------------------------------------------------- collection

@dataclass(frozen=True)
class Import:
    module: str          # importing module, e.g. "npid_lib.servo.loop"
    path: str            # its file for messages, e.g. "npid_lib/servo/loop.py"
    line: int
    target: str          # absolute dotted name imported, e.g. "npid_lib.theory.references"
    import_time: bool    # runs when the module is imported (not in a def, not TYPE_CHECKING)
    error: str = ""      # set when a relative import cannot be resolved


def module_files(root: Path) -> dict[str, Path]:
    """``{dotted module name: file}`` for every ``.py`` file of the package at ``root``."""
    root = Path(root)
    pkg = root.name
    out: dict[str, Path] = {}
    for path in sorted(root.rglob("*.py")):
        rel = path.relative_to(root)
        if any(part == "__pycache__" or part.startswith(".") for part in rel.parts):
            continue
        parts = [pkg, *rel.with_suffix("").parts]
        if parts[-1] == "__init__":
            parts.pop()
        out[".".join(parts)] = path
    return out


def _is_type_checking(test: ast.expr) -> bool:
    return ((isinstance(test, ast.Name) and test.id == "TYPE_CHECKING")
            or (isinstance(test, ast.Attribute) and test.attr == "TYPE_CHECKING"))


class _Collector(ast.NodeVisitor):
    def __init__(self, module: str, path: str, is_package: bool, modules: set[str]):
        self.module, self.path, self.modules = module, path, modules
        # the package that relative imports with level 1 are relative to
        self.package = module if is_package else module.rpartition(".")[0]
        self.depth_def = 0        # > 0 inside a def / lambda
        self.depth_tc = 0         # > 0 inside ``if TYPE_CHECKING:``
        self.found: list[Import] = []

    def _add(self, node: ast.AST, target: str, error: str = "") -> None:
        self.found.append(Import(self.module, self.path, node.lineno, target,
                                 self.depth_def == 0 and self.depth_tc == 0, error))

    def _function(self, node):
        self.depth_def += 1
        self.generic_visit(node)
        self.depth_def -= 1

    visit_FunctionDef = visit_AsyncFunctionDef = visit_Lambda = _function

    def visit_If(self, node: ast.If) -> None:
        if _is_type_checking(node.test):
            self.visit(node.test)
            self.depth_tc += 1
            for child in node.body:
                self.visit(child)
            self.depth_tc -= 1
            for child in node.orelse:     # the else branch runs at import time
                self.visit(child)
        else:
            self.generic_visit(node)

    def visit_Import(self, node: ast.Import) -> None:
        for alias in node.names:
            self._add(node, alias.name)

    def visit_ImportFrom(self, node: ast.ImportFrom) -> None:
        if node.module == "__future__":
            return
        if node.level:
            base_parts = self.package.split(".")
            if node.level - 1 >= len(base_parts):
                written = "." * node.level + (node.module or "")
                self._add(node, written, f"relative import {written!r} goes above the package")
                return
            base = ".".join(base_parts[:len(base_parts) - (node.level - 1)])
            if node.module:
                base = f"{base}.{node.module}"
        else:
            base = node.module
        targets = []
        for alias in node.names:
            sub = f"{base}.{alias.name}"
            # ``from pkg import name``: the submodule if there is one, else the package
            targets.append(sub if alias.name != "*" and sub in self.modules else base)
        for target in dict.fromkeys(targets):
            self._add(node, target)

    def visit_Call(self, node: ast.Call) -> None:
        # importlib.import_module("a.b") / import_module("a.b") / __import__("a.b")
        func = node.func
        name = func.attr if isinstance(func, ast.Attribute) else getattr(func, "id", None)
        if (name in ("import_module", "__import__") and node.args
                and isinstance(node.args[0], ast.Constant) and isinstance(node.args[0].value, str)
                and not node.args[0].value.startswith(".")):
            self._add(node, node.args[0].value)
        self.generic_visit(node)


@functools.lru_cache(maxsize=None)
def _collect(root: str) -> tuple[Import, ...]:
    root_path = Path(root)
    files = module_files(root_path)
    modules = set(files)
    found: list[Import] = []
    for module, path in files.items():
        display = path.relative_to(root_path.parent).as_posix()
        tree = ast.parse(path.read_text(encoding="utf-8"), filename=display)
        collector = _Collector(module, display, path.name == "__init__.py", modules)
        collector.visit(tree)
        found.extend(collector.found)
    return tuple(found)


def collect_imports(root: Path) -> tuple[Import, ...]:
    """Every import of every module of the package at ``root`` (lazy ones included)."""
    return _collect(str(Path(root).resolve()))


# --------------------------------------------------------------------------- layers

def layer_of(module: str, pkg: str) -> str | None:
    """The layer of a package module (``None`` for outside modules or unknown places)."""
    if module in (pkg, f"{pkg}.__main__"):
        return "cli"
    parts = module.split(".")
    if parts[0] != pkg or len(parts) < 2:
        return None
    return parts[1] if parts[1] in LAYERS else None


def _is_within(name: str, prefix: str) -> bool:
    return name == prefix or name.startswith(prefix + ".")


def _owned(target: str, pkg: str) -> bool:
    return _is_within(target, pkg)


def _forbidden(root: Path, layers, forbidden: dict[str, str], describe) -> list[str]:
    root = Path(root)
    pkg = root.name
    rules = {prefix.format(pkg=pkg): why for prefix, why in forbidden.items()}
    problems = []
    for imp in collect_imports(root):
        layer = layer_of(imp.module, pkg)
        if layer not in layers:
            continue
        for prefix, why in rules.items():
            if _is_within(imp.target, prefix):
                problems.append(f"{imp.path}:{imp.line} imports {imp.target}: "
                                f"{describe(layer)} must not import {why}")
                break
    return problems


def check_maths_pure(root: Path) -> list[str]:
    """Maths layers (and _checks) never import plotting, widgets, IPython, reproduce or cli."""
    def describe(layer):
        return f"the {layer} layer is {'base' if layer == '_checks' else 'maths'} and"
    return _forbidden(root, MATHS, MATHS_FORBIDDEN, describe)


def check_plots_no_widgets(root: Path) -> list[str]:
    """Plots never imports widgets (ipywidgets, ipympl, npid_lib.widgets), reproduce or cli."""
    return _forbidden(root, ("plots",), PLOTS_FORBIDDEN, lambda layer: "the plots layer")


def check_layer_order(root: Path) -> list[str]:
    """Package imports go only to the importer's own layer or a layer below it."""
    root = Path(root)
    pkg = root.name
    problems = []
    for imp in collect_imports(root):
        if imp.error or not _owned(imp.target, pkg):
            continue
        src, dst = layer_of(imp.module, pkg), layer_of(imp.target, pkg)
        if src is None or dst is None:
            continue        # reported by check_every_module_has_a_layer / check_imports_resolve
        if LAYERS.index(dst) > LAYERS.index(src):
            allowed = ", ".join(reversed(LAYERS[:LAYERS.index(src) + 1]))
            problems.append(f"{imp.path}:{imp.line} imports {imp.target}: the {src} layer "
                            f"must not import the {dst} layer above it "
                            f"({src} may import only {allowed})")
    return problems


def check_every_module_has_a_layer(root: Path) -> list[str]:
    """Every module of the package sits in one of the listed layers."""
    root = Path(root)
    return [f"{path.relative_to(root.parent).as_posix()}: module {module} is in no layer "
            f"(known layers: {', '.join(LAYERS)})"
            for module, path in module_files(root).items() if layer_of(module, root.name) is None]


def check_imports_resolve(root: Path) -> list[str]:
    """Every import of the package's own modules names a module that exists."""
    root = Path(root)
    modules = set(module_files(root))
    problems = []
    for imp in collect_imports(root):
        if imp.error:
            problems.append(f"{imp.path}:{imp.line} imports {imp.target}: {imp.error}")
        elif _owned(imp.target, root.name) and imp.target not in modules:
            problems.append(f"{imp.path}:{imp.line} imports {imp.target}: "
                            f"no such module in {root.name}")
    return problems


def _nearest_module(target: str, modules: set[str]) -> str | None:
    while target and target not in modules:
        target = target.rpartition(".")[0]
    return target or None


def find_cycles(root: Path) -> list[str]:
    """Import cycles among the package's modules, counting import-time imports only.

    One cycle is reported per strongly connected component, as the chain of modules
    followed by where each step is imported.
    """
    root = Path(root)
    modules = set(module_files(root))
    edges: dict[str, dict[str, Import]] = {m: {} for m in modules}
    for imp in collect_imports(root):
        if not imp.import_time or imp.error or not _owned(imp.target, root.name):
            continue
        dst = _nearest_module(imp.target, modules)
        if dst is not None:
            edges[imp.module].setdefault(dst, imp)    # first (lowest line) import wins

    # Tarjan's strongly connected components
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    components: list[list[str]] = []

    def strongconnect(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in sorted(edges[v]):
            if w not in index:
                strongconnect(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                comp.append(w)
                if w == v:
                    break
            components.append(sorted(comp))

    for v in sorted(modules):
        if v not in index:
            strongconnect(v)

    problems = []
    for comp in sorted(components):
        start = comp[0]
        if len(comp) == 1 and start not in edges[start]:
            continue
        # shortest path start -> ... -> start inside the component (breadth first)
        members = set(comp)
        parent: dict[str, str] = {}
        frontier, seen, closing = [start], {start}, None
        while frontier and closing is None:
            nxt = []
            for v in frontier:
                for w in sorted(edges[v]):
                    if w == start:
                        closing = v
                        break
                    if w in members and w not in seen:
                        seen.add(w)
                        parent[w] = v
                        nxt.append(w)
                if closing is not None:
                    break
            frontier = nxt
        chain = [closing]
        while chain[-1] != start:
            chain.append(parent[chain[-1]])
        chain = [*reversed(chain), start]
        steps = "; ".join(f"{edges[a][b].path}:{edges[a][b].line} imports {edges[a][b].target}"
                          for a, b in zip(chain, chain[1:]))
        problems.append(f"import cycle: {' -> '.join(chain)} ({steps})")
    return problems


# --------------------------------------------------------------------------- the tests

def _assert_none(problems: list[str]) -> None:
    if problems:
        pytest.fail(f"{len(problems)} problem(s):\n" + "\n".join(problems), pytrace=False)


def test_package_found():
    assert (ROOT / "__init__.py").is_file(), f"no package at {ROOT}"


def test_every_module_has_a_layer():
    _assert_none(check_every_module_has_a_layer(ROOT))


def test_internal_imports_resolve():
    _assert_none(check_imports_resolve(ROOT))


def test_maths_layers_import_no_plotting_widgets_or_front_ends():
    _assert_none(check_maths_pure(ROOT))


def test_plots_import_no_widgets():
    _assert_none(check_plots_no_widgets(ROOT))


def test_layer_order():
    _assert_none(check_layer_order(ROOT))


def test_no_import_cycles():
    _assert_none(find_cycles(ROOT))


# --------------------------------------------------------------------------- self-test

def _write(root: Path, files: dict[str, str]) -> Path:
    for rel, text in files.items():
        path = root / rel
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text, encoding="utf-8")
    return root


@pytest.fixture
def fake(tmp_path) -> Path:
    """A tiny npid_lib with one plotting import in theory and a two-module cycle."""
    return _write(tmp_path / "npid_lib", {
        "__init__.py": "",
        "_checks.py": "",
        "theory/__init__.py": "",
        "theory/sectors.py": "",
        "theory/x.py": "import math\nimport matplotlib\n",
        "theory/a.py": "from . import b\n",
        "theory/b.py": "from typing import TYPE_CHECKING\n"
                       "from .. import _checks\n"
                       "from .a import thing\n"
                       "if TYPE_CHECKING:\n"
                       "    from . import x\n",
        "theory/c.py": "from ..theory import sectors\n"      # a module: npid_lib.theory.sectors
                       "from ..theory import NAME\n"         # not a module: npid_lib.theory
                       "def later():\n"
                       "    from ..servo.loop import run\n",  # lazy, and above theory
        "servo/__init__.py": "",
        "servo/loop.py": "from ..theory import x\n",
    })


def test_checker_resolves_relative_lazy_and_type_checking_imports(fake):
    found = {(i.path, i.line, i.target, i.import_time) for i in collect_imports(fake)}
    assert ("npid_lib/theory/b.py", 2, "npid_lib._checks", True) in found
    assert ("npid_lib/theory/b.py", 3, "npid_lib.theory.a", True) in found
    assert ("npid_lib/theory/b.py", 5, "npid_lib.theory.x", False) in found   # TYPE_CHECKING
    assert ("npid_lib/theory/c.py", 1, "npid_lib.theory.sectors", True) in found
    assert ("npid_lib/theory/c.py", 2, "npid_lib.theory", True) in found
    assert ("npid_lib/theory/c.py", 4, "npid_lib.servo.loop", False) in found  # lazy


def test_checker_reports_plotting_import_layer_breach_and_cycle(fake):
    assert check_maths_pure(fake) == [
        "npid_lib/theory/x.py:2 imports matplotlib: "
        "the theory layer is maths and must not import plotting"]
    assert check_layer_order(fake) == [
        "npid_lib/theory/c.py:4 imports npid_lib.servo.loop: the theory layer must not "
        "import the servo layer above it (theory may import only theory, paper, _checks)"]
    # b -> x is only under TYPE_CHECKING, so x is in no cycle; a <-> b is
    assert find_cycles(fake) == [
        "import cycle: npid_lib.theory.a -> npid_lib.theory.b -> npid_lib.theory.a "
        "(npid_lib/theory/a.py:1 imports npid_lib.theory.b; "
        "npid_lib/theory/b.py:3 imports npid_lib.theory.a)"]
    assert check_every_module_has_a_layer(fake) == []
    assert check_imports_resolve(fake) == []


def test_checker_reports_widgets_in_plots_stray_modules_and_bad_imports(tmp_path):
    root = _write(tmp_path / "npid_lib", {
        "__init__.py": "",
        "plots/__init__.py": "",
        "plots/p.py": "import numpy\n\ndef f():\n    import ipywidgets\n",
        "stray.py": "from .theory.gone import y\nfrom ... import z\n",
    })
    assert check_plots_no_widgets(root) == [
        "npid_lib/plots/p.py:4 imports ipywidgets: the plots layer must not import widgets"]
    assert check_every_module_has_a_layer(root) == [
        "npid_lib/stray.py: module npid_lib.stray is in no layer "
        f"(known layers: {', '.join(LAYERS)})"]
    assert check_imports_resolve(root) == [
        "npid_lib/stray.py:1 imports npid_lib.theory.gone: no such module in npid_lib",
        "npid_lib/stray.py:2 imports ...: relative import '...' goes above the package"]
