"""``python -m npid_lib design [--plant FILE.json] [--json]``: the NPID design of Section 2.2.

Without ``--plant``, the paper's SRV-02B design (Section 6, printed K0). A plant file is a
JSON object with keys ``A`` (n x n), ``B`` (n x 1 or length n), ``C`` (1 x n or length n),
``K0`` (length n), ``K_high`` (a list of length-n vectors), and optionally ``Q_L``
(n x n, default identity), ``velocity_index`` (default 0) and ``position_index``
(default 1). Entries are JSON numbers (not strings, not true/false); the file is read only
up to 10 MB and 4 levels of nesting.

Every design printed is verified first: P solves A_L' P + P A_L = -Q_L to a relative
residual of 1e-8, is positive definite, and its estimated relative error is at most 1e-6;
a plant whose numbers cannot be trusted (bad scaling, overflow, poles nearly on the
imaginary axis) is refused with what to change.
"""
from __future__ import annotations

import argparse
import json
import re

import numpy as np

from ..theory.design import NPIDDesign
from .output import strict_json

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


#: Largest plant file read [bytes]: a plant is a few hundred bytes; the bound keeps /dev/zero out.
MAX_PLANT_BYTES = 10_000_000
#: Deepest nesting of a plant file: the object, K_high, one K_i, a row of a 1 x n K_i.
MAX_PLANT_DEPTH = 4
_STRING = re.compile(r'"(?:[^"\\]|\\.)*+"')


def json_depth(text: str) -> int:
    """Deepest nesting of ``[`` and ``{`` in JSON text (brackets inside strings do not count).

    Computed without parsing (vectorised over the bytes), so a file nested 200,000 deep is
    measured before ``json.loads`` would recurse into it.
    """
    codes = np.frombuffer(_STRING.sub('""', text).encode("utf-8", "replace"), dtype=np.uint8)
    step = np.isin(codes, (ord("["), ord("{"))).astype(np.int64) - np.isin(codes, (ord("]"), ord("}")))
    return int(np.cumsum(step).max(initial=0))


def _unique_keys(pairs):
    keys = [k for k, _ in pairs]
    dup = next((k for k in keys if keys.count(k) > 1), None)
    if dup is not None:
        raise ValueError(f"the key {dup!r} is given twice")
    return dict(pairs)


def read_plant_spec(path: str) -> dict:
    """The JSON object of a plant file, read with bounds; ValueError naming ``--plant`` and the file."""
    if not isinstance(path, str) or not path:
        raise ValueError(f"--plant: expected a file name, got {'an empty string' if path == '' else repr(path)}")
    where = f"--plant {path!r}"
    try:
        with open(path, "rb") as fh:
            data = fh.read(MAX_PLANT_BYTES + 1)
    except OSError as exc:
        raise ValueError(f"{where}: cannot read it: {exc.strerror or exc}") from None
    if len(data) > MAX_PLANT_BYTES:
        raise ValueError(f"{where}: the file is larger than {MAX_PLANT_BYTES // 1_000_000} MB "
                         "(a plant file is a few hundred bytes); not read")
    try:
        text = data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise ValueError(f"{where}: the file is not UTF-8 text (byte 0x{data[exc.start]:02x} at offset "
                         f"{exc.start}); save it as UTF-8 JSON") from None
    depth = json_depth(text)
    if depth > MAX_PLANT_DEPTH:
        raise ValueError(f"{where}: the JSON is nested {depth} levels deep; a plant file is at most "
                         f"{MAX_PLANT_DEPTH} (an object of matrices and gain vectors); not parsed")
    try:
        spec = json.loads(text, object_pairs_hook=_unique_keys)
    except json.JSONDecodeError as exc:
        raise ValueError(f"{where}: the file is not valid JSON ({exc.msg} at line {exc.lineno} column "
                         f"{exc.colno})") from None
    except (ValueError, RecursionError) as exc:  # a duplicate key; an integer of over 4300 digits
        raise ValueError(f"{where}: the file is not a valid plant file ({' '.join(str(exc).split())})") from None
    if not isinstance(spec, dict):
        raise ValueError(f"{where}: expected a JSON object with keys {', '.join(REQUIRED_KEYS)}, "
                         f"got {type(spec).__name__}")
    missing = [k for k in REQUIRED_KEYS if k not in spec]
    if missing:
        raise ValueError(f"{where}: missing key {', '.join(repr(k) for k in missing)}")
    unknown = sorted(set(spec) - set(REQUIRED_KEYS) - set(OPTIONAL_KEYS))
    if unknown:
        raise ValueError(f"{where}: unknown key {', '.join(repr(k) for k in unknown)}; "
                         f"expected only {', '.join(REQUIRED_KEYS + OPTIONAL_KEYS)}")
    return spec


def load_plant(path: str) -> NPIDDesign:
    """Read a plant file and build its design; every problem is a ``ValueError`` naming the file and key.

    The design is verified by :class:`~npid_lib.theory.design.NPIDDesign` (P solves its
    Lyapunov equation to 1e-8 relative, is positive definite, and can be trusted to 1e-6);
    a plant whose numbers cannot be trusted is refused with what to rescale.
    """
    spec = read_plant_spec(path)
    try:
        if not isinstance(spec["K_high"], list):
            raise ValueError("K_high: expected a list of gain vectors")
        return NPIDDesign(
            spec["A"], spec["B"], spec["C"], spec["K0"], spec["K_high"], spec.get("Q_L"),
            velocity_index=spec.get("velocity_index", 0), position_index=spec.get("position_index", 1),
        )
    except ValueError as exc:
        raise ValueError(f"--plant {path!r}: {exc}") from None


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
    cpb = f"{d.cpb:.4g}"
    if abs(d.cpb) <= d.cpb_tolerance:
        cpb += f" (zero within its rounding uncertainty {d.cpb_tolerance:.2g}: not claimed positive)"
    lines += [f"C P B (Eqn 31): {cpb}; friction compensation at rest (Proposition 3): {verdict}"]
    return "\n".join(lines)


def run(args: argparse.Namespace) -> int:
    if args.plant is not None:
        d = load_plant(args.plant)
        title = f"NPID design for {args.plant}"
    else:
        from ..theory.design import paper_design

        d = paper_design()
        title = "NPID design for the SRV-02B servo (Section 6: K0 = [2.778, 33.33, 100], K1 = [0, 33.33, 0], Q_L = I)"
    if args.json:
        print(strict_json(design_summary(d)))
    else:
        print(report(d, title))
    return 0
