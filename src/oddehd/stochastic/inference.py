"""The stochastic normal form inferred from a trajectory q(t) (StochasticForceInference).

The paper's noisy limit cycle (Appendix A), in the (q1, q2) plane, Stratonovich::

    dq = [-(ke + kn r^2) q + (ko + kno r^2) J q] dt + noise,   J q = (-q2, q1),

(``q_dot = -K_hat(q) q`` with ``epsilon_12 = +1``: the phase turns
counter-clockwise for ``ko > 0``), with one of two noise models:

``"additive"``
    ``sqrt(2 D) dW`` (Appendix B);
``"multiplicative"``
    noise on the parameters, ``ke -> ke + sqrt(2 D_r) zeta_r``,
    ``ko -> ko + sqrt(2 D_theta) zeta_theta`` (the parametric reading of Eq. A02a
    adopted in docs/errata.md).

StochasticForceInference (SFI; Frishman & Ronceray 2020, Amiri et al. 2024)
infers the *Ito* drift ``F(q)`` and the diffusion tensor ``D(q) = G G^T / 2``.
For both models ``F`` lies in the span of the four rotation-invariant fields
``q, J q, r^2 q, r^2 J q`` (SFI's custom basis), with coefficients
``(c1, c2, c3, c4)``, and ``D(q)`` is linear in the noise strengths:

- additive: ``F`` is the Stratonovich drift (constant noise), ``D = D I``;
- multiplicative: ``G = [-sqrt(2 D_r) q, sqrt(2 D_theta) J q]``, whose Ito
  correction ``(1/2) sum_k (dG_k) G_k = (D_r - D_theta) q`` shifts the linear
  even term, and ``D(q) = D_r q q^T + D_theta (J q)(J q)^T``.

Hence ``ke = -c1 + (D_r - D_theta)`` (multiplicative; ``-c1`` additive),
``ko = c2``, ``kn = -c3``, ``kno = c4``.  Both of SFI's estimator families are
used: the linear (closed-form) estimators, exact for fine sampling, and the
parametric one (an RK4 flow step per sampling interval), for coarse sampling.
A general cubic drift (20 terms, the four normal-form fields among them) is
sparsified with SFI's PASTIS criterion to ask whether the data support terms
beyond the normal form.  The rest of the project sees xarray in and out.

Measurement noise (tracking errors) is corrected for as
:mod:`oddehd.stochastic.measurement_noise` describes; SFI itself is reached through
:mod:`oddehd.stochastic.sfi`.
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence
from typing import Any

import numpy as np
import numpy.typing as npt
import xarray as xr

from ..errors import InferenceWarning
from .measurement_noise import (MAX_LINEAR_RATIO, MEASUREMENT_NOISE_RTOL, increments,
                                measurement_bias, noise_robust, recommended_estimator)
from .noise_models import ESTIMATOR_REGISTRY, NOISE_MODEL_REGISTRY
from .sfi import (COMPLEMENT_TERMS, NORMAL_FORM_TERMS, collection, diffusion_fit, drift_fit,
                  drift_refit, entropy_production_sfi, import_sfi, reusing_programs,
                  sandwich_covariance, sfi_bases, sfi_step)
from .fit_result import NormalFormFit
from .fit_statistics import ELASTIC, areal_velocity, closed_forms
from .trajectory import check_trajectory

__all__ = ["FITTED_NOISE_MODELS", "ESTIMATORS", "ELASTIC", "fit_normal_form", "fit_constants"]


#: The noise models a fit can infer (the literal A02 tensor is simulated only).
FITTED_NOISE_MODELS = tuple(sorted(name for name, model in NOISE_MODEL_REGISTRY.items()
                                   if model.fitted))
ESTIMATORS = tuple(ESTIMATOR_REGISTRY)


def _elastic_from_drift(c: np.ndarray, cov_c: np.ndarray, noise: str, diff: np.ndarray,
                        diff_var: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(values, covariance) of ke, ko, kn, kno from the Ito drift coefficients."""
    signs = np.array([-1.0, 1.0, -1.0, 1.0])
    values = signs * c
    cov = cov_c * np.outer(signs, signs)
    ito_shift = NOISE_MODEL_REGISTRY[noise].ito_shift
    if ito_shift is not None:  # to the Stratonovich ke
        shift, variance = ito_shift(diff, diff_var)
        values[0] += shift
        cov[0, 0] += variance
    return values, cov


