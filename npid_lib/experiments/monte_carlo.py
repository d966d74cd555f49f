"""Monte Carlo over Table 1's uncertainty: plants drawn from its ranges, certified fractions, and the
Figure 5 / Table 2 metrics of PID and NPID on every plant, with quantiles (beyond the paper).

Plants theta = (a0, b0, tau_c) [1/s, rad/(V s), N m] are drawn with ``numpy.random.default_rng(seed)``
(a0 first, then b0, then the Coulomb torque, each a whole vector), from one of two distributions:

* ``"normal"``: each Table 1 range read as a 90 % interval of a normal, centre +- 1.645 sigma.
  Its tails leave the 90 % box: each parameter is outside its range with probability 0.1, a
  plant is outside the (a0, b0) box with probability 1 - 0.9^2 = 0.19. So the share of normal
  plants the nominal P certifies is not the box's answer (:func:`~npid_lib.theory.robust.vertex_check`),
  and a P that certifies the whole box still leaves some normal plants uncertified.
* ``"uniform"``: uniform over each range; every plant lies in the box.

Coulomb friction (only the simulations use it: friction is not part of A_L) is given without an
uncertainty in Table 1; we give it +- :data:`FRICTION_HALF_RANGE` (30 %) of Table 1's 0.015 N m,
read like the other ranges (our choice: the friction of a small geared DC servo drifts by tens
of per cent with temperature and position). A normal draw below 0 (5.5 sigma, about 4e-8) is
clipped to 0.

The simulated Monte Carlo is kept cheap: one run per plant and m1 at this project's Table 2
reference (1 rad/s, 0.2 rad: Figure 5's lowest frequency; the paper does not give Table 2's
reference, notebook 11 explains the choice), which gives both Figure 5's metric (the RMS
tracking error) and Table 2's (the residual after the reference sinusoid is removed), with the
simulator's defaults (10 s at 1 kHz, 3 s discarded, quantization on, no noise). Each plant is
:func:`~npid_lib.servo.loop.simulate_batch` over the m1 grid with the plant's ``ServoParams``
(a0, b = a0 b0, coulomb_torque).

Scale-out: :func:`simulate_plants` takes any ``concurrent.futures.Executor``. The plants are cut
into chunks of :data:`CHUNK_SIZE` (fixed, whatever the number of workers) and ``executor.map``
returns them in order, so a run on any executor is bit for bit the serial run. Inside a chunk the
compiled simulator runs on one thread (the parallelism is across plants). A process pool is best
made with :func:`process_pool` (spawned workers: numba's threads are not fork-safe). On a cluster,
``dask.distributed.Client(...).get_executor()`` is such an executor (not tested here: dask is not
in the pinned environment).

This module is numbers only; it draws nothing.
"""
from __future__ import annotations

import concurrent.futures
import multiprocessing
from dataclasses import dataclass, field

import numpy as np

from .. import _checks
from ..servo.metrics import METRIC_KEYS
from ..servo.plant import ServoParams
from ..theory import robust
from .choices import AMPLITUDE_RAD, DURATION_S, M1_VALUES, SETTLE_S, TABLE2_FREQ_RAD_S

#: Distributions of :func:`sample_plants`.
DISTRIBUTIONS = ("normal", "uniform")
#: Coulomb torque's range, our choice: +- 30 % of Table 1's 0.015 N m (read as a 90 % range).
FRICTION_HALF_RANGE = 0.3
#: Quantiles reported [1]: 5, 50 and 95 %.
QUANTILES = (0.05, 0.5, 0.95)
#: Plants per task handed to an executor (fixed, so results do not depend on the workers).
CHUNK_SIZE = 50
#: Default seed of the plant draws.
SEED = 0


@dataclass(frozen=True)
class PlantSamples:
    """Plants drawn from Table 1's ranges.

    Attributes
    ----------
    a0 : (N,) [1/s]
    b0 : (N,) [rad/(V s)]
    coulomb_torque : (N,) [N m]
    distribution : str
    seed : int
    box : UncertaintyBox
        The (a0, b0) box of the ranges.
    """

    a0: np.ndarray
    b0: np.ndarray
    coulomb_torque: np.ndarray
    distribution: str
    seed: int
    box: robust.UncertaintyBox

    def __len__(self) -> int:
        return int(self.a0.size)

    @property
    def in_box(self) -> np.ndarray:
        """True for the plants inside the (a0, b0) box."""
        return self.box.contains(self.a0, self.b0)

    def servo(self, i: int, base: ServoParams | None = None) -> ServoParams:
        """``ServoParams`` of plant i: a0, b = a0 b0 and the Coulomb torque on top of ``base``."""
        base = ServoParams() if base is None else base
        return base.replace(a0=float(self.a0[i]), b=float(self.a0[i] * self.b0[i]),
                            coulomb_torque=float(self.coulomb_torque[i]))


