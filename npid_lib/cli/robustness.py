"""``python -m npid_lib robustness``: does Theorem 1's proof cover Table 1's plants, and what does it cost?

Draws --samples plants from Table 1's 90 % ranges (a0 = 2.36 +- 0.15 1/s, b0 = 5.89 +- 0.3
rad/(V s), and the Coulomb torque 0.015 N m +- 30 %, our choice), as normals (the range is
+- 1.645 sigma) or uniformly, and reports: the share of plants for which the paper's P still
proves Theorem 1 (Q_L(theta) positive definite); the exact answer for the whole (a0, b0) box
from its four vertices; a robust P from the vertex LMI (cvxpy, Clarabel) and its cost against
the paper's design (share of state space where high gain is allowed, C P B, the time-to-arrive
line, Figure 5's simulated RMS error at m1 = 5); and the 5, 50, 95 % quantiles over the plants of
Figure 5's RMS error and Table 2's residual (1 rad/s, 0.2 rad) for PID and NPID (m1 = 0, 1, 2, 5).
--workers K > 1 runs the simulations in K spawned processes; the numbers are the same.
"""
from __future__ import annotations

import argparse

from .output import strict_json

#: Flag defaults.
DEFAULT_SAMPLES = 2000
DEFAULT_SEED = 0
DEFAULT_DISTRIBUTION = "normal"
#: Bounds of the flags: beyond them the command would run for hours or oversubscribe any machine.
MAX_SAMPLES = 1_000_000
MAX_WORKERS = 256


