"""The data of Fig. 5 (inset): a trajectory of the normal form onto the limit cycle."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
import numpy.typing as npt
import xarray as xr

from ..stochastic.normal_form import NormalForm, integrate_normal_form

__all__ = ["trajectory_dataset"]


def trajectory_dataset(elasticity: Mapping[str, Any], q0: npt.ArrayLike, t_end: float,
                       n_times: int) -> xr.Dataset:
    """Normal-form trajectory from ``q0`` (Fig. 5 inset), with the limit-cycle radius.

    Parameters
    ----------
    elasticity : mapping
        ``ke, ko, kn`` and optional ``kno`` (:meth:`NormalForm.from_mapping`).
    q0 : sequence of float
        Initial point in the (q1, q2) plane.
    t_end : float
        Final time; ``n_times`` equally spaced outputs from 0.

    Returns
    -------
    xarray.Dataset
        ``q`` on (``time``, ``mode``).
    """
    normal_form = NormalForm.from_mapping(elasticity)
    q = integrate_normal_form(normal_form, q0, np.linspace(0.0, float(t_end), int(n_times)))
    ds = q.to_dataset()
    ds.attrs["limit_cycle_radius"] = normal_form.limit_cycle_radius
    ds.attrs["limit_cycle_period"] = normal_form.limit_cycle_period
    return ds