def sample_plants(n: int, seed: int = SEED, distribution: str = "normal",
                  box: robust.UncertaintyBox = robust.TABLE1_BOX,
                  friction_half_range: float = FRICTION_HALF_RANGE) -> PlantSamples:
    """N plants from Table 1's ranges (see the module docstring for the distributions).

    Parameters
    ----------
    n : int
        Number of plants, >= 1.
    seed : int
        Seed of ``numpy.random.default_rng``, >= 0.
    distribution : {"normal", "uniform"}
    box : UncertaintyBox
        Centres and 90 % half-widths of a0 and b0 (default Table 1's).
    friction_half_range : float
        Half-width of the Coulomb torque's range as a fraction of Table 1's 0.015 N m, in [0, 1).
    """
    n = _checks.integer("n", n, 1)
    seed = _checks.integer("seed", seed, 0)
    if distribution not in DISTRIBUTIONS:
        raise ValueError(f"distribution: expected one of {DISTRIBUTIONS}, got {distribution!r}")
    f = _checks.nonnegative("friction_half_range", friction_half_range)
    if f >= 1:
        raise ValueError(f"friction_half_range: expected a fraction below 1, got {f:g}")
    tau = ServoParams().coulomb_torque
    rng = np.random.default_rng(seed)
    centres = (box.a0, box.b0, tau)
    halves = (box.da0, box.db0, f * tau)
    if distribution == "normal":
        draws = [c + h / robust.Z90 * rng.standard_normal(n) for c, h in zip(centres, halves)]
    else:
        draws = [rng.uniform(c - h, c + h, n) for c, h in zip(centres, halves)]
    a0, b0, fc = draws
    if np.any(a0 <= 0) or np.any(b0 <= 0):
        raise ValueError("box: a normal draw gave a0 or b0 <= 0; the box's half-widths are too wide for its centre")
    return PlantSamples(a0, b0, np.maximum(fc, 0.0), distribution, seed, box)


def certified_fraction(P, samples: PlantSamples, K0=None) -> float:
    """Share of the sampled plants for which P proves Theorem 1 (Q_L(theta) positive definite)."""
    kw = {} if K0 is None else {"K0": K0}
    return float(np.mean(robust.certified(P, samples.a0, samples.b0, **kw)))


# ============================================================================ simulations
@dataclass
class MonteCarloResult:
    """Steady-state metrics of every plant for each m1, and their quantiles.

    Attributes
    ----------
    m1 : (M,) [1]
        0 is the PID.
    freq, amplitude : float
        The reference [rad/s], [rad].
    metrics : dict of (N, M) ndarray
        Per plant and m1, the keys of :data:`~npid_lib.servo.metrics.METRIC_KEYS`
        (``rms_error_rad``, ``rms_command_V``, ``max_command_V``, ``residual_rad``,
        ``high_gain_fraction``).
    quantiles : tuple of float
    """

    m1: np.ndarray
    freq: float
    amplitude: float
    metrics: dict
    quantiles: tuple = QUANTILES
    settings: dict = field(default_factory=dict)

    def quantile_table(self, key: str) -> np.ndarray:
        """(M, Q): the quantiles of metric ``key`` over the plants, per m1."""
        if key not in self.metrics and key != "reduction_db":
            raise ValueError(f"key: expected one of {sorted(self.metrics) + ['reduction_db']}, got {key!r}")
        values = self.reduction_db() if key == "reduction_db" else self.metrics[key]
        return np.quantile(values, self.quantiles, axis=0).T

    def reduction_db(self) -> np.ndarray:
        """(N, M): each plant's Figure 5 error reduction against its own PID, 20 log10(e_PID / e) [dB]."""
        e = self.metrics["rms_error_rad"]
        return 20.0 * np.log10(e[:, :1] / e)


