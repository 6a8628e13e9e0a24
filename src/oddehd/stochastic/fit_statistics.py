"""The statistics derived from a fit of the normal form: the data's areal velocity, the
closed forms (entropy production, areal velocity) of the noisy limit cycle at the
fitted parameters with delta-method errors, and the fit's variables with their CF
attributes (:func:`oddehd.stochastic.inference.fit_normal_form`'s Dataset).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from .measurement_noise import increments
from .noise_models import NOISE_MODEL_REGISTRY

__all__ = ["ELASTIC", "areal_velocity", "closed_forms", "fit_variables"]

#: Normal-form parameters, in the order of SFI's coefficients c1..c4.
ELASTIC = ("ke", "ko", "kn", "kno")


def areal_velocity(x: np.ndarray, dt: float, n_blocks: int = 16) -> tuple[float, float]:
    """Areal velocity ``J = <oint q1 dq2>`` per unit time of sampled data.

    Each step contributes the area of the circular sector between consecutive
    samples, ``r_t r_{t+1} dtheta_t / 2`` (unwrapped ``dtheta``): the polygon
    estimator ``(q1 dq2 - q2 dq1) / 2`` would lose the factor
    ``sin(dtheta) / dtheta`` (8 % at 8.8 samples per beat); both converge to the
    Stratonovich integral as ``dt -> 0``.  Standard error from ``n_blocks``
    consecutive blocks (at most one per step).

    Returns
    -------
    (float, float)
    """
    a, b = increments(x)  # the increments that do not cross a gap (NaN row)
    dtheta = np.angle((b[:, 0] + 1j * b[:, 1]) * (a[:, 0] - 1j * a[:, 1]))
    area = 0.5 * np.hypot(*a.T) * np.hypot(*b.T) * dtheta / dt
    n_blocks = min(n_blocks, area.size)  # a short record: blocks of one step, none empty
    blocks = np.array([b.mean() for b in np.array_split(area, n_blocks)])
    return float(area.mean()), float(blocks.std(ddof=1) / np.sqrt(n_blocks))


def closed_forms(values: np.ndarray, cov: np.ndarray, noise: str, strengths: np.ndarray,
                 strength_var: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Entropy production and areal velocity of the normal form (oddehd.stochastic.noise) at the
    inferred parameters, with standard errors by the delta method; NaN where the
    parameters have no steady limit cycle (ke >= 0 or kn <= 0)."""
    from .noise import NoisyLimitCycle
    from .normal_form import NormalForm

    p = np.concatenate([values, strengths])
    p_cov = np.zeros((p.size, p.size))
    p_cov[:4, :4] = cov
    p_cov[4:, 4:] = np.diag(strength_var)

    def forms(p: np.ndarray) -> np.ndarray:
        d = NOISE_MODEL_REGISTRY[noise].pair(p[4:])
        try:
            nlc = NoisyLimitCycle(NormalForm(*p[:4]), noise, d[0], d[1])
            return np.array([nlc.entropy_production, nlc.areal_velocity])
        except ValueError:
            return np.full(2, np.nan)

    central = forms(p)
    if not (np.all(np.isfinite(central)) and p[0] < 0):
        return np.full(2, np.nan), np.full(2, np.nan)
    steps = 1e-6 * np.maximum(np.abs(p), 1e-3)
    grad = np.array([(forms(p + h * e) - forms(p - h * e)) / (2 * h)
                     for h, e in zip(steps, np.eye(p.size))])  # (param, form)
    return central, np.sqrt(np.einsum("pi,pq,qi->i", grad, p_cov, grad))


def fit_variables(elastic: Mapping[str, np.ndarray], elastic_err: Mapping[str, np.ndarray],
                  forms: Mapping[str, np.ndarray], forms_err: Mapping[str, np.ndarray],
                  strengths: Mapping[str, tuple[np.ndarray, np.ndarray]],
                  entropy: Mapping[str, float] | None, rate_units: str, J: float,
                  J_err: float) -> dict[str, Any]:
    """The fit's variables (Dataset entries) with their CF attributes."""

    def rate(long_name: str) -> dict[str, str]:
        return {"long_name": long_name, "units": rate_units}

    names = {"ke": "even linear elasticity", "ko": "odd linear elasticity",
             "kn": "even nonlinear elasticity", "kno": "odd nonlinear elasticity",
             "D": "additive noise strength", "D_r": "amplitude (radial) noise strength",
             "D_theta": "phase noise strength"}
    data: dict[str, Any] = {}
    for name in ELASTIC:
        data[name] = (("noise", "estimator"), elastic[name], rate(names[name]))
        data[f"{name}_stderr"] = (("noise", "estimator"), elastic_err[name],
                                  rate(f"standard error of {name}"))
    for name, (value, err) in strengths.items():
        data[name] = ("estimator", value, rate(names[name]))
        data[f"{name}_stderr"] = ("estimator", err, rate(f"standard error of {name}"))
    form_names = {"entropy_production_normal_form": "entropy production rate of the normal "
                  "form at the inferred parameters (closed form), k_B per unit time",
                  "J_normal_form": "areal velocity of the normal form at the inferred "
                  "parameters (closed form)"}
    for name, long_name in form_names.items():
        data[name] = (("noise", "estimator"), forms[name], rate(long_name))
        data[f"{name}_stderr"] = (("noise", "estimator"), forms_err[name],
                                  rate(f"standard error of {name} (delta method)"))
    data["J"] = ((), J, rate("areal velocity <oint q1 dq2> per unit time of the data"))
    data["J_stderr"] = ((), J_err, rate("standard error of J (block means)"))
    if entropy is not None:
        data["entropy_production_sfi"] = ((), entropy["Sdot_debiased"], rate(
            "entropy production rate, SFI (linear normal-form fit, constant mean D, "
            "debiased), k_B per unit time"))
        data["entropy_production_sfi_stderr"] = ((), entropy["Sdot_error"],
                                                 rate("standard error of the SFI estimate"))
    return data
