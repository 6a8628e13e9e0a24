"""The adapter to StochasticForceInference (SFI; Frishman & Ronceray 2020, Amiri et al.
2024; JAX, the ``inference`` extra): its import at the first fit, the bases of the
normal form, of a general cubic drift and of each noise model's diffusion, SFI's
inference object on a trajectory (NaN rows, the joins between a resample's blocks,
masked), its drift and diffusion fits, and whatever SFI or JAX raises as one
:class:`oddehd.errors.InferenceError` naming the step.  The physics of the fit is in
:mod:`oddehd.stochastic.inference`.
"""

from __future__ import annotations

import contextlib
from collections.abc import Callable, Iterator
from typing import Any, ParamSpec, TypeVar
import functools
import os
import warnings
from pathlib import Path

import numpy as np
import numpy.typing as npt

from ..errors import InferenceError, InferenceWarning
from ..stopping import check_stop
from . import _sfi_programs
from .measurement_noise import increments
from .noise_models import ESTIMATOR_REGISTRY

_P = ParamSpec("_P")
_R = TypeVar("_R")

__all__ = ["NORMAL_FORM_TERMS", "COMPLEMENT_TERMS", "PARAMETRIC_MAX_OUTER", "N_SUBSTEPS",
           "ROOT_TOL", "REFIT_TOL", "ROOT_MAX_STEPS", "REFIT_MAX_OUTER", "prefer_cpu", "import_sfi",
           "sfi_bases", "sfi_step", "collection", "entropy_production_sfi", "diffusion_fit",
           "sandwich_covariance", "quasi_score", "quasi_score_root", "drift_fit",
           "drift_refit", "reusing_programs"]


#: Labels of the terms of the general cubic drift (normal form first).
NORMAL_FORM_TERMS = ("q", "Jq", "r2 q", "r2 Jq")
COMPLEMENT_TERMS = ("1 ey", "1 ex", "x ey", "y ey", "x2 ex", "xy ex", "y2 ex", "x2 ey",
                    "xy ey", "y2 ey", "xy2 ex", "y3 ex", "x3 ey", "x2y ey", "xy2 ey", "y3 ey")

#: Outer iterations allowed to SFI's parametric (Gauss-Newton) solve, which stops when
#: it has converged.  SFI's default, 5, stopped it short at 9 frames a beat (the public
#: cell's sampling): it converged in 7 there (docs/odd_modulus_from_data.md).
PARAMETRIC_MAX_OUTER = 40
#: RK4 substeps of the parametric estimator's flow step per sampling interval.
N_SUBSTEPS = 2
#: The parametric estimate is the root of SFI's estimating equation at its (D, Lambda):
#: undamped Gauss-Newton steps stop when the distance left to it, in standard errors
#: (the Gram's metric), is below this (rounding ends near 1e-14) ...
ROOT_TOL = 1e-8
#: ... a bootstrap refit's below this: far inside the spread of a 95 % quantile from
#: 40 replicates (tenths of a standard error).  The steps shrink by 0.05-0.93 each on
#: the public cell's records: to ROOT_TOL in at most 30 steps, the head-fixed records'
#: refits took 13.6 Grams each and 4 of 40 ran out of steps approaching a root; to
#: this in at most ROOT_MAX_STEPS, 7.8-8.3 Grams and 1 of 40 ...
REFIT_TOL = 1e-3
#: ... or give up after this many steps (at a rate of 0.93 a step, a refit 1.7 standard
#: errors from its root needs about 100).
ROOT_MAX_STEPS = 100
#: Outer iterations of a refit with SFI's measurement-noise instrument, started from
#: the full fit's solution (its asymmetric estimating equation is left to SFI's damped
#: solve): two steps put the public cell's bootstrap intervals within 0.1 % of 40
#: (measured without the instrument, before the refits went to the root).
REFIT_MAX_OUTER = 2


