"""``python -m npid_lib simulate``: one sinusoid-tracking run on the simulated SRV-02B servo.

Prints the steady-state metrics of the run (the window after --settle seconds, trimmed to
whole reference periods): rms_error_rad, rms_command_V, max_command_V, residual_rad (RMS
error left after removing the least-squares sinusoid at the reference frequency and a
constant, as in Table 2) and high_gain_fraction. m1 = 0 is the linear PID of Section 6.
Sensor noise is off unless --noise or --seed N is given.
"""
from __future__ import annotations

import argparse
import math
import json

from .. import _checks

# Kept here (equal to npid_lib.simulate's, which a test checks) so that building the command
# line does not import the compiled simulator: other commands start without loading numba.
METRIC_KEYS = ("rms_error_rad", "rms_command_V", "max_command_V", "residual_rad", "high_gain_fraction")
DEFAULT_SETTLE_S = 3.0

UNITS = {"rms_error_rad": "rad", "rms_command_V": "V", "max_command_V": "V", "residual_rad": "rad",
         "high_gain_fraction": ""}


def add_parser(sub) -> None:
    p = sub.add_parser(
        "simulate",
        help="simulate sinusoid tracking on the SRV-02B and print steady-state metrics",
        description=__doc__.split("\n\n", 1)[1],
    )
    p.add_argument("--freq", type=float, default=2.0, metavar="W", help="reference frequency [rad/s] (default 2)")
    p.add_argument("--amplitude", type=float, default=0.2, metavar="A", help="reference amplitude [rad] (default 0.2)")
    p.add_argument("--m1", type=float, default=0.0, metavar="M", help="maximum high-gain coefficient, Eqn (35) (default 0: PID)")
    p.add_argument("--q0", type=float, default=0.006, metavar="Q", help="transition width of Eqn (35) (default 0.006)")
    p.add_argument("--duration", type=float, default=10.0, metavar="T", help="run length [s] (default 10)")
    p.add_argument("--ts", type=float, default=1e-3, metavar="S", help="sample period [s] (default 0.001)")
    p.add_argument("--settle", type=float, default=DEFAULT_SETTLE_S, metavar="S",
                   help=f"transient discarded before the metrics [s] (default {DEFAULT_SETTLE_S:g})")
    p.add_argument("--delay", type=int, default=0, metavar="N", help="computation delay [samples] (default 0)")
    p.add_argument("--no-friction", action="store_true", help="frictionless servo")
    p.add_argument("--no-quantization", action="store_true", help="ideal (unquantized) sensors")
    p.add_argument("--noise", action="store_true", help="add seeded Gaussian sensor noise (std 1 ADC level; seed 0)")
    p.add_argument("--seed", type=int, default=None, metavar="N",
                   help="add the sensor noise with this seed (implies --noise)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(run=run)


def _validate(args: argparse.Namespace) -> None:
    """Check every flag; a ValueError names the flag, the value and what was expected."""
    def flag(name, check, value):
        try:
            check(name, value)
        except ValueError as exc:
            raise ValueError(f"--{name.replace('_', '-')}: {str(exc).split(': ', 1)[1]}") from None

    flag("freq", _checks.positive, args.freq)
    flag("amplitude", _checks.nonnegative, args.amplitude)
    flag("m1", _checks.nonnegative, args.m1)
    flag("q0", _checks.positive, args.q0)
    flag("duration", _checks.positive, args.duration)
    flag("ts", _checks.positive, args.ts)
    flag("settle", _checks.nonnegative, args.settle)
    if args.delay < 0:
        raise ValueError(f"--delay: expected an integer >= 0, got {args.delay}")
    if args.seed is not None and args.seed < 0:
        raise ValueError(f"--seed: expected an integer >= 0, got {args.seed}")
    ratio = args.duration / args.ts
    if round(ratio) < 2 or abs(ratio - round(ratio)) > 1e-6 * max(1.0, ratio):
        raise ValueError(f"--duration, --ts: expected --duration to hold a whole number (at least 2) of sample "
                         f"periods --ts, got --duration {args.duration:g} s and --ts {args.ts:g} s")
    if args.ts > 0.1:
        raise ValueError(f"--ts: expected a sample period <= 0.1 s for a servo with poles near 24 rad/s, got {args.ts:g} s")
    if args.settle >= args.duration:
        raise ValueError(f"--settle: expected less than --duration {args.duration:g} s, got {args.settle:g} s")
    period = 2 * math.pi / args.freq
    if args.duration - args.settle < period:
        raise ValueError(f"--freq: expected at least one whole reference period (2 pi / --freq = {period:.4g} s) in the "
                         f"metrics window (--duration {args.duration:g} s minus --settle {args.settle:g} s); "
                         f"got --freq {args.freq:g} rad/s: lengthen --duration or raise --freq")


#: Library parameter names as the flags that set them.
LIBRARY_TO_FLAG = {"freq": "--freq", "amplitude": "--amplitude", "m1": "--m1", "q0": "--q0",
                   "duration": "--duration", "ts": "--ts", "delay_samples": "--delay", "seed": "--seed",
                   "settle": "--settle"}


def run(args: argparse.Namespace) -> int:
    _validate(args)
    from ..servo.loop import simulate, steady_state_metrics

    try:
        result = simulate(
            freq=args.freq, amplitude=args.amplitude, duration=args.duration, m1=args.m1, q0=args.q0,
            ts=args.ts, friction=not args.no_friction, quantization=not args.no_quantization,
            noise=args.noise or args.seed is not None, seed=0 if args.seed is None else args.seed,
            delay_samples=args.delay,
        )
    except ValueError as exc:  # the library names its parameter; report the flag the user typed
        name, _, rest = str(exc).partition(": ")
        raise ValueError(f"{LIBRARY_TO_FLAG.get(name, name)}: {rest}") from None
    metrics = steady_state_metrics(result, settle=args.settle)
    if args.json:
        print(json.dumps(metrics, indent=2))
    else:
        for k in METRIC_KEYS:
            print(f"{k:<20s} {metrics[k]:.6g} {UNITS[k]}".rstrip())
    return 0
