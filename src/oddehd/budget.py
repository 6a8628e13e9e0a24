"""Memory and computing time of a job, estimated before it starts.

A mistyped size (``n_links: 100000``, ``n_traj: 1000000000000``) should be refused or
announced at once, not found out after an hour or as an allocation failure.  The
estimates are upper bounds of the right order, from the sizes of the arrays the code
allocates and from rates measured on the 2-core development machine (2026-12-17):

- a filament of ``N`` links under RFT holds about 16 matrices of ``(N + 2)**2``
  doubles at once (resistance, its Cholesky factor and inverse, the shape blocks,
  the elastic matrix; measured 72 ``N**2`` bytes at ``N`` = 320 and 640); one
  shape's elastic matrix costs about ``5e-4 + 1e-9 N**3`` seconds (0.5 ms at 80
  links, 0.25 s at 640);
- with regularized Stokeslets the point mobility of ``3 M`` unknowns (``M`` points
  on the links and the head) is held about five times (measured 4.6), and its
  Cholesky factorisation runs at about 1e10 flop/s;
- the SDE engine advances about 3e7 trajectory-steps per second per thread with
  all its estimators (``benchmarks/bench_sde.py``);
- a block-bootstrap replicate of the modulus from data takes 0.3 s on the public record
  on an idle machine and 0.9 s on a loaded one (measured 2026-12-21: 40 replicates took
  12.7 s, and 36 s, more than none); the estimate takes 1 s.  Each holds the modulus
  on ``n_nu_hat`` wavenumbers.

No heavy imports: the Snakefile uses it to check the config before any job runs.
"""

from __future__ import annotations

import os
import warnings
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from typing import Any

from .errors import BudgetError, WorkWarning

__all__ = ["Cost", "available_memory", "bootstrap_cost", "filament_cost", "simulation_cost",
           "check", "format_bytes", "format_seconds", "WARN_SECONDS"]

#: A job estimated to take longer than this gives a warning (it still runs).
WARN_SECONDS = 1800.0
_RFT_MATRICES = 16
_STOKESLET_COPIES = 5
_FLOPS = 1e10
_SDE_STEPS_PER_SECOND = 3e7
#: Seconds of one block-bootstrap replicate of the public record (272 frames, 80 links).
_SECONDS_PER_REPLICATE = 1.0


@dataclass(frozen=True)
class Cost:
    """Peak memory (bytes) and computing time (seconds) of one job.

    ``what`` names the setting that drives it (a config key or a command option).
    """

    what: str
    memory: float
    seconds: float

    def __add__(self, other: Cost) -> Cost:
        """Two steps of one job: the larger memory, the summed time."""
        return Cost(self.what, max(self.memory, other.memory), self.seconds + other.seconds)


def filament_cost(what: str, n_links: int, samples: int = 1,
                  hydrodynamics: Mapping[str, Any] | None = None, n_nu_hat: int = 0) -> Cost:
    """Cost of ``samples`` shapes' elastic matrices (or mobilities) of one filament.

    Parameters
    ----------
    what : str
    n_links : int
    samples : int
        Shapes computed (phase samples times radii, or swimming steps times four).
    hydrodynamics : mapping, optional
        ``model`` (``"rft"`` or ``"stokeslets"``), ``points_per_link``,
        ``head_radius``, ``head_points`` (as in the config's hydrodynamics section).
    n_nu_hat : int
        Wavenumbers of the modulus (its Fourier factors are ``n_nu_hat x N`` complex).
    """
    hydro = dict(hydrodynamics or {})
    n = float(n_links) + 2.0
    memory = _RFT_MATRICES * 8.0 * n * n + 48.0 * n_nu_hat * n
    seconds = 5e-4 + 1e-9 * n**3
    if hydro.get("model", "rft") == "stokeslets":
        points = float(hydro.get("points_per_link", 5)) * float(n_links)
        if float(hydro.get("head_radius", 0.0)) > 0:
            points += float(hydro.get("head_points", 200))
        unknowns = 3.0 * points
        memory += _STOKESLET_COPIES * 8.0 * unknowns**2
        seconds += unknowns**3 / 3.0 / _FLOPS
    return Cost(what, memory, seconds * max(1, int(samples)))