def prefer_cpu() -> None:
    """Ask JAX for the CPU unless ``$JAX_PLATFORMS`` says otherwise: a fit of two
    coordinates gains nothing from an accelerator, and probing for one costs seconds.
    Call it before the first fit (JAX reads the variable when it starts); the command
    and the workflow's fitting scripts do."""
    os.environ.setdefault("JAX_PLATFORMS", "cpu")


def import_sfi() -> Any:
    """Import SFI (the ``inference`` extra) with double precision and JAX's persistent
    compilation cache (most of a small fit's time is XLA compilation; $ODDEHD_JAX_CACHE,
    default ~/.cache/oddehd/jax, empty to turn it off), at the first fit, not on import.
    The platform is JAX's choice ($JAX_PLATFORMS: :func:`prefer_cpu`)."""
    try:
        import jax
        import SFI
    except ImportError as err:
        raise InferenceError(f"the noise fit needs StochasticForceInference and JAX ({err}): "
                             "pip install 'oddehd[inference]'") from None
    jax.config.update("jax_enable_x64", True)
    cache = os.environ.get("ODDEHD_JAX_CACHE",
                           str(Path(os.environ.get("XDG_CACHE_HOME", Path.home() / ".cache"))
                               / "oddehd" / "jax"))
    if cache:
        jax.config.update("jax_compilation_cache_dir", cache)
        jax.config.update("jax_persistent_cache_min_compile_time_secs", 0.0)
    return SFI


@functools.cache
def sfi_bases() -> tuple[Any, Any, dict[str, Any]]:
    """SFI bases: the normal form's four fields, the general cubic drift (normal form
    first, then a complement spanning the other cubic fields), and the diffusion
    tensors of each noise model.  Built once per process: SFI's traced programs hang
    on the basis objects, so later fits reuse them (a second linear fit takes 0.4 s
    instead of 1.0 s; the results are identical), and each hands out one PSF, whose
    parametric programs later fits share (:mod:`._sfi_programs`)."""
    import jax.numpy as jnp

    from SFI.bases import identity_matrix_basis, ones_basis, unit_axes, x_components
    from SFI.statefunc import make_basis

    x, y = x_components(2)
    ex, ey = unit_axes(2)
    r2 = x * x + y * y
    q, jq = x * ex + y * ey, x * ey - y * ex
    normal_form = q & jq & (r2 * q) & (r2 * jq)
    one = ones_basis(2)
    complement = [one * ey, one * ex, x * ey, y * ey,
                  x * x * ex, x * y * ex, y * y * ex, x * x * ey, x * y * ey, y * y * ey,
                  x * y * y * ex, y * y * y * ex, x * x * x * ey, x * x * y * ey,
                  x * y * y * ey, y * y * y * ey]
    cubic = normal_form
    for term in complement:
        cubic = cubic & term

    def multiplicative(X: Any) -> Any:
        jx = jnp.stack([-X[1], X[0]])
        return jnp.stack([jnp.outer(X, X), jnp.outer(jx, jx)], axis=-1)

    diffusion = {"additive": identity_matrix_basis(2),
                 "multiplicative": make_basis(multiplicative, dim=2, rank=2, n_features=2)}
    shared = _sfi_programs.shared_basis
    return (shared(normal_form), shared(cubic),
            {name: shared(basis) for name, basis in diffusion.items()})


@contextlib.contextmanager
def sfi_step(name: str) -> Iterator[None]:
    """Whatever SFI or JAX raises inside becomes an :class:`InferenceError` naming the
    step: the cause is the trajectory (or a limit of SFI's), not our code.  A safe point
    of a stop request before and after (:func:`oddehd.stopping.check_stop`: JAX can
    swallow the signal's exception)."""
    check_stop()
    try:
        yield
        check_stop()
    except Exception as err:
        raise InferenceError(f"{name} failed ({type(err).__name__}: "
                             f"{' '.join(str(err).split())})") from err


