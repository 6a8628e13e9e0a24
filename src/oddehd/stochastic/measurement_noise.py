"""Measurement noise in a fit of the normal form: its bias of the noise strengths,
whether the noise-robust drift estimators are needed, and which estimator to trust.

Measurement noise (tracking errors: ``y_t = q_t + eta_t``, white, covariance
``Lambda``) biases both halves of a fit.  Given ``Lambda`` (estimated independently,
:mod:`oddehd.data.tracking`), the noise strengths are corrected for it: the
local diffusion estimates of SFI's ``WeakNoise`` stencil (linear) and of the
parametric residuals carry ``1.5 Lambda / dt`` and ``Lambda / dt`` respectively,
projected onto the diffusion basis and subtracted (with 10 % of the subtraction
added to the standard error: ``Lambda`` is itself an estimate).  Where it is not small beside
the process noise (``tr Lambda > 0.3 tr(D) dt``) the drift estimators switch to
SFI's noise-robust variants: Stratonovich moments with the shifted Gram (linear
``preset="robust"``) and the errors-in-variables instrument (parametric
``eiv=True``); below that the clean ones stay less biased (docs/noise_inference.md).
A record made of blocks (a bootstrap resample) is passed as one array with a NaN
row between blocks: SFI's mask drops the increments across the joins.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from .noise_models import NOISE_MODEL_REGISTRY

__all__ = ["COARSE_SAMPLES_PER_PERIOD", "ROBUST_RATIO", "MAX_LINEAR_RATIO",
           "MEASUREMENT_NOISE_RTOL", "increments", "measurement_bias", "noise_robust",
           "recommended_estimator"]


#: Below this many samples per beat period, the recommended estimator is the
#: parametric one (SFI's guidance: linear for fine sampling, parametric for large dt).
COARSE_SAMPLES_PER_PERIOD = 20
#: Measurement-noise ratio ``tr Lambda / (tr(D) dt)`` above which the drift estimators
#: switch to SFI's noise-robust variants.
ROBUST_RATIO = 0.3
#: Above this measurement-noise ratio even the noise-robust linear drift fails (ke about
#: -2200 for -30 at a ratio of 16 on synthetic microscopy; fine at 0.45): a warning.
MAX_LINEAR_RATIO = 3.0
#: Relative uncertainty of an estimated measurement noise Lambda (the image of the
#: tracking noise in q agrees with the change that the noise made to within 4-12 % on
#: synthetic records: docs/odd_modulus_from_data.md), carried into the corrected noise
#: strengths' standard errors.
MEASUREMENT_NOISE_RTOL = 0.1


def increments(x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Start and end points of the increments that do not cross a join (NaN row)."""
    ok = np.all(np.isfinite(x[:-1]), axis=1) & np.all(np.isfinite(x[1:]), axis=1)
    return x[:-1][ok], x[1:][ok]


def measurement_bias(noise: str, x: np.ndarray, bias: np.ndarray) -> np.ndarray:
    """Noise strengths that a constant bias ``bias`` (d, d) of the local diffusion
    estimates adds to a least-squares fit on the basis of ``noise`` along ``x``.

    Parameters
    ----------
    noise : {"additive", "multiplicative"}
    x : numpy.ndarray, shape (time, 2)
        Points of the fit (NaN rows ignored).
    bias : numpy.ndarray, shape (2, 2)

    Returns
    -------
    numpy.ndarray
        One value per noise strength (the model's ``strengths``).
    """
    x = x[np.all(np.isfinite(x), axis=1)]
    fields = NOISE_MODEL_REGISTRY[noise].fields
    if fields is None:
        raise ValueError(f"the {noise} noise model has no diffusion basis (it is not fitted)")
    b = fields(x)
    gram = np.einsum("tija,tijb->ab", b, b)
    return np.linalg.solve(gram, np.einsum("tija,ij->a", b, bias))


def noise_robust(x: np.ndarray, dt: float,
                 measurement_noise: npt.ArrayLike | None) -> tuple[bool, float]:
    """Whether measurement noise is large enough for the noise-robust drift estimators,
    and the ratio ``tr Lambda / (tr(D) dt)`` with ``D`` from second differences
    (corrected for ``Lambda``)."""
    if measurement_noise is None:
        return False, 0.0
    lam = float(np.trace(measurement_noise))
    a, b = increments(x)
    dx = b - a
    ok = np.all(np.isfinite(dx[1:]), axis=1) & np.all(np.isfinite(dx[:-1]), axis=1)
    dd = (dx[1:] - dx[:-1])[ok]
    d_dt = max(float(np.mean(np.sum(dd**2, axis=1))) / 4 - 1.5 * lam, 1e-300)
    ratio = lam / d_dt
    return ratio > ROBUST_RATIO, ratio


def recommended_estimator(samples_per_period: float, measurement_noise_ratio: float) -> str:
    """The estimator family to trust: the parametric one for coarse sampling (fewer than
    :data:`COARSE_SAMPLES_PER_PERIOD` samples a beat, SFI's guidance) and wherever the
    measurement noise is above :data:`MAX_LINEAR_RATIO` times the process noise per step
    (where even the noise-robust linear drift fails: docs/odd_modulus_from_data.md);
    the linear one otherwise."""
    if samples_per_period < COARSE_SAMPLES_PER_PERIOD or measurement_noise_ratio > MAX_LINEAR_RATIO:
        return "parametric"
    return "linear"