def _fit(x: np.ndarray, dt: float, estimator: str, noise: Sequence[str], bases: Any,
         measurement_noise: np.ndarray | None = None
         ) -> tuple[np.ndarray, dict[str, Any], dict[str, float] | None, bool,
                    np.ndarray | None]:
    """One SFI fit of the normal-form drift, and of the diffusion of each noise model.

    Returns the drift coefficients, ``{noise model: (drift covariance, strengths,
    variances)}``, for the linear estimator SFI's entropy production (else None),
    whether the noise-robust drift estimators were used, and the parametric drift
    solve's own (D, Lambda) (SFI's profile; None for the linear family).
    """
    normal_form, _, diffusion = bases
    corrected = measurement_noise is not None
    robust, ratio = noise_robust(x, dt, measurement_noise)
    linear = ESTIMATOR_REGISTRY[estimator].linear
    if linear and ratio > MAX_LINEAR_RATIO:
        warnings.warn(f"the measurement noise is {ratio:.3g} times the process noise per step: "
                      "the linear estimator's drift is not reliable there (use the "
                      "parametric estimator)", InferenceWarning, stacklevel=2)
    fits, entropy = {}, None
    with sfi_step(f"SFI's {estimator} drift fit"):
        inf = drift_fit(x, dt, estimator, normal_form, corrected, robust)
        if not linear:
            inf.compute_force_error()
            cov = np.asarray(inf.force_coefficients_covariance, dtype=float)
        c = np.asarray(inf.force_coefficients, dtype=float)
        drift_noise = None if linear else np.stack(
            [np.asarray(inf.diffusion_average, dtype=float), np.asarray(inf.Lambda, dtype=float)])
        # The instrument's own noise profile is not the residuals' (it underestimates
        # Lambda): the parametric strengths come from the plain fit's residuals, whose
        # bias Lambda / dt is known.
        residuals = drift_fit(x, dt, estimator, normal_form) if robust and not linear else inf
    if linear:
        with sfi_step("SFI's entropy production"):
            entropy = entropy_production_sfi(inf)
    for k, each in enumerate(noise):
        with sfi_step(f"SFI's {estimator} diffusion fit ({each} noise)"):
            if linear:  # SFI fits diffusion once per object
                fit = inf if k == 0 else collection(x, dt)
                if k:
                    fit.compute_diffusion_constant(**({"method": "WeakNoise"} if corrected
                                                      else {}))
                d, var = diffusion_fit(fit, diffusion[each], linear=True, robust=corrected)
                drift_cov = sandwich_covariance(inf, fit, normal_form, x, dt)
            else:  # each refit replaces the previous diffusion
                d, var = diffusion_fit(residuals, diffusion[each], linear=False)
                drift_cov = cov
        if corrected:
            scale = ESTIMATOR_REGISTRY[estimator].diffusion_bias / dt
            shift = measurement_bias(each, x, scale * np.asarray(measurement_noise, float))
            d = d - shift
            var = var + (MEASUREMENT_NOISE_RTOL * shift) ** 2  # Lambda is an estimate
            if not np.all(d > 0):
                ratio = noise_robust(x, dt, measurement_noise)[1]
                warnings.warn(f"the measurement noise (ratio {ratio:.3g} "
                              f"to the process noise per step) leaves no positive {each} noise "
                              f"strength ({estimator} estimator): its strengths are NaN",
                              InferenceWarning, stacklevel=2)
                d = np.full_like(d, np.nan)
        fits[each] = (drift_cov, d, var)
    return c, fits, entropy, robust, drift_noise


