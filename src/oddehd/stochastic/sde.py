"""Stratonovich SDE engine for the noisy limit cycle, with on-the-fly estimators.

Three noise models of the (q1, q2) dynamics ``q_dot = -K_hat(q) q + noise``:

``"multiplicative"``
    noise on ke and ko (Ma et al.), integrated in ``u = ln r`` and ``theta``,
    where it is additive: ``du = -(ke + kn e^{2u}) dt + sqrt(2 D_r) dW_r``,
    ``dtheta = (ko + kno e^{2u}) dt + sqrt(2 D_theta) dW_theta``.
``"literal"``
    Eq. A02's tensor ``G = sqrt(2 D_r) r e_r e_r + sqrt(2 D_theta) r e_theta e_theta``
    (g_r = r, g_theta = 1) applied to a 2-D white noise in Cartesian coordinates,
    Stratonovich; it carries an extra radial drift (see
    :func:`oddehd.stochastic.noise.literal_tensor_radial_drift`).
``"additive"``
    ``dq = -K_hat q dt + sqrt(2 D) dW`` in Cartesian coordinates.

The scheme is the stochastic Heun (predictor-corrector) method, which converges
to the Stratonovich solution; its weak error is measured in the tests.  Each
trajectory draws from its own splitmix64 stream seeded by ``(seed, index)``
(normals by the ziggurat), and trajectories are reduced in fixed chunks, so
results do not depend on the number of threads.  Within a chunk, ``LANES``
trajectories advance in lockstep (1.5-2x the steps per second of one at a time,
whose chain of exponentials is latency-bound); the multiplicative lanes take their
radii's exponentials from a polynomial that vectorises (np.exp does not: 1.3x the
steps per second), within a few ulp of np.exp, and repeat the rare step beyond
its range with np.exp.  Estimators are accumulated per
chunk after a burn-in; their standard errors come from the spread of the chunk
means (independent trajectories).
"""

from __future__ import annotations

from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from typing import TYPE_CHECKING, Any

import numba as nb
import numpy as np
import xarray as xr

from ..stopping import check_stop, signalled
from .chunks import N_CHUNKS
from .noise_models import NOISE_MODEL_REGISTRY
from .sde_kernels import _run_chunk, _trajectory

if TYPE_CHECKING:
    from .noise import NoisyLimitCycle

__all__ = ["simulate", "trajectories"]


def _in_threads(kernel: Callable[..., None], n_tasks: int, *args: Any) -> None:
    """``kernel(task, *args, stop)`` for every task, on numba's number of threads.

    The kernels release the GIL; plain threads instead of ``parallel=True`` compile
    in half the time (a cold cache's first simulation), with the same results: every
    task writes only its own rows.  Each thread takes a contiguous block of tasks, as
    ``prange`` does (interleaved tasks would write neighbouring rows at once).

    The main thread only waits, so that a signal (Ctrl-C, SIGTERM turned into an
    exception) interrupts it at once; it then sets ``stop[0]``, which the kernels
    check every ``STOP_CHECK`` steps, waits the milliseconds they take to return and
    re-raises: an interrupted simulation ends within a second, not when it is done.
    A stop request that raises nothing (JAX loaded: :mod:`oddehd.stopping`) sets
    ``stop[0]`` itself and is raised when the kernels have returned.
    """
    blocks = np.array_split(np.arange(n_tasks), min(nb.get_num_threads(), n_tasks))
    stop = np.zeros(1, dtype=np.int64)

    def run(block: np.ndarray) -> None:
        for task in block:
            if stop[0]:
                return
            kernel(int(task), *args, stop)

    with signalled(stop), ThreadPoolExecutor(len(blocks)) as pool:
        futures = [pool.submit(run, block) for block in blocks]
        try:
            for future in futures:
                future.result()  # re-raises a kernel's exception here
        except BaseException:
            stop[0] = 1
            raise
    check_stop()  # a request whose exception was lost: the tasks left are not done


def _check_run(dt: float, n_traj: int, min_traj: int) -> None:
    if not (dt > 0 and n_traj >= min_traj):
        raise ValueError(f"need dt > 0 and n_traj >= {min_traj}, got dt={dt!r}, "
                         f"n_traj={n_traj!r}")


