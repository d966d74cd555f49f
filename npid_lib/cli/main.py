"""Command line: ``python -m npid_lib <command> ...``.

Each command lives in its own module ``npid_lib.cli.<name>`` that defines

* ``add_parser(subparsers)`` adding its ``argparse`` sub-parser, and
* ``run(args) -> int`` doing the work (printing to stdout).

Bad input anywhere (an argparse error, a ``ValueError`` from the library, an unreadable
file) is reported as one line on stderr, ``npid <command>: error: <what>``, with exit
status 2 and no traceback; the notes of the exception (PEP 678, e.g. the files an
interrupted ``reproduce`` did not write) follow on the same line. Ctrl-C prints
``npid <command>: interrupted`` (and those notes), exit status 130. Numerical warnings are
never printed: each command checks its own results instead.
"""
from __future__ import annotations

import argparse
import importlib
import sys
import warnings

#: Command modules, in the order ``--help`` lists them.
COMMAND_MODULES = [
    "npid_lib.cli.design",
    "npid_lib.cli.simulate",
    "npid_lib.cli.reproduce",
    "npid_lib.cli.calibrate",
    "npid_lib.cli.compare",
    "npid_lib.cli.robustness",
]


class UsageError(ValueError):
    """Bad command-line input; its message is printed as the one error line."""


class _Parser(argparse.ArgumentParser):
    """An ArgumentParser whose errors are a single line on stderr and exit status 2.

    Abbreviated long options are refused (``allow_abbrev=False``) by this parser and by every
    sub-parser (they are made with ``parser_class=_Parser``): inputs are strict.
    """

    def __init__(self, *args, **kwargs):
        kwargs["allow_abbrev"] = False
        super().__init__(*args, **kwargs)

    def error(self, message: str):  # noqa: D401 - argparse API
        raise UsageError(message)


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="python -m npid_lib",
        description="NPID control after Armstrong, Neevel & Kusik (ICRA 1999).",
        allow_abbrev=False,  # inputs are strict: "--sample" is not "--samples"
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    sub.required = True
    for name in COMMAND_MODULES:
        importlib.import_module(name).add_parser(sub)
    return parser


def _one_line(exc: BaseException) -> str:
    """The message and notes of ``exc`` on one line, whatever they held."""
    parts = [str(exc)] + [str(n) for n in getattr(exc, "__notes__", ())]
    return "; ".join(" ".join(p.split()) for p in parts if p.strip())


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else list(argv)
    command = next((a for a in argv if not a.startswith("-")), None)
    prog = f"npid {command}" if command in {m.rsplit('.', 1)[1] for m in COMMAND_MODULES} else "npid"
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)  # numpy's overflow warnings: results are checked
            parser = build_parser()
            args = parser.parse_args(argv)
            return int(args.run(args) or 0)
    except (UsageError, ValueError, OSError) as exc:
        print(f"{prog}: error: {_one_line(exc)}", file=sys.stderr)
        return 2
    except KeyboardInterrupt as exc:
        notes = _one_line(exc)
        print(f"{prog}: interrupted" + (f"; {notes}" if notes else ""), file=sys.stderr)
        return 130