def _run_chunk(task) -> np.ndarray:
    """Metrics (n, M, 5) of one chunk of plants (a top-level function, so a process pool can run it)."""
    import numba

    from ..servo.loop import simulate_batch

    a0, b0, fc, m1, freq, amplitude, controller = task
    out = np.empty((a0.size, len(m1), len(METRIC_KEYS)))
    threads = numba.get_num_threads()
    numba.set_num_threads(1)  # parallel across plants, not inside one plant's 4 runs
    try:
        base = ServoParams()
        for i in range(a0.size):
            servo = base.replace(a0=float(a0[i]), b=float(a0[i] * b0[i]), coulomb_torque=float(fc[i]))
            r = simulate_batch(m1=m1, freq=(freq,), amplitude=amplitude, duration=DURATION_S, settle=SETTLE_S,
                               servo=servo, **controller)
            for j, k in enumerate(METRIC_KEYS):
                out[i, :, j] = getattr(r, k)[:, 0, 0]
    finally:
        numba.set_num_threads(threads)
    return out


def simulate_plants(samples: PlantSamples, m1=M1_VALUES, freq: float = TABLE2_FREQ_RAD_S,
                    amplitude: float = AMPLITUDE_RAD, Q_k1=None,
                    executor: concurrent.futures.Executor | None = None,
                    chunk_size: int = CHUNK_SIZE) -> MonteCarloResult:
    """The Figure 5 and Table 2 metrics of every sampled plant, for each m1 (see the module docstring).

    Parameters
    ----------
    samples : PlantSamples
    m1 : sequence of float
        Maximum high-gain coefficients, the first 0 (the PID) [1] (default 0, 1, 2, 5).
    freq : float
        Reference frequency [rad/s] (default Table 2's 1 rad/s).
    amplitude : float
        Reference amplitude [rad] (0.2).
    Q_k1 : (3, 3) array_like, optional
        The controller's switching matrix (default the paper's; a robust design's
        ``design.Q_k[0]`` to run it).
    executor : concurrent.futures.Executor, optional
        Runs the chunks (default: in this process, one after the other). The result is the same.
    chunk_size : int
        Plants per task.

    Returns
    -------
    MonteCarloResult
    """
    from .figures5_7 import m1_axis

    if not isinstance(samples, PlantSamples):
        raise ValueError(f"samples: expected PlantSamples (sample_plants(...)), got {type(samples).__name__}")
    m1s = tuple(float(v) for v in m1_axis(m1))
    freq = _checks.positive("freq", freq)
    amplitude = _checks.nonnegative("amplitude", amplitude)
    chunk_size = _checks.integer("chunk_size", chunk_size, 1)
    if executor is not None and not isinstance(executor, concurrent.futures.Executor):
        raise ValueError(f"executor: expected a concurrent.futures.Executor or None, got {type(executor).__name__}")
    controller = {} if Q_k1 is None else {"Q_k1": tuple(map(tuple, _checks.square_matrix("Q_k1", Q_k1, 3).tolist()))}
    n = len(samples)
    tasks = [(samples.a0[i:i + chunk_size], samples.b0[i:i + chunk_size], samples.coulomb_torque[i:i + chunk_size],
              m1s, freq, amplitude, controller) for i in range(0, n, chunk_size)]
    if executor is None:
        parts = [_run_chunk(t) for t in tasks]
    else:
        parts = list(executor.map(_run_chunk, tasks))
    out = np.concatenate(parts, axis=0)
    metrics = {k: out[:, :, j] for j, k in enumerate(METRIC_KEYS)}
    return MonteCarloResult(np.array(m1s), freq, float(amplitude), metrics,
                            settings=dict(distribution=samples.distribution, seed=samples.seed, plants=n,
                                          duration=DURATION_S, settle=SETTLE_S))


def warm_up() -> None:
    """Compile (or load from numba's cache) the simulator in this process: run it once, briefly.

    Called before a pool starts, so that spawned workers load the cache instead of each
    compiling the loop again in a fresh clone.
    """
    from ..servo.loop import simulate_batch

    simulate_batch(m1=(0.0, 1.0), freq=(TABLE2_FREQ_RAD_S,), duration=0.1, settle=0.0)


def _single_threaded() -> None:
    """Pool initializer: one numba thread per worker (the workers share the cores)."""
    import numba

    numba.set_num_threads(1)


def process_pool(workers: int) -> concurrent.futures.ProcessPoolExecutor:
    """A ``ProcessPoolExecutor`` of ``workers`` spawned processes, each with one numba thread.

    Spawned, not forked: a fork of a process whose numba thread pool is running is not safe.
    The simulator is compiled (or loaded) here first (:func:`warm_up`), so the workers load it.
    """
    workers = _checks.integer("workers", workers, 1)
    warm_up()
    return concurrent.futures.ProcessPoolExecutor(max_workers=workers, mp_context=multiprocessing.get_context("spawn"),
                                                  initializer=_single_threaded)