def collection(x: np.ndarray, dt: float) -> Any:
    """SFI's inference object on ``x``; NaN rows (joins between blocks) are masked."""
    SFI = import_sfi()
    valid = np.all(np.isfinite(x), axis=1)
    if valid.all():
        data = SFI.TrajectoryCollection.from_arrays(X=x, dt=dt)
    else:
        data = SFI.TrajectoryCollection.from_arrays(X=np.where(valid[:, None], x, 0.0), dt=dt,
                                                    mask=valid)
    return SFI.OverdampedLangevinInference(data)


def entropy_production_sfi(inf: Any) -> dict[str, float]:
    """SFI's entropy production of a linear fit, or NaN with an :class:`InferenceWarning`
    where SFI cannot form it (its error bar is the square root of ``2 DeltaS + (2
    N_b)^2``, complex when an ill-conditioned Gram matrix makes ``DeltaS`` very negative:
    seen with strong tracking noise)."""
    try:
        return inf.compute_entropy_production()
    except (TypeError, ValueError, ArithmeticError) as err:
        warnings.warn("SFI's entropy production cannot be formed from this trajectory "
                      f"({type(err).__name__}: {' '.join(str(err).split())}); "
                      "entropy_production_sfi is NaN", InferenceWarning, stacklevel=2)
        return {"Sdot_debiased": np.nan, "Sdot_error": np.nan}


def diffusion_fit(inf: Any, basis: Any, linear: bool,
                  robust: bool = False) -> tuple[np.ndarray, np.ndarray]:
    """Noise strengths and their variances of one diffusion fit on ``inf`` (with the
    WeakNoise stencil, whose measurement-noise bias is known, when ``robust``)."""
    if linear:
        inf.infer_diffusion_linear(basis, **({"M_mode": "WeakNoise"} if robust else {}))
    else:
        inf.infer_diffusion(basis, n_substeps=2)
    inf.compute_diffusion_error()
    d = np.asarray(inf.diffusion_coefficients, dtype=float)
    cov = inf.diffusion_inferred.param_cov
    var = np.full(d.shape, np.nan) if cov is None else np.diag(np.asarray(cov, dtype=float))
    return d, var


def sandwich_covariance(force: Any, diffusion: Any, fields: Any, x: np.ndarray,
                        dt: float) -> np.ndarray:
    """Covariance of linear drift coefficients under state-dependent noise.

    SFI's ``G^-1`` assumes the constant mean diffusion; the moments
    ``M = sum dx . A^-1 b`` (``A = 2 D_mean``) have the variance
    ``H = sum dt b^T A^-1 (2 D(q)) A^-1 b``, so ``Cov = G^-1 H G^-T``
    (equal to ``G^-1`` for constant noise; the shifted Gram of the noise-robust
    estimator is not symmetric).
    """
    start, _ = increments(x)  # Ito: start points of the increments used
    b = np.asarray(fields(start), dtype=float)  # (time, d, term)
    d = np.asarray(diffusion.diffusion_inferred(start), dtype=float)
    a_inv = np.asarray(force.A_inv, dtype=float)
    h = 2 * dt * np.einsum("tma,mn,tnp,pq,tqb->ab", b, a_inv, d, a_inv, b, optimize=True)
    g_inv = np.linalg.inv(np.asarray(force.force_G, dtype=float))
    return g_inv @ h @ g_inv.T


