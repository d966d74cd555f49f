"""``python -m npid_lib reproduce --out DIR``: regenerate Section 6 (Figures 4-8, Table 2) from the simulated servo.

Writes every figure as PNG and SVG and every table as CSV and JSON into DIR (created if
missing), with a progress bar on stderr; the module npid_lib.reproduce lists the files.
Notebooks 09-11 draw the same results with the same library code.
"""
from __future__ import annotations

import argparse


def add_parser(sub) -> None:
    p = sub.add_parser(
        "reproduce",
        help="regenerate the paper's Figures 4-8 and Table 2 from the simulated servo into a folder",
        description=__doc__.split("\n\n", 1)[1],
    )
    p.add_argument("--out", required=True, metavar="DIR", help="output folder (created if missing)")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    import matplotlib

    from ..reproduce import check_out_dir, reproduce

    check_out_dir(args.out)  # bad --out is reported before any work is done
    # Figures are drawn on Figure objects with the Agg canvas; the pyplot backend of the
    # process is not touched, but set Agg in case a helper falls back on pyplot.
    matplotlib.use("Agg")
    files = reproduce(args.out, progress=not args.quiet)
    print(f"wrote {len(files)} files to {args.out}")
    return 0