def add_parser(sub) -> None:
    from ..experiments.monte_carlo import DISTRIBUTIONS

    p = sub.add_parser("robustness", help="Theorem 1 over Table 1's uncertainty: vertex check, robust LMI, "
                                          "Monte Carlo of the simulated servo",
                       description=__doc__.split("\n\n", 1)[1])
    p.add_argument("--samples", type=int, default=DEFAULT_SAMPLES, metavar="N",
                   help=f"plants drawn (default {DEFAULT_SAMPLES})")
    p.add_argument("--seed", type=int, default=DEFAULT_SEED, metavar="S",
                   help=f"seed of the draws (default {DEFAULT_SEED})")
    p.add_argument("--distribution", choices=DISTRIBUTIONS, default=DEFAULT_DISTRIBUTION,
                   help=f"how the ranges are read (default {DEFAULT_DISTRIBUTION})")
    p.add_argument("--workers", type=int, default=1, metavar="K",
                   help="processes for the simulations (default 1: in this process)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(run=run)


def _check_flags(args: argparse.Namespace) -> None:
    if not 1 <= args.samples <= MAX_SAMPLES:
        raise ValueError(f"--samples: expected a number of plants from 1 to {MAX_SAMPLES}, got {args.samples}")
    if args.seed < 0:
        raise ValueError(f"--seed: expected a seed >= 0, got {args.seed}")
    if not 1 <= args.workers <= MAX_WORKERS:
        raise ValueError(f"--workers: expected 1 to {MAX_WORKERS} processes, got {args.workers}")


def _design_entry(design, cost, fig5, box, with_P: bool = True) -> dict:
    from ..theory import robust

    entry = {"P": design.P.tolist()} if with_P else {}
    entry.update(certifies_box=robust.vertex_check(design.P, box, design.K0).certifies_box,
                 box_margin=cost.box_margin, certified_box_scale=robust.certified_scale(design.P, box, design.K0),
                 high_gain_fraction=cost.high_gain_fraction, cpb=cost.cpb, cpb_cosine=cost.cpb_cosine,
                 time_to_arrive_s=cost.time_to_arrive_s,
                 figure5_m1=fig5.m1, figure5_rms_error_rad=fig5.rms_error_rad.tolist())
    return entry


def report(samples: int, seed: int, distribution: str, workers: int = 1) -> dict:
    """Everything the command prints, as one dict of plain numbers (the ``--json`` object)."""
    from ..experiments import monte_carlo as mc
    from ..experiments.robust_cost import figure5_cost
    from ..theory import robust
    from ..theory.design import paper_design

    box = robust.TABLE1_BOX
    nominal = paper_design()
    plants = mc.sample_plants(samples, seed, distribution, box)
    check = robust.vertex_check(nominal.P, box)
    lmi = robust.robust_max_share(box)
    closest = robust.robust_lmi(box)
    fig5_nominal, fig5_robust = figure5_cost(nominal), figure5_cost(lmi.design)
    fig5_closest = figure5_cost(closest.design)
    if workers > 1:
        with mc.process_pool(workers) as pool:
            sim = mc.simulate_plants(plants, executor=pool)
    else:
        sim = mc.simulate_plants(plants)
    return {
        "samples": samples,
        "seed": seed,
        "distribution": distribution,
        "box": {"a0": [round(box.a0 - box.da0, 12), round(box.a0 + box.da0, 12)],
                "b0": [round(box.b0 - box.db0, 12), round(box.b0 + box.db0, 12)]},
        "plants_in_box_fraction": float(plants.in_box.mean()),
        "nominal_certified_fraction": mc.certified_fraction(nominal.P, plants),
        "robust_certified_fraction": mc.certified_fraction(lmi.P, plants),
        "robust_closest_certified_fraction": mc.certified_fraction(closest.P, plants),
        "nominal_vertices_certified": check.certified_count,
        "vertices": check.vertices.tolist(),
        "nominal_vertex_min_eigenvalues": check.min_eigenvalues.tolist(),
        "robust_design": dict(_design_entry(lmi.design, robust.design_cost(lmi.design, box), fig5_robust, box),
                              solver=lmi.solver, status=lmi.status, objective=lmi.objective, margin=lmi.margin,
                              share_bound=lmi.share_bound),
        "robust_design_closest": dict(_design_entry(closest.design, robust.design_cost(closest.design, box),
                                                    fig5_closest, box),
                                      solver=closest.solver, status=closest.status, objective=closest.objective,
                                      margin=closest.margin),
        "nominal_design": _design_entry(nominal, robust.design_cost(nominal, box), fig5_nominal, box),
        "figure5_frequency_rad_s": fig5_nominal.frequency_rad_s.tolist(),
        "monte_carlo": {
            "m1": sim.m1.tolist(),
            "quantiles": list(sim.quantiles),
            "freq_rad_s": sim.freq,
            "amplitude_rad": sim.amplitude,
            "rms_error_rad": sim.quantile_table("rms_error_rad").tolist(),
            "residual_rad": sim.quantile_table("residual_rad").tolist(),
            "reduction_db": sim.quantile_table("reduction_db").tolist(),
        },
    }


def _text(r: dict) -> list[str]:
    nd, rd, cd, m = r["nominal_design"], r["robust_design"], r["robust_design_closest"], r["monte_carlo"]
    box = r["box"]
    lines = [
        f"Plants: {r['samples']} drawn ({r['distribution']}, seed {r['seed']}) from a0 in "
        f"[{box['a0'][0]:g}, {box['a0'][1]:g}] 1/s, b0 in [{box['b0'][0]:g}, {box['b0'][1]:g}] rad/(V s); "
        f"{100 * r['plants_in_box_fraction']:.1f} % inside that box",
        f"Paper's P proves Theorem 1 for {100 * r['nominal_certified_fraction']:.1f} % of the plants; "
        f"at {r['nominal_vertices_certified']} of the box's 4 vertices; certified box scale "
        f"{nd['certified_box_scale']:.3f} x Table 1's ranges",
        "  vertex [a0, b0]        lambda_min(Q_L)",
    ]
    for v, e in zip(r["vertices"], r["nominal_vertex_min_eigenvalues"]):
        lines.append(f"  [{v[0]:.2f}, {v[1]:.2f}]           {e:+.4f}")
    for name, d, frac in (("max-share", rd, r["robust_certified_fraction"]),
                          ("closest", cd, r["robust_closest_certified_fraction"])):
        what = ("largest high-gain share, supremum " + f"{d['share_bound']:.4f}" if name == "max-share"
                else "closest to the paper's P in the Frobenius norm")
        lines += [f"Robust P, {name} (vertex LMI, {d['solver']} {d['status']}, Q_L(v) >= {d['margin']:g} I, "
                  f"{what}): certifies the box {d['certifies_box']} (lambda_min {d['box_margin']:.4f}), "
                  f"{100 * frac:.1f} % of the plants, box scale {d['certified_box_scale']:.3f}",
                  "  P = [" + "; ".join(" ".join(f"{x:.6g}" for x in row) for row in d["P"]) + "]"]
    cols = ((nd, "paper"), (rd, "max-share"), (cd, "closest"))
    lines.append(f"{'cost':<36s}" + "".join(f"{n:>12s}" for _, n in cols))
    for label, key, fmt in (("high-gain share of state space", "high_gain_fraction", ".4f"),
                            ("C P B (scales with P)", "cpb", ".4g"),
                            ("C P B / (|P B| |C|) (scale-free)", "cpb_cosine", ".4f"),
                            ("time-to-arrive line [s]", "time_to_arrive_s", ".4f")):
        lines.append(f"{label:<36s}" + "".join(f"{d[key]:>12{fmt}}" for d, _ in cols))
    for i, w in enumerate(r["figure5_frequency_rad_s"]):
        if w in (1.0, 5.0, 10.0, 15.0):
            label = f"Fig. 5 error, m1 {nd['figure5_m1']:g}, {w:g} rad/s [mrad]"
            lines.append(f"{label:<36s}" + "".join(f"{1e3 * d['figure5_rms_error_rad'][i]:>12.3f}" for d, _ in cols))
    q = " / ".join(f"{100 * p:g} %" for p in m["quantiles"])
    lines.append(f"Monte Carlo at {m['freq_rad_s']:g} rad/s, {m['amplitude_rad']:g} rad, paper's NPID "
                 f"(quantiles {q}):")
    lines.append(f"  {'m1':>4s}  {'RMS error [mrad]':>26s}  {'residual [mrad]':>26s}  {'reduction [dB]':>20s}")
    for i, m1 in enumerate(m["m1"]):
        e = " ".join(f"{1e3 * v:8.3f}" for v in m["rms_error_rad"][i])
        res = " ".join(f"{1e3 * v:8.3f}" for v in m["residual_rad"][i])
        red = " ".join(f"{v:6.2f}" for v in m["reduction_db"][i])
        lines.append(f"  {m1:>4g}  {e:>26s}  {res:>26s}  {red:>20s}")
    return lines


def run(args: argparse.Namespace) -> int:
    _check_flags(args)
    r = report(args.samples, args.seed, args.distribution, args.workers)
    if args.json:
        print(strict_json(r))
    else:
        print("\n".join(_text(r)))
    return 0
