"""``python -m npid_lib reproduce --out DIR [--model table1|calibrated]``: regenerate Section 6 (Figures 4-8, Table 2) from the simulated servo.

Writes every figure as PNG and SVG and every table as CSV and JSON into DIR (created if
missing), with a progress bar on stderr; the module npid_lib.reproduce lists the files.
Notebooks 09-11 draw the same results with the same library code. --model calibrated runs
every experiment on the servo calibrated on PID evidence (notebook 14) instead of the
simulator's defaults (the Table 1 model).

Each file is written whole or not at all (a temporary name, renamed when complete): an
interrupted run (Ctrl-C, SIGTERM) or a full disk leaves only complete files and says on
one line which files it did not write.
"""
from __future__ import annotations

import argparse
import signal
import threading


def add_parser(sub) -> None:
    p = sub.add_parser(
        "reproduce",
        help="regenerate the paper's Figures 4-8 and Table 2 from the simulated servo into a folder",
        description=__doc__.split("\n\n", 1)[1],
    )
    p.add_argument("--out", required=True, metavar="DIR", help="output folder (created if missing)")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.add_argument("--model", default="table1", metavar="MODEL",
                   help="servo model: table1 (the simulator's defaults, Table 1) or calibrated (calibrated on "
                        "PID evidence, notebook 14); default table1")
    p.set_defaults(run=run)


def _terminate(signum, frame):
    raise KeyboardInterrupt  # SIGTERM stops the run like Ctrl-C: the files written stay whole


def run(args: argparse.Namespace) -> int:
    import matplotlib

    from ..reproduce import check_out_dir, reproduce

    from ..reproduce import MODELS

    if args.model not in MODELS:  # bad --model is reported before any work is done
        raise ValueError(f"--model: expected one of {', '.join(MODELS)}, got {args.model!r}")
    check_out_dir(args.out)  # bad --out is reported before any work is done
    # Figures are drawn on Figure objects with the Agg canvas; the pyplot backend of the
    # process is not touched, but set Agg in case a helper falls back on pyplot.
    matplotlib.use("Agg")
    in_main_thread = threading.current_thread() is threading.main_thread()  # signal.signal needs it
    previous = signal.signal(signal.SIGTERM, _terminate) if in_main_thread else None
    try:
        files = reproduce(args.out, progress=not args.quiet, model=args.model)
    except OSError as exc:  # a full disk, a folder removed midway: name the file and keep the note
        err = ValueError(f"--out: cannot write {exc.filename or args.out!r}: {exc.strerror or exc}")
        for note in getattr(exc, "__notes__", ()):
            err.add_note(note)
        raise err from None
    finally:
        if in_main_thread:
            signal.signal(signal.SIGTERM, previous)
    print(f"wrote {len(files)} files to {args.out} (model {args.model})")
    return 0