def quasi_score_root(x: np.ndarray, dt: float, basis: Any, theta: npt.ArrayLike, D: npt.ArrayLike,
                     Lambda: npt.ArrayLike, tol: float = ROOT_TOL) -> np.ndarray | None:
    """The root near ``theta`` of the estimating equation of SFI's parametric drift
    estimator on ``x`` (without its measurement-noise instrument), its noise (``D``,
    ``Lambda``) held fixed, or None if undamped Gauss-Newton steps do not reach it.

    SFI's estimator is the root of the quasi-score ``f = psi^T P r`` (its Gram ``G``
    the Gauss-Newton Hessian), not the minimum of its banded likelihood, whose
    covariance also moves with the drift.  Its solve judges a step by that likelihood,
    and where the two disagree it rejects every step and stops short of the root: on
    the public cell's records by up to 0.8 standard errors, a bootstrap refit anywhere
    on the way (docs/odd_modulus_from_data.md).  Here each step is ``-G^-1 f`` (``G``
    symmetrised, as SFI's solve does; the steps shrink geometrically, Gauss-Newton on a
    quasi-score converging linearly) until the distance left, estimated from the last
    two steps' lengths ``l`` and their ratio ``rho`` as ``l rho / (1 - rho)``, is below
    ``tol`` standard errors (:data:`ROOT_TOL`; :data:`REFIT_TOL` for a bootstrap
    refit), at most :data:`ROOT_MAX_STEPS` steps: one Gram of SFI's exact
    banded core each (SFI 2.0's ``parametric_core``, the pinned version; its programs
    shared as :func:`reusing_programs` says).
    """
    score = quasi_score(x, dt, basis, D, Lambda)
    theta = np.asarray(theta, dtype=float)
    previous = None
    for _ in range(ROOT_MAX_STEPS):
        g, f = score(theta)
        try:
            step = -np.linalg.solve(g, f)
        except np.linalg.LinAlgError:
            return None
        if not np.all(np.isfinite(step)):
            return None
        theta = theta + step
        length = float(np.sqrt(max(step @ g @ step, 0.0)))
        if length == 0.0:
            return theta
        if previous is not None and length < previous:
            rate = length / previous  # linear convergence: length * rate / (1 - rate) to go
            if length * rate / (1.0 - rate) < tol:
                return theta
        previous = length
    return None


