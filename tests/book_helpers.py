"""What the book and app tests share: the book's build scripts (``book/*.py``) loaded as modules.

``book/`` is not a package (its scripts run as ``python book/build.py``), so the tests load a
script by path, once per test session.
"""
from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]


def book_script(name: str):
    """The module of ``book/<name>.py`` (``"build"`` or ``"dashboards"``), loaded once."""
    spec = importlib.util.spec_from_file_location(f"npid_book_{name}", REPO / "book" / f"{name}.py")
    mod = sys.modules.get(spec.name)
    if mod is None:
        mod = importlib.util.module_from_spec(spec)
        sys.modules[spec.name] = mod
        spec.loader.exec_module(mod)
    return mod
