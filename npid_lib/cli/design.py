"""``python -m npid_lib design [--plant FILE.json] [--json]``: the NPID design of Section 2.2.

Without ``--plant``, the paper's SRV-02B design (Section 6, printed K0). A plant file is a
JSON object with keys ``A`` (n x n), ``B`` (n x 1 or length n), ``C`` (1 x n or length n),
``K0`` (length n), ``K_high`` (a list of length-n vectors), and optionally ``Q_L``
(n x n, default identity), ``velocity_index`` (default 0) and ``position_index``
(default 1).
"""
from __future__ import annotations

import argparse
import json

import numpy as np

from ..theory.design import NPIDDesign

REQUIRED_KEYS = ("A", "B", "C", "K0", "K_high")
OPTIONAL_KEYS = ("Q_L", "velocity_index", "position_index")


def add_parser(sub) -> None:
    p = sub.add_parser(
        "design",
        help="NPID design: closed-loop poles, P, Q_k, CPB, time-to-arrive lines",
        description=__doc__.split("\n\n", 1)[1],
    )
    p.add_argument("--plant", metavar="FILE.json", help="plant and gains as JSON (default: the paper's SRV-02B)")
    p.add_argument("--json", action="store_true", help="print one JSON object instead of a report")
    p.set_defaults(run=run)


def load_plant(path: str) -> NPIDDesign:
    """Read a plant file and build its design; every problem is a ``ValueError`` naming it."""
    try:
        with open(path, encoding="utf-8") as fh:
            text = fh.read()
    except OSError as exc:
        raise ValueError(f"--plant: cannot read {path!r}: {exc.strerror}") from None
    try:
        spec = json.loads(text)
    except json.JSONDecodeError as exc:
        raise ValueError(f"--plant: {path!r} is not valid JSON ({exc.msg} at line {exc.lineno} column {exc.colno})") from None
    if not isinstance(spec, dict):
        raise ValueError(f"--plant: expected a JSON object with keys {', '.join(REQUIRED_KEYS)}, got {type(spec).__name__}")
    missing = [k for k in REQUIRED_KEYS if k not in spec]
    if missing:
        raise ValueError(f"--plant: missing key {', '.join(repr(k) for k in missing)} in {path!r}")
    unknown = sorted(set(spec) - set(REQUIRED_KEYS) - set(OPTIONAL_KEYS))
    if unknown:
        raise ValueError(f"--plant: unknown key {', '.join(repr(k) for k in unknown)} in {path!r}; "
                         f"expected only {', '.join(REQUIRED_KEYS + OPTIONAL_KEYS)}")
    if not isinstance(spec["K_high"], list):
        raise ValueError("K_high: expected a list of gain vectors")
    return NPIDDesign(
        spec["A"], spec["B"], spec["C"], spec["K0"], spec["K_high"], spec.get("Q_L"),
        velocity_index=spec.get("velocity_index", 0), position_index=spec.get("position_index", 1),
    )


def design_summary(d: NPIDDesign) -> dict:
    """The JSON-ready summary printed by ``design --json``."""
    return {
        "closed_loop_poles": [[float(p.real), float(p.imag)] for p in d.closed_loop_poles],
        "P": d.P.tolist(),
        "Q_k": [q.tolist() for q in d.Q_k],
        "Q_k_raw": [q.tolist() for q in d.Q_k_raw],
        "cpb": d.cpb,
        "friction_compensation": d.friction_compensation,
        "time_to_arrive_s": [d.time_to_arrive(k) for k in range(len(d.Q_k))],
    }


def _matrix(m: np.ndarray, indent: str = "    ") -> str:
    return "\n".join(indent + "  ".join(f"{v: .6g}".rjust(12) for v in r) for r in np.atleast_2d(m))


def report(d: NPIDDesign, title: str) -> str:
    """A readable report of the same numbers as :func:`design_summary`."""
    lines = [title, ""]
    poles = ", ".join(
        f"{p.real:.4g}" if abs(p.imag) < 1e-12 else f"{p.real:.4g}{p.imag:+.4g}j" for p in d.closed_loop_poles
    )
    lines += [f"closed-loop poles of A_L = A - B K0 (Eqn 12): {poles}", ""]
    lines += ["P, solving A_L' P + P A_L = -Q_L (Eqn 13):", _matrix(d.P), ""]
    for k, (q, qr) in enumerate(zip(d.Q_k, d.Q_k_raw), start=1):
        lines += [f"Q_k{k} = K{k}' B' P + P B K{k} (Eqn 16), scaled to norm 1 (Eqn 34):", _matrix(q)]
        lines += [f"  unscaled spectral norm: {np.linalg.norm(qr, 2):.6g}"]
        tta = d.time_to_arrive(k - 1)
        for t in tta:
            # which side of the line is in the sector: test a point in quadrant IV just slower
            e, edot = 1.0, -1.0 / (1.5 * t)
            x = np.zeros(d.n)
            x[d.position_index], x[d.velocity_index] = e, edot
            side = "longer" if d.sector_value(x, k - 1) >= 0 else "shorter"
            lines += [f"  sector boundary line in the (e, edot) slice at time to arrive -e/edot = {t:.4g} s "
                      f"(high gain allowed on the side of {side} times)"]
        if not tta:
            lines += ["  no sector boundary line in quadrants II or IV of the (e, edot) slice"]
        lines.append("")
    verdict = "yes" if d.friction_compensation else "no"
    lines += [f"C P B (Eqn 31): {d.cpb:.4f}; friction compensation at rest (Proposition 3): {verdict}"]
    return "\n".join(lines)


def run(args: argparse.Namespace) -> int:
    if args.plant:
        d = load_plant(args.plant)
        title = f"NPID design for {args.plant}"
    else:
        from ..theory.design import paper_design

        d = paper_design()
        title = "NPID design for the SRV-02B servo (Section 6: K0 = [2.778, 33.33, 100], K1 = [0, 33.33, 0], Q_L = I)"
    if args.json:
        print(json.dumps(design_summary(d), indent=2))
    else:
        print(report(d, title))
    return 0