def _arguments(limit_cycle: NoisyLimitCycle) -> tuple[int, float, float, float, float, float,
                                                     float]:
    """The kernel's noise code and constants of a noisy limit cycle."""
    lc = limit_cycle
    return (NOISE_MODEL_REGISTRY[lc.noise].kernel_code, float(lc.ke), float(lc.ko),
            float(lc.kn), float(lc.kno), float(lc.D_r), float(lc.D_theta))


def _start_radius(limit_cycle: NoisyLimitCycle, q0: float | None) -> float:
    if q0 is not None:
        return float(q0)
    normal_form = limit_cycle.normal_form
    return normal_form.limit_cycle_radius if normal_form.has_limit_cycle else 0.5


def trajectories(limit_cycle: NoisyLimitCycle, *, n_samples: int, sample_interval: float,
                 n_traj: int = 1, steps_per_sample: int = 20, t_burn: float = 20.0,
                 seed: int = 0, q0: float | None = None) -> xr.DataArray:
    """Sampled trajectories ``q(t)`` of the noisy limit cycle (for inference tests).

    The same Heun scheme and random streams as :func:`simulate`, integrated with
    ``steps_per_sample`` steps between samples.

    Parameters
    ----------
    limit_cycle : oddehd.stochastic.noise.NoisyLimitCycle
        The normal form and its noise (rates in the inverse unit of ``sample_interval``).
    n_samples : int
        Samples per trajectory, ``sample_interval`` apart, after ``t_burn``.
    n_traj : int
        Independent trajectories (streams 0 .. n_traj - 1 of ``seed``).
    q0 : float, optional
        Initial radius on the q1 axis (default ``sqrt(|ke| / kn)``, or 0.5).

    Returns
    -------
    xarray.DataArray
        ``q`` on (``trajectory``, ``time``, ``mode``).
    """
    _check_run(sample_interval, n_traj, 1)
    dt = sample_interval / int(steps_per_sample)
    out = np.empty((int(n_traj), int(n_samples), 2))
    _in_threads(_trajectory, int(n_traj), *_arguments(limit_cycle),
                _start_radius(limit_cycle, q0), int(round(t_burn / dt)), float(dt), int(seed),
                int(steps_per_sample), out)
    return xr.DataArray(
        out, dims=("trajectory", "time", "mode"), name="q",
        coords={"time": ("time", np.arange(int(n_samples)) * float(sample_interval)),
                "mode": ("mode", [1, 2])},
        attrs={"long_name": "apparent shape coordinates", "units": "1"} | _attrs(limit_cycle)
        | {"seed": seed},
    )


def _attrs(limit_cycle: NoisyLimitCycle) -> dict[str, Any]:
    lc = limit_cycle
    return {"noise": lc.noise, "ke": lc.ke, "ko": lc.ko, "kn": lc.kn, "kno": lc.kno,
            "D_r": lc.D_r, "D_theta": lc.D_theta}