def simulation_cost(what: str, trajectory_steps: float, chunks: int, threads: int = 1,
                    n_r: int = 0, n_q: int = 0) -> Cost:
    """Cost of an SDE run of ``trajectory_steps`` steps in all (trajectories times
    steps each), with histograms of ``n_r`` and ``n_q x n_q`` bins in each of its
    ``chunks`` (:data:`oddehd.stochastic.chunks.N_CHUNKS`)."""
    memory = 8.0 * chunks * (float(n_r) + 3.0 * float(n_q) ** 2) + 1e6
    seconds = float(trajectory_steps) / (_SDE_STEPS_PER_SECOND * max(1, int(threads)))
    return Cost(what, memory, seconds)


def bootstrap_cost(what: str, n_bootstrap: int, n_nu_hat: int, n_draws: int = 0) -> Cost:
    """Cost of the modulus from data's covariance draws and block-bootstrap replicates
    (:func:`oddehd.analysis.modulus_from_data.modulus_from_data`): each holds a complex
    modulus of ``n_nu_hat`` wavenumbers (and the draws their constants); a replicate
    costs about :data:`_SECONDS_PER_REPLICATE` (a basis, a fit and a modulus)."""
    rows = float(n_bootstrap) + float(n_draws)
    memory = rows * (16.0 * float(n_nu_hat) + 64.0) + 1e6
    return Cost(what, memory, _SECONDS_PER_REPLICATE * float(n_bootstrap))


def available_memory() -> float:
    """Memory this process can still allocate (bytes): ``MemAvailable`` of
    ``/proc/meminfo``, else the physical memory."""
    try:
        with open("/proc/meminfo") as meminfo:
            for line in meminfo:
                if line.startswith("MemAvailable:"):
                    return float(line.split()[1]) * 1024.0
    except OSError:
        pass
    try:
        return float(os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES"))
    except (ValueError, OSError, AttributeError):
        return float("inf")


def format_bytes(n: float) -> str:
    """``n`` bytes as text (``"74.5 GiB"``)."""
    for unit in ("B", "KiB", "MiB", "GiB", "TiB", "PiB"):
        if abs(n) < 1024.0 or unit == "PiB":
            return f"{n:.3g} {unit}" if unit != "B" else f"{n:.0f} B"
        n /= 1024.0
    raise AssertionError("unreachable")


def format_seconds(t: float) -> str:
    """A duration as text (``"3.2 h"``)."""
    for unit, size in (("years", 3.15e7), ("days", 86400.0), ("h", 3600.0), ("min", 60.0)):
        if t >= size:
            return f"{t / size:.3g} {unit}"
    return f"{t:.3g} s"


def check(costs: Iterable[Cost], memory: float | None = None,
          warn_seconds: float = WARN_SECONDS) -> None:
    """Refuse the jobs that cannot fit in memory; warn about the very long ones.

    Parameters
    ----------
    costs : iterable of Cost
    memory : float, optional
        Bytes available (default :func:`available_memory`).
    warn_seconds : float

    Raises
    ------
    BudgetError
        Naming each job's setting, the memory it needs and what is available.

    Warns
    -----
    WorkWarning
        For a job estimated to take longer than ``warn_seconds``.
    """
    costs = list(costs)
    memory = available_memory() if memory is None else memory
    too_big = [c for c in costs if c.memory > memory]
    if too_big:
        raise BudgetError("; ".join(
            f"{c.what} needs about {format_bytes(c.memory)} of memory" for c in too_big)
            + f" (this machine has {format_bytes(memory)} available): make it smaller")
    for c in costs:
        if c.seconds > warn_seconds:
            warnings.warn(f"{c.what}: about {format_seconds(c.seconds)} of computing (estimated "
                          "from the rates in oddehd.budget); Ctrl-C stops it",
                          WorkWarning, stacklevel=2)
