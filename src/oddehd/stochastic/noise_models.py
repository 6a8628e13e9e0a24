"""The noise models of the (q1, q2) plane and the fit's estimator families, each a
record chosen by name (registries, like
:data:`oddehd.filament.resistance.RESISTANCE_MODELS`).

A noise model holds what every part of the project needs of it: the names of its
strengths, the SDE kernel's code (:mod:`oddehd.stochastic.sde_kernels`), whether a fit
can infer it, the Ito shift of ``ke`` that its state-dependent noise adds to a fitted
drift, its diffusion tensor's basis on points (for the fit's corrections; SFI's basis
is built from the same fields, :func:`oddehd.stochastic.sfi.sfi_bases`), and the
``(D_r, D_theta)`` of the :class:`oddehd.stochastic.noise.NoisyLimitCycle` it stands
for, and its steady state's closed forms (:mod:`oddehd.stochastic.closed_forms`).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from .closed_forms import AdditiveForms, MultiplicativeForms

__all__ = ["NoiseModel", "Estimator", "NOISE_MODEL_REGISTRY", "ESTIMATOR_REGISTRY"]


def _additive_fields(x: np.ndarray) -> np.ndarray:
    """``D = D I``: one field, the identity at every point."""
    return np.broadcast_to(np.eye(2)[None, :, :, None], (x.shape[0], 2, 2, 1))


def _multiplicative_fields(x: np.ndarray) -> np.ndarray:
    """``D(q) = D_r q q^T + D_theta (J q)(J q)^T``: two fields."""
    jx = np.stack([-x[:, 1], x[:, 0]], axis=1)
    return np.stack([np.einsum("ti,tj->tij", x, x), np.einsum("ti,tj->tij", jx, jx)], -1)


def _multiplicative_shift(strengths: Sequence[float] | np.ndarray,
                          variances: Sequence[float] | np.ndarray) -> tuple[float, float]:
    """``G = [-sqrt(2 D_r) q, sqrt(2 D_theta) J q]``: its Ito correction
    ``(1/2) sum_k (dG_k) G_k = (D_r - D_theta) q`` shifts the linear even term."""
    return strengths[0] - strengths[1], variances[0] + variances[1]


@dataclass(frozen=True)
class NoiseModel:
    """One noise model of the (q1, q2) plane.

    Attributes
    ----------
    name : str
    strengths : tuple of str
        Its noise strengths, in the order the fit reports them.
    kernel_code : int
        The SDE kernel's code of it.
    fields : callable or None
        ``fields(x)``: the diffusion basis on points ``x`` (time, 2), (time, 2, 2,
        term); None for a model that is simulated only.
    ito_shift : callable or None
        ``ito_shift(strengths, variances)``: (shift of ``ke``, its variance) from the
        Ito drift a fit infers to the Stratonovich constant; None where there is none.
    pair : callable
        ``pair(strengths)``: the ``(D_r, D_theta)`` of its noisy limit cycle.
    closed_forms : object or None
        Its steady state's closed forms (:mod:`oddehd.stochastic.closed_forms`); None
        for a model that is simulated only.
    """

    name: str
    strengths: tuple[str, ...]
    kernel_code: int
    fields: Callable[[np.ndarray], np.ndarray] | None
    ito_shift: Callable[[Sequence[float] | np.ndarray, Sequence[float] | np.ndarray],
                        tuple[float, float]] | None
    pair: Callable[[Sequence[float] | np.ndarray], tuple[float, float]]
    closed_forms: AdditiveForms | MultiplicativeForms | None

    @property
    def fitted(self) -> bool:
        """Whether a fit can infer it (it has a diffusion basis)."""
        return self.fields is not None


@dataclass(frozen=True)
class Estimator:
    """One of SFI's estimator families.

    Attributes
    ----------
    name : str
    linear : bool
        The closed-form (linear) family, else the parametric one (an RK4 flow step
        per sampling interval).
    diffusion_bias : float
        Bias of its local diffusion estimates per unit ``Lambda / dt`` of white
        measurement noise: SFI's WeakNoise stencil ``(dx_t - dx_{t-1})^2 / (4 dt)``
        (linear) and the one-step residual ``(dx_t - Phi dt)^2 / (2 dt)`` (parametric).
    """

    name: str
    linear: bool
    diffusion_bias: float


#: The noise models by name: the two of the paper, and Eq. A02's tensor read literally
#: (simulated only: no closed forms, no fit).  The order is that of the messages.
NOISE_MODEL_REGISTRY = {model.name: model for model in (
    NoiseModel("multiplicative", ("D_r", "D_theta"), 0, _multiplicative_fields,
               _multiplicative_shift, lambda d: (d[0], d[1]), MultiplicativeForms()),
    NoiseModel("additive", ("D",), 2, _additive_fields, None, lambda d: (d[0], d[0]),
               AdditiveForms()),
    NoiseModel("literal", ("D_r", "D_theta"), 1, None, None, lambda d: (d[0], d[1]), None),
)}
#: SFI's estimator families by name.
ESTIMATOR_REGISTRY = {estimator.name: estimator for estimator in (
    Estimator("linear", True, 1.5), Estimator("parametric", False, 1.0))}
