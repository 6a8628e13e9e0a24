"""The modulus on the limit cycle of fitted constants: the cycle's radius and angular
frequency, and the modulus of ``omega O + kd D`` there (the even part vanishes on the
cycle).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import numpy.typing as npt

from ..filament.elasticity import odd_elastic_modulus
from ..stochastic.normal_form import NormalForm

__all__ = ["limit_cycle_of", "cycle_modulus"]


def limit_cycle_of(values: Sequence[float] | np.ndarray) -> tuple[float, float]:
    """Radius and angular frequency of the limit cycle of (ke, ko, kn, kno)
    (:class:`~oddehd.stochastic.normal_form.NormalForm`'s), or NaN where a resample has
    none."""
    normal_form = NormalForm(*(float(v) for v in values))
    if not normal_form.has_limit_cycle:
        return np.nan, np.nan
    return normal_form.limit_cycle_radius, normal_form.limit_cycle_angular_velocity


def cycle_modulus(parts: np.ndarray, omega: float, kd: float, s: npt.ArrayLike,
                  nu_hat: npt.ArrayLike, dl: float) -> np.ndarray:
    """Complex modulus of ``omega O + kd D`` (the even part vanishes on the limit cycle)."""
    return odd_elastic_modulus(omega * parts[1] + kd * parts[2], s, nu_hat, dl)