def quasi_score(x: np.ndarray, dt: float, basis: Any, D: npt.ArrayLike, Lambda: npt.ArrayLike
                ) -> Callable[[np.ndarray], tuple[np.ndarray, np.ndarray]]:
    """``theta -> (G, f)``: the symmetrised Gram and the quasi-score of SFI's parametric
    drift estimator (no instrument) on ``x`` at drift coefficients ``theta``, its noise
    held fixed, from SFI's exact banded core (``parametric_core``, as its solve builds
    it)."""
    from SFI.inference.parametric_core.gram import unpack_gram
    from SFI.inference.parametric_core.solve import _collection_dt_info, _exact_build_runs

    data = collection(x, dt)
    runs = _exact_build_runs(data.data, basis.to_psf(), dynamics="od", integrator="rk4",
                             chunk_target_bytes=data._chunk_target_bytes,
                             uniform=_collection_dt_info(data.data)[1])
    gram = runs(N_SUBSTEPS, 0.0)[2]
    noise = (np.asarray(D, dtype=float), np.asarray(Lambda, dtype=float))

    def at(theta: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        g, f, _, _ = unpack_gram(gram((np.asarray(theta, dtype=float), *noise)), np.size(theta))
        g = np.asarray(g, dtype=float)
        return (g + g.T) / 2, np.asarray(f, dtype=float)

    return at


def _at_root(inf: Any, x: np.ndarray, dt: float, basis: Any) -> Any | None:
    """SFI's inference object with ``inf``'s parametric drift moved from SFI's solve to
    its estimating equation's root (:func:`quasi_score_root`), its Gram and covariance
    there, or None where the root is not reached."""
    D, lam = np.asarray(inf.diffusion_average), np.asarray(inf.Lambda)
    theta = quasi_score_root(x, dt, basis, inf.force_coefficients, D, lam)
    if theta is None:
        return None
    # No outer iteration: SFI fills its results at the given drift and noise (on a new
    # object: SFI infers a force once per object).
    root = collection(x, dt)
    root.infer_force(basis, theta, eiv=False, n_substeps=N_SUBSTEPS, D=D, Lambda=lam,
                     max_outer=0)
    return root


def drift_fit(x: np.ndarray, dt: float, estimator: str, basis: Any, corrected: bool = False,
              robust: bool = False) -> Any:
    """SFI's inference object after its drift fit on ``basis`` with ``estimator``:
    the noise-robust variants when ``robust``; with a known measurement noise
    (``corrected``) the linear family normalises by the WeakNoise diffusion.  The
    parametric drift is at its estimating equation's root (:func:`quasi_score_root`;
    SFI's solve, with an :class:`InferenceWarning`, where that is not reached), with
    the instrument where SFI's solve leaves it (Newton steps on the instrument's
    asymmetric equation diverged from there on the refit test's trajectory)."""
    inf = collection(x, dt)
    if ESTIMATOR_REGISTRY[estimator].linear:
        inf.compute_diffusion_constant(**({"method": "WeakNoise"} if corrected else {}))
        inf.infer_force_linear(basis, preset="robust" if robust else
                               ("clean" if corrected else "auto"))
        return inf
    # Clean (model-generated or smoothed) data at coarse sampling: no
    # measurement-noise instrument (SFI's advice), two RK4 substeps.
    inf.infer_force(basis, eiv=bool(robust), n_substeps=N_SUBSTEPS,
                    max_outer=PARAMETRIC_MAX_OUTER)
    if robust:
        return inf
    root = _at_root(inf, x, dt, basis)
    if root is None:
        warnings.warn("Gauss-Newton steps from SFI's parametric drift solve do not reach "
                      f"the root of its estimating equation in {ROOT_MAX_STEPS} steps on this "
                      "trajectory: the drift is SFI's solve, which may stop short of it",
                      InferenceWarning, stacklevel=3)
        return inf
    return root


def drift_refit(x: np.ndarray, dt: float, basis: Any, D: npt.ArrayLike, Lambda: npt.ArrayLike,
                robust: bool, start: npt.ArrayLike | None = None) -> np.ndarray:
    """SFI's parametric drift coefficients on ``x`` with its noise (``D``, ``Lambda``)
    fixed, as :func:`drift_fit` makes them: the root of the estimating equation reached
    from ``start`` (a bootstrap refit from the full fit's coefficients: 8 Gram
    evaluations on average, no likelihood search) or, without one, from SFI's solve from
    zero, to :data:`REFIT_TOL`; NaN where it is not reached (1 of the 40 refits of the
    public cell's head-fixed records).  With the instrument (``robust``), SFI's solve
    from ``start`` (:data:`REFIT_MAX_OUTER` steps), or from zero to convergence."""
    D, Lambda = np.asarray(D, dtype=float), np.asarray(Lambda, dtype=float)
    if start is not None and not robust:
        theta = quasi_score_root(x, dt, basis, start, D, Lambda, REFIT_TOL)
        return np.full(np.size(start), np.nan) if theta is None else theta
    inf = collection(x, dt)
    theta0, steps = ((None, PARAMETRIC_MAX_OUTER) if start is None else
                     (np.asarray(start, dtype=float), REFIT_MAX_OUTER))
    inf.infer_force(basis, theta0, eiv=bool(robust), n_substeps=N_SUBSTEPS, D=D, Lambda=Lambda,
                    max_outer=steps)
    if robust:
        return np.asarray(inf.force_coefficients, dtype=float)
    theta = quasi_score_root(x, dt, basis, inf.force_coefficients, D, Lambda, REFIT_TOL)
    return np.full(np.size(inf.force_coefficients), np.nan) if theta is None else theta


def reusing_programs(fit: Callable[_P, _R]) -> Callable[_P, _R]:
    """``fit`` with SFI's compiled parametric programs shared between its fits and
    those of earlier calls (:mod:`oddehd.stochastic._sfi_programs`)."""
    @functools.wraps(fit)
    def wrapper(*args: _P.args, **kwargs: _P.kwargs) -> _R:
        with _sfi_programs.shared():
            return fit(*args, **kwargs)
    return wrapper