def _select_cubic(x: np.ndarray, dt: float, estimator: str, bases: Any,
                  measurement_noise: np.ndarray | None = None, p: float = 0.05,
                  max_k: int = 10) -> np.ndarray:
    """Terms of the general cubic drift that PASTIS keeps (a boolean per term); the
    beam search stops at ``max_k`` terms (2.5 times the normal form's four)."""
    _, cubic, _ = bases
    robust, _ = noise_robust(x, dt, measurement_noise)
    with sfi_step("SFI's PASTIS selection among cubic drifts"):
        inf = drift_fit(x, dt, estimator, cubic, measurement_noise is not None, robust)
        inf.sparsify_force(criterion="PASTIS", p=p, max_k=max_k)
    kept = np.zeros(len(NORMAL_FORM_TERMS) + len(COMPLEMENT_TERMS), dtype=bool)
    kept[np.asarray(inf.force_support, dtype=int)] = True
    return kept


def _estimates(x: np.ndarray, dt: float, noise: Sequence[str], estimator: Sequence[str],
               bases: Any, measurement_noise: np.ndarray | None = None) -> dict[str, Any]:
    """Every fit of one trajectory, as the fields of :class:`NormalFormFit` they fill:
    the elastic constants, the closed forms at them and the noise strengths on (noise,
    estimator), with standard errors, SFI's entropy production (from the linear fit),
    the elastic constants' covariance matrices (noise, estimator, 4, 4), whether each
    estimator used its noise-robust variant and the (D, Lambda) and SFI's coefficients of
    each parametric drift solve (estimator, 2, 2, 2; estimator, 4)."""
    shape = (len(noise), len(estimator))
    covariance = np.full(shape + (len(ELASTIC),) * 2, np.nan)
    robust = np.zeros(len(estimator), dtype=bool)
    elastic = {k: np.full(shape, np.nan) for k in ELASTIC}
    elastic_err = {k: np.full(shape, np.nan) for k in ELASTIC}
    forms = {k: np.full(shape, np.nan) for k in ("entropy_production_normal_form",
                                                  "J_normal_form")}
    forms_err = {k: np.full(shape, np.nan) for k in forms}
    strengths: dict[str, tuple[np.ndarray, np.ndarray]] = {}
    entropy = None
    drift_noise = np.full((len(estimator), 2, 2, 2), np.nan)
    drift_coefficients = np.full((len(estimator), len(NORMAL_FORM_TERMS)), np.nan)
    for j, est in enumerate(estimator):
        c, fits, ep, robust[j], solved = _fit(x, dt, est, noise, bases, measurement_noise)
        if solved is not None:
            drift_noise[j] = solved
            drift_coefficients[j] = np.ravel(c)
        if ep is not None:
            entropy = ep
        for i, each in enumerate(noise):
            cov_c, d, d_var = fits[each]
            values, cov = _elastic_from_drift(c, cov_c, each, d, d_var)
            if np.any(np.diag(cov) < 0):  # the shifted Gram is not symmetric: rarely
                warnings.warn(f"SFI's {est} drift covariance ({each} noise) has a negative "
                              "variance on this trajectory: its standard errors are NaN",
                              InferenceWarning, stacklevel=2)
                cov = np.full_like(cov, np.nan)
            covariance[i, j] = cov
            for k, name in enumerate(ELASTIC):
                elastic[name][i, j], elastic_err[name][i, j] = values[k], np.sqrt(cov[k, k])
            for k, (value, err) in enumerate(zip(*closed_forms(values, cov, each, d, d_var))):
                name = list(forms)[k]
                forms[name][i, j], forms_err[name][i, j] = value, err
            for k, name in enumerate(NOISE_MODEL_REGISTRY[each].strengths):
                strengths.setdefault(name, (np.full(len(estimator), np.nan),
                                            np.full(len(estimator), np.nan)))
                strengths[name][0][j], strengths[name][1][j] = d[k], np.sqrt(d_var[k])
    return {"elastic": elastic, "elastic_stderr": elastic_err, "closed_forms": forms,
            "closed_forms_stderr": forms_err, "strengths": strengths, "entropy_sfi": entropy,
            "elastic_cov": covariance, "noise_robust_drift": robust,
            "drift_noise": drift_noise, "drift_coefficients": drift_coefficients}


