"""Figure 4: PID and NPID tracking one sinusoid, with the chatter of each and where it comes from (Section 6.1).

This module is numbers only; it draws nothing.
"""
from __future__ import annotations

from dataclasses import dataclass, field

from .. import _checks
from ..servo.loop import SimResult, simulate
from ..servo.metrics import chatter_index, run_summary, window_start
from .choices import DURATION_S, FIGURE4_AMPLITUDE_RAD, FIGURE4_FREQ_RAD_S, FIGURE4_M1, SEED, SETTLE_S

@dataclass
class Figure4Runs:
    """PID and NPID tracking the same sinusoid (Figure 4), plus chatter measures.

    Attributes
    ----------
    pid, npid : SimResult
        The m1 = 0 and m1 = :data:`FIGURE4_M1` runs (full time series).
    freq, amplitude : float
        Reference [rad/s], [rad].
    window_start_s : float
        Start of the steady-state window used by ``summary`` [s].
    summary : dict
        ``{"pid": {...}, "npid": {...}}`` with the steady-state metrics of
        :func:`~npid_lib.servo.metrics.steady_state_metrics` plus ``chatter_V`` (RMS sample-to-sample
        change of the command, :func:`~npid_lib.servo.metrics.chatter_index`) and ``mean_k1`` (mean high-gain coefficient).
    chatter_sources : dict
        Chatter index [V] of the NPID and PID runs under increasingly non-ideal sensing:
        keys ``"ideal sensors"``, ``"quantization"``, ``"quantization + noise"``,
        ``"quantization + noise, no q1 filter"``, ``"quantization + noise + 1-sample delay"``;
        each value ``(pid_chatter_V, npid_chatter_V)``.
    settings : dict
        The simulate() keywords of the two runs.
    """

    pid: SimResult
    npid: SimResult
    freq: float
    amplitude: float
    window_start_s: float
    summary: dict
    chatter_sources: dict
    settings: dict = field(default_factory=dict)


def figure4_runs(freq: float = FIGURE4_FREQ_RAD_S, amplitude: float = FIGURE4_AMPLITUDE_RAD,
                 m1: float = FIGURE4_M1, noise: bool = True, seed: int = SEED,
                 settings=None) -> Figure4Runs:
    """Figure 4: motion, error, control and k1(t) for PID and NPID tracking one sinusoid.

    Parameters
    ----------
    freq : float
        Reference frequency [rad/s] (default 1, our choice).
    amplitude : float
        Reference amplitude [rad] (default 0.2).
    m1 : float
        NPID maximum high-gain coefficient of Eqn (35) [1] (paper: 5).
    noise : bool
        Seeded Gaussian sensor noise of one ADC level (default on, see the module docstring).
    seed : int
        Noise seed.
    settings : RunSettings, optional
        The model every run starts from (default the simulator's, the Table 1 model; e.g.
        :func:`~npid_lib.experiments.calibration.calibrated_settings`).

    Returns
    -------
    Figure4Runs
    """
    kw = dict(freq=_checks.positive("freq", freq), amplitude=_checks.nonnegative("amplitude", amplitude),
              duration=DURATION_S, noise=bool(noise), seed=seed)
    if settings is not None:
        kw["settings"] = settings
    m1 = _checks.nonnegative("m1", m1)
    pid = simulate(m1=0.0, **kw)
    npid = simulate(m1=m1, **kw)
    i0 = window_start(pid.t.size, pid.ts, SETTLE_S, pid.freq)
    sources = {}
    variants = (("ideal sensors", dict(quantization=False, noise=False)),
                ("quantization", dict(noise=False)),
                ("quantization + noise", dict(noise=True)),
                ("quantization + noise, no q1 filter", dict(noise=True, q1_filter_tau=0.0)),
                ("quantization + noise + 1-sample delay", dict(noise=True, delay_samples=1)))
    base = {k: v for k, v in kw.items() if k != "noise"}
    for name, extra in variants:
        pair = []
        for m in (0.0, m1):
            r = simulate(m1=m, **base, **extra)
            pair.append(chatter_index(r.u, i0))
        sources[name] = tuple(pair)
    return Figure4Runs(pid=pid, npid=npid, freq=kw["freq"], amplitude=kw["amplitude"],
                       window_start_s=float(pid.t[i0]), summary={"pid": run_summary(pid, SETTLE_S), "npid": run_summary(npid, SETTLE_S)},
                       chatter_sources=sources, settings=dict(kw, m1=m1))