def simulate(limit_cycle: NoisyLimitCycle, *, n_traj: int = 2048, t_burn: float = 20.0,
             t_run: float = 200.0, dt: float = 1e-3, seed: int = 0, q0: float | None = None,
             sample_every: int = 10, r_max: float = 3.0, n_r: int = 60, q_max: float = 2.5,
             n_q: int = 40) -> xr.Dataset:
    """Simulate the noisy limit cycle and estimate its steady-state statistics.

    Parameters
    ----------
    limit_cycle : oddehd.stochastic.noise.NoisyLimitCycle
        The normal form and its noise model (any of
        :data:`oddehd.stochastic.noise.NOISE_MODELS`) with its strengths.
    n_traj : int
        Independent trajectories (reduced in 64 chunks).
    t_burn, t_run : float
        Discarded transient and averaging time per trajectory.
    dt : float
        Time step.
    seed : int
        Seed; the output is a deterministic function of all arguments.
    sample_every : int
        Moments, histograms and current are sampled every this many steps (the
        area and work increments at every step).
    q0 : float, optional
        Initial radius on the q1 axis (default ``sqrt(|ke| / kn)``, or 0.5).
    r_max, n_r, q_max, n_q :
        Histogram ranges and bin counts for r and for (q1, q2).

    Returns
    -------
    xarray.Dataset
        Scalars ``r2, r4, J`` (time-averaged ``(q1 dq2 - q2 dq1) / 2``),
        ``J_from_r`` (``<(ko r^2 + kno r^4) / 2>``), ``f_theta2``,
        ``r2_f_theta2``, ``work_rate`` (Stratonovich power of the elastic
        force), each with ``<name>_stderr``; ``radial_density`` (per dr) on
        ``r``, ``areal_density`` and current ``j1, j2`` on (``q1``, ``q2``).
    """
    _check_run(dt, n_traj, N_CHUNKS)
    n_burn, n_steps = int(round(t_burn / dt)), int(round(t_run / dt))
    inc = np.zeros((N_CHUNKS, 2))  # area and work increments, every step
    mom = np.zeros((N_CHUNKS, 5))  # r2, r4, J_from_r, f_theta2, r2_f_theta2, sampled
    n_samples = np.zeros(N_CHUNKS)
    hist_r = np.zeros((N_CHUNKS, int(n_r)))
    hist_q, cur1, cur2 = (np.zeros((N_CHUNKS, int(n_q), int(n_q))) for _ in range(3))
    _in_threads(_run_chunk, N_CHUNKS, *_arguments(limit_cycle), _start_radius(limit_cycle, q0),
                int(n_traj), n_burn, n_steps, float(dt), int(seed), int(sample_every),
                float(r_max), float(q_max), inc, mom, n_samples, hist_r, hist_q, cur1, cur2)
    n_traj_chunk = np.bincount(np.arange(n_traj) % N_CHUNKS, minlength=N_CHUNKS)
    chunk_values = np.column_stack([
        mom / n_samples[:, None],
        inc / (n_traj_chunk * n_steps * dt)[:, None],  # increments -> rates
    ])
    names = ("r2", "r4", "J_from_r", "f_theta2", "r2_f_theta2", "J", "work_rate")
    weights = n_traj_chunk / n_traj
    data: dict[str, Any] = {}
    for k, name in enumerate(names):
        mean = float(weights @ chunk_values[:, k])
        err = float(np.std(chunk_values[:, k], ddof=1) / np.sqrt(N_CHUNKS))
        data[name] = ((), mean, {"long_name": name, "units": "1"})
        data[f"{name}_stderr"] = ((), err, {"long_name": f"standard error of {name}",
                                            "units": "1"})
    total = n_samples.sum()
    dr_bin, dq_bin = r_max / n_r, 2 * q_max / n_q
    r_centres = (np.arange(n_r) + 0.5) * dr_bin
    q_centres = -q_max + (np.arange(n_q) + 0.5) * dq_bin
    area_norm = total * dq_bin**2
    data |= {
        "radial_density": ("r", hist_r.sum(0) / (total * dr_bin),
                           {"long_name": "steady density of r (per dr), simulated", "units": "1"}),
        "areal_density": (("q1", "q2"), hist_q.sum(0) / area_norm,
                          {"long_name": "steady density per dq1 dq2, simulated", "units": "1"}),
        "j1": (("q1", "q2"), cur1.sum(0) / (area_norm * dt),
               {"long_name": "probability current, q1 component, simulated", "units": "1"}),
        "j2": (("q1", "q2"), cur2.sum(0) / (area_norm * dt),
               {"long_name": "probability current, q2 component, simulated", "units": "1"}),
    }
    coords = {
        "r": ("r", r_centres, {"long_name": "radius (bin centre)", "units": "1"}),
        "q1": ("q1", q_centres, {"long_name": "apparent coordinate q1 (bin centre)", "units": "1"}),
        "q2": ("q2", q_centres, {"long_name": "apparent coordinate q2 (bin centre)", "units": "1"}),
    }
    attrs = _attrs(limit_cycle) | dict(n_traj=n_traj, t_burn=t_burn, t_run=t_run, dt=dt,
                                       seed=seed, sample_every=sample_every)
    return xr.Dataset(data, coords=coords, attrs=attrs)