@reusing_programs
def fit_normal_form(q: xr.DataArray, noise: str | Sequence[str] = FITTED_NOISE_MODELS,
                    estimator: str | Sequence[str] = ESTIMATORS, select_model: bool = True,
                    measurement_noise: npt.ArrayLike | None = None) -> NormalFormFit:
    """Fit the stochastic normal form to a trajectory in the (q1, q2) plane.

    Parameters
    ----------
    q : xarray.DataArray
        Apparent coordinates on (``time``, ``mode``), uniformly sampled; the first
        two modes are used.  Rates come out in the inverse unit of ``time``.
    noise : str or sequence of {"additive", "multiplicative"}
        Noise models to fit.
    estimator : str or sequence of {"linear", "parametric"}
        SFI estimator families.
    select_model : bool
        Also sparsify a general cubic drift with PASTIS (recommended estimator).
    measurement_noise : array_like, shape (2, 2), optional
        Covariance ``Lambda`` of white measurement noise on (q1, q2) (from
        :func:`oddehd.data.tracking.measurement_noise`); the fit is corrected for it
        (module docstring).  None: the trajectory is taken as exact.

    Returns
    -------
    NormalFormFit
        The constants, their covariance, the noise strengths, the closed forms at the
        constants, SFI's entropy production and PASTIS's selection; ``.to_dataset()``
        for the labelled Dataset.
    """
    noise = (noise,) if isinstance(noise, str) else tuple(noise)
    estimator = (estimator,) if isinstance(estimator, str) else tuple(estimator)
    for name, values, allowed in (("noise", noise, FITTED_NOISE_MODELS),
                                  ("estimator", estimator, ESTIMATORS)):
        bad = [v for v in values if v not in allowed]
        if bad or not values:
            raise ValueError(f"{name} must be among {allowed}, got {values}")
    x, dt = check_trajectory(q)
    if measurement_noise is not None:
        measurement_noise = np.asarray(measurement_noise, dtype=float)
        if (measurement_noise.shape != (2, 2) or not np.all(np.isfinite(measurement_noise))
                or np.any(np.linalg.eigvalsh(measurement_noise + measurement_noise.T) < 0)):
            raise ValueError("measurement_noise must be a finite positive semi-definite "
                             f"2 x 2 matrix, got {measurement_noise.tolist()}")
    import_sfi()  # the extra is installed, or one line says which to install
    units = q["time"].attrs.get("units", "1")
    rate_units = "s-1" if units == "s" else ("1" if units == "1" else f"({units})-1")
    bases = sfi_bases()
    J, J_err = areal_velocity(x, dt)
    start, end = increments(x)
    phase_step = np.mean(np.angle((end[:, 0] + 1j * end[:, 1])
                                  * (start[:, 0] - 1j * start[:, 1])))  # no 0 / 0
    samples_per_period = 2 * np.pi / max(abs(phase_step), 1e-300)
    ratio = noise_robust(x, dt, measurement_noise)[1]
    recommended = recommended_estimator(samples_per_period, ratio)

    estimates = _estimates(x, dt, noise, estimator, bases, measurement_noise)
    kept = None
    if select_model:
        kept = _select_cubic(x, dt, recommended if recommended in estimator else estimator[0],
                             bases, measurement_noise)
    return NormalFormFit(
        noise=noise, estimator=estimator, **estimates, J=J, J_stderr=J_err,
        pastis_kept=kept, rate_units=rate_units, time_units=units, sampling_interval=dt,
        samples_per_period=float(samples_per_period), n_samples=int(x.shape[0]),
        recommended_estimator=recommended,
        measurement_noise_variance=(0.0 if measurement_noise is None else
                                    float(np.trace(measurement_noise)) / 2),
        measurement_noise_ratio=ratio)


