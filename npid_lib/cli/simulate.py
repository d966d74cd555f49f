"""``python -m npid_lib simulate``: one sinusoid-tracking run on the simulated SRV-02B servo.

Prints the steady-state metrics of the run (the window after --settle seconds, trimmed to
whole reference periods): rms_error_rad, rms_command_V, max_command_V, residual_rad (RMS
error left after removing the least-squares sinusoid at the reference frequency and a
constant, as in Table 2) and high_gain_fraction. m1 = 0 is the linear PID of Section 6.
Sensor noise is off unless --noise or --seed N is given. A run whose metrics are not finite
(the numbers overflowed, e.g. at --amplitude 1e200) prints nothing and names the flags
likely responsible.
"""
from __future__ import annotations

import argparse
import math
import warnings

import numpy as np

from ..servo.metrics import METRIC_KEYS, METRIC_UNITS
from ..servo.settings import RunSettings
from .output import strict_json

#: The defaults the flags show: those of the library's RunSettings, with the command's own
#: reference frequency (2 rad/s: one whole period fits the 7 s window many times over).
DEFAULTS = RunSettings()
DEFAULT_FREQ = 2.0

#: Library parameter names as the flags that set them.
LIBRARY_TO_FLAG = {"freq": "--freq", "amplitude": "--amplitude", "m1": "--m1", "q0": "--q0",
                   "duration": "--duration", "ts": "--ts", "delay_samples": "--delay", "seed": "--seed",
                   "settle": "--settle", "duration, ts": "--duration, --ts"}


def add_parser(sub) -> None:
    d = DEFAULTS
    p = sub.add_parser(
        "simulate",
        help="simulate sinusoid tracking on the SRV-02B and print steady-state metrics",
        description=__doc__.split("\n\n", 1)[1],
    )
    p.add_argument("--freq", type=float, default=DEFAULT_FREQ, metavar="W",
                   help=f"reference frequency [rad/s] (default {DEFAULT_FREQ:g})")
    p.add_argument("--amplitude", type=float, default=d.amplitude, metavar="A",
                   help=f"reference amplitude [rad] (default {d.amplitude:g})")
    p.add_argument("--m1", type=float, default=d.m1, metavar="M",
                   help=f"maximum high-gain coefficient, Eqn (35) (default {d.m1:g}: PID)")
    p.add_argument("--q0", type=float, default=d.q0, metavar="Q",
                   help=f"transition width of Eqn (35) (default {d.q0:g}, the paper's)")
    p.add_argument("--duration", type=float, default=d.duration, metavar="T",
                   help=f"run length [s] (default {d.duration:g})")
    p.add_argument("--ts", type=float, default=d.ts, metavar="S", help=f"sample period [s] (default {d.ts:g})")
    p.add_argument("--settle", type=float, default=d.settle, metavar="S",
                   help=f"transient discarded before the metrics [s] (default {d.settle:g})")
    p.add_argument("--delay", type=int, default=d.controller.delay_samples, metavar="N",
                   help=f"computation delay [samples] (default {d.controller.delay_samples})")
    p.add_argument("--no-friction", action="store_true", help="frictionless servo")
    p.add_argument("--no-quantization", action="store_true", help="ideal (unquantized) sensors")
    p.add_argument("--noise", action="store_true",
                   help=f"add seeded Gaussian sensor noise (std 1 ADC level; seed {d.seed})")
    p.add_argument("--seed", type=int, default=None, metavar="N",
                   help="add the sensor noise with this seed (implies --noise)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(run=run)


def settings_from(args: argparse.Namespace) -> RunSettings:
    """The RunSettings of the flags; a ValueError names the flag the user typed.

    Every rule is the library's (:class:`~npid_lib.servo.settings.RunSettings`), plus one of the
    command's own: at least one whole reference period in the metrics window.
    """
    try:
        settings = RunSettings.make(
            freq=args.freq, amplitude=args.amplitude, duration=args.duration, m1=args.m1, q0=args.q0,
            ts=args.ts, settle=args.settle, friction=not args.no_friction, quantization=not args.no_quantization,
            noise=args.noise or args.seed is not None, seed=DEFAULTS.seed if args.seed is None else args.seed,
            delay_samples=args.delay,
        )
        settings.window_start(whole_periods=True)
    except ValueError as exc:  # the library names its parameter; report the flag the user typed
        name, _, rest = str(exc).partition(": ")
        raise ValueError(f"{LIBRARY_TO_FLAG.get(name, name)}: {rest}") from None
    return settings


#: The flags that can drive a run's numbers out of the float range, most likely first, with
#: the ``args`` attribute each sets.
_RANGE_FLAGS = (("--amplitude", "amplitude"), ("--m1", "m1"), ("--freq", "freq"), ("--q0", "q0"),
                ("--duration", "duration"), ("--ts", "ts"), ("--settle", "settle"), ("--delay", "delay"))


def likely_culprits(args: argparse.Namespace) -> list[str]:
    """The numeric flags given values other than their defaults, most likely to overflow first."""
    defaults = {"amplitude": DEFAULTS.amplitude, "m1": DEFAULTS.m1, "freq": DEFAULT_FREQ, "q0": DEFAULTS.q0,
                "duration": DEFAULTS.duration, "ts": DEFAULTS.ts, "settle": DEFAULTS.settle,
                "delay": DEFAULTS.controller.delay_samples}
    return [f"{flag} {getattr(args, attr):g}" for flag, attr in _RANGE_FLAGS if getattr(args, attr) != defaults[attr]]


def run(args: argparse.Namespace) -> int:
    settings = settings_from(args)
    from ..servo.loop import simulate  # the compiled simulator, loaded only when the command runs
    from ..servo.metrics import steady_state_metrics

    with np.errstate(all="ignore"), warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # overflow is reported below, as one line
        metrics = steady_state_metrics(simulate(settings=settings))
    bad = [k for k in METRIC_KEYS if not math.isfinite(metrics[k])]
    if bad:
        culprits = likely_culprits(args)
        flags = ", ".join(c.split()[0] for c in culprits) or "the settings"
        raise ValueError(
            f"{flags}: the run's metrics are not finite ({', '.join(f'{k} = {metrics[k]}' for k in bad)}): its "
            f"numbers overflowed{' with ' + ', '.join(culprits) if culprits else ''}; bring "
            f"{'them' if len(culprits) > 1 else 'it'} nearer the default")
    if args.json:
        print(strict_json(metrics))
    else:
        for k in METRIC_KEYS:
            print(f"{k:<20s} {metrics[k]:.6g} {METRIC_UNITS[k]}".rstrip())
    return 0
