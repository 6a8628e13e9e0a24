"""Prescribed flagellar waveforms as relative angles between links."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
import numpy.typing as npt
import xarray as xr

from ..filament.kinematics import joint_positions


def shape_dataarray(sigma: npt.ArrayLike, time: npt.ArrayLike, n_links: int,
                    attrs: Mapping[str, Any] | None = None) -> xr.DataArray:
    """Label relative angles ``sigma[time, joint]`` as an xarray DataArray.

    Parameters
    ----------
    sigma : array_like, shape (n_time, n_links - 1)
    time : array_like, shape (n_time,)
    n_links : int
    attrs : dict, optional
        Extra attributes.

    Returns
    -------
    xarray.DataArray
        ``sigma`` on dims (``time``, ``s``) with ``s`` the joint arclength.
    """
    s = joint_positions(n_links)
    return xr.DataArray(
        np.asarray(sigma, dtype=float),
        dims=("time", "s"),
        coords={
            "time": ("time", np.asarray(time, float), {"long_name": "time", "units": "1"}),
            "s": ("s", s, {"long_name": "arclength of the joint", "units": "1"}),
        },
        name="sigma",
        attrs={"long_name": "relative angle between neighbouring links", "units": "rad"}
        | dict(attrs or {}),
    )


def travelling_wave(n_links: int, nu: float, amplitude: float, mean: float = 0.0,
                    n_frames: int = 64, omega: float = 1.0) -> xr.DataArray:
    """Sampled ``sigma_alpha = C0 + C1 sin(nu s_alpha - omega t)`` over one period.

    Eq. F11 (sinusoid, ``C0 = 0``) and Eq. F12 (Chlamydomonas, ``C0 != 0``).

    Parameters
    ----------
    n_links : int
        Number of links; the joints sit at ``s_alpha = alpha / n_links``.
    nu : float
        Wavenumber (radians per unit length).
    amplitude : float
        ``C1`` (radians per joint).
    mean : float
        ``C0`` (radians per joint).
    n_frames : int
        Frames ``t_k = 2 pi k / (omega n_frames)``, k = 0..n_frames-1.
    omega : float
        Angular frequency.

    Returns
    -------
    xarray.DataArray
        ``sigma`` on dims (``time``, ``s``).
    """
    if n_frames < 3:
        raise ValueError(f"n_frames must be at least 3, got {n_frames}")
    t = 2.0 * np.pi * np.arange(n_frames) / (omega * n_frames)
    s = joint_positions(n_links)
    sigma = mean + amplitude * np.sin(nu * s[None, :] - omega * t[:, None])
    return shape_dataarray(sigma, t, n_links)