@reusing_programs
def fit_constants(x: np.ndarray, dt: float, noise: str, estimator: str,
                  strengths: Sequence[float] | np.ndarray,
                  measurement_noise: npt.ArrayLike | None = None,
                  drift_noise: npt.ArrayLike | None = None,
                  start: npt.ArrayLike | None = None) -> np.ndarray:
    """The elastic constants (ke, ko, kn, kno) of a resample, its noise held fixed.

    The lean form of :func:`fit_normal_form` for a bootstrap: only the drift is
    refitted, with the noise strengths of the full fit (``strengths``, in the order
    of the model's ``strengths``), which also set the Ito correction of ``ke``
    (multiplicative noise) and, for the parametric estimator, the fixed diffusion
    and measurement noise (no noise profile: 8 Gram evaluations of 8 ms on average
    from the full fit's drift, SFI's programs shared, against 3.4 s for a fit with the
    profile).  ``x`` may be made of blocks separated by NaN rows (SFI's mask drops the
    increments across them).  NaN where the refit reaches no root
    (:func:`oddehd.stochastic.sfi.drift_refit`).

    Parameters
    ----------
    x : numpy.ndarray, shape (time, 2)
    dt : float
    noise : {"additive", "multiplicative"}
    estimator : {"linear", "parametric"}
    strengths : sequence of float
    measurement_noise : array_like, shape (2, 2), optional
    drift_noise : array_like, shape (2, 2, 2), optional
        The parametric drift solve's (D, Lambda), held fixed: those of the full fit
        (:meth:`NormalFormFit.drift_noise_matrices`), so that the refit of the full
        record is the full fit's drift.  Without them D is the mean of the fitted
        noise's diffusion over the points and Lambda ``measurement_noise``, which on
        the public cell's record moved ke by 12 % and the beat frequency by 4 % from
        the full fit's.
    start : array_like, shape (4,), optional
        SFI's drift coefficients from which the parametric refit starts: the full fit's
        (:meth:`NormalFormFit.drift_start`; each resample's plane is its own PCA plane
        with its mean orbit the unit circle and its orientation fixed, so they are in
        its units).  The refit is the root of the estimating equation reached from
        there (:func:`oddehd.stochastic.sfi.drift_refit`), as the full fit's is: the
        refit of the full record is the full fit's drift.  SFI's own solve stopped
        anywhere short of it, by up to 1.2 standard errors on the public cell's raw
        record (docs/odd_modulus_from_data.md).  Without a start, SFI's solve from zero
        is taken to its root.

    Returns
    -------
    numpy.ndarray, shape (4,)
    """
    import_sfi()
    x = np.asarray(x, dtype=float)
    lam = None if measurement_noise is None else np.asarray(measurement_noise, dtype=float)
    robust, _ = noise_robust(x, dt, lam)
    normal_form = sfi_bases()[0]
    strengths = np.asarray(strengths, dtype=float)
    with sfi_step(f"SFI's {estimator} drift fit"):
        if ESTIMATOR_REGISTRY[estimator].linear:
            c = np.asarray(drift_fit(x, dt, estimator, normal_form, lam is not None, robust)
                           .force_coefficients, dtype=float)
        else:
            points = x[np.all(np.isfinite(x), axis=1)]
            basis = NOISE_MODEL_REGISTRY[noise].fields
            if basis is None:
                raise ValueError(f"noise must be among {FITTED_NOISE_MODELS}, got {noise!r}")
            if drift_noise is None:
                fixed_d = np.einsum("tija,a->ij", basis(points), strengths) / points.shape[0]
                fixed_lambda = np.zeros((2, 2)) if lam is None else lam
            else:
                fixed_d, fixed_lambda = np.asarray(drift_noise, dtype=float)
            c = drift_refit(x, dt, normal_form, fixed_d, fixed_lambda, robust, start)
    values, _ = _elastic_from_drift(c, np.zeros((4, 4)), noise, strengths, np.zeros(2))
    return values
