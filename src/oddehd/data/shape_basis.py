"""Apparent shape coordinates from principal component analysis of a waveform.

``sigma = sigma0 + W q`` with ``sigma0`` the time-averaged shape and ``W`` an
orthonormal basis whose first two columns are the leading PCA modes.

Sign convention (fixed so that ``ko > 0`` reproduces the observed travelling
direction): every mode is signed so that its largest-magnitude entry is
positive, except the second, which is signed so that the data's phase turns
counter-clockwise in the (q1, q2) plane, i.e. the summed signed area
``sum_k (q1_k q2_{k+1} - q2_k q1_{k+1})`` over consecutive frames is positive.
The modes beyond the rank of the data complete the basis (LAPACK's SVD); with
an orthonormal ``W`` no result of the theory depends on that completion.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from ..filament.shape_basis import ShapeBasis

__all__ = ["pca_basis", "phase_frequency", "basis_dataset"]


def _signed_area(q1: np.ndarray, q2: np.ndarray) -> float:
    return float(np.nansum(q1[:-1] * q2[1:] - q2[:-1] * q1[1:]))


def pca_basis(sigma: xr.DataArray) -> ShapeBasis:
    """PCA shape basis of a waveform.

    Parameters
    ----------
    sigma : xarray.DataArray
        Relative angles on dims (``time``, ``s``), at least 3 frames; frames that are
        NaN throughout (dropped by :func:`oddehd.data.denoise.denoise_centrelines`) are
        left out.

    Returns
    -------
    ShapeBasis
    """
    if set(sigma.dims) != {"time", "s"}:
        raise ValueError(f"sigma must have dims ('time', 's'), got {sigma.dims}")
    sigma = sigma.transpose("time", "s")
    data = sigma.values
    dropped = np.all(np.isnan(data), axis=1)
    data = data[~dropped]
    if data.shape[0] < 3:
        raise ValueError(f"PCA needs at least 3 frames, got {data.shape[0]}")
    if not np.all(np.isfinite(data)):
        raise ValueError("sigma contains NaN or infinite values")
    sigma0 = data.mean(axis=0)
    # Every mode, also when there are fewer frames than links (then the completed
    # basis); U is not needed beyond its leading columns.
    _, sv, vt = np.linalg.svd(data - sigma0, full_matrices=data.shape[0] < data.shape[1])
    w = vt.T.copy()
    signs = np.where(w[np.argmax(np.abs(w), axis=0), np.arange(w.shape[1])] < 0, -1.0, 1.0)
    w *= signs
    q = (data - sigma0) @ w[:, :2]
    if _signed_area(q[:, 0], q[:, 1]) < 0:
        w[:, 1] *= -1.0
    variance = np.zeros(w.shape[1])
    variance[: sv.size] = sv**2
    total = variance.sum()
    s = sigma.s
    mode = xr.DataArray(np.arange(1, w.shape[1] + 1), dims="mode",
                        attrs={"long_name": "PCA mode index"})
    return ShapeBasis(
        xr.DataArray(sigma0, dims="s", coords={"s": s},
                     attrs={"long_name": "time-averaged relative angle", "units": "rad"}),
        xr.DataArray(w, dims=("s", "mode"), coords={"s": s, "mode": mode},
                     attrs={"long_name": "shape basis (columns are PCA modes)", "units": "1"}),
        xr.DataArray(variance / total if total > 0 else variance, dims="mode",
                     coords={"mode": mode},
                     attrs={"long_name": "fraction of the waveform variance in each mode",
                            "units": "1"}),
    )


def phase_frequency(q: xr.DataArray) -> float:
    """Mean rate of the phase ``atan2(q2, q1)``, in cycles per unit of ``time``.

    Least-squares slope of the unwrapped phase against time, divided by 2 pi;
    positive when the data turn counter-clockwise.
    """
    q1, q2 = q.sel(mode=1).values, q.sel(mode=2).values
    ok = np.isfinite(q1) & np.isfinite(q2)  # frames dropped as failed are NaN
    phase = np.unwrap(np.arctan2(q2[ok], q1[ok]))
    return float(np.polyfit(q.time.values[ok], phase, 1)[0] / (2 * np.pi))


def basis_dataset(waveform: xr.Dataset, scale_to_data_orbit: bool = False) -> xr.Dataset:
    """PCA basis of ``waveform.sigma``, the data's coordinates ``q`` and diagnostics
    (the basis file: :meth:`ShapeBasis.from_dataset` reads its basis back).

    With ``scale_to_data_orbit`` the first two modes are scaled so that the
    data's mean orbit is the unit circle (then ``W`` is not orthonormal).
    Attributes: ``variance_two_modes``, ``phase_frequency`` (cycles per unit
    of the waveform's time), ``mean_orbit_radius`` (unscaled basis).
    """
    basis = pca_basis(waveform.sigma)
    q = basis.project(waveform.sigma)
    radius = float(np.nanmean(np.hypot(q.sel(mode=1), q.sel(mode=2))))
    if scale_to_data_orbit:
        basis, radius = basis.scaled_to_mean_orbit(q)
        q = basis.project(waveform.sigma)
    ds = basis.to_dataset()
    ds["q"] = q
    ds.attrs = {
        "variance_two_modes": float(ds.explained_variance[:2].sum()),
        "phase_frequency": phase_frequency(q),
        "phase_frequency_units": "cycles per " + waveform.time.attrs.get("units", "1"),
        "mean_orbit_radius": radius,
        "scaled_to_data_orbit": int(bool(scale_to_data_orbit)),
    } | {f"waveform_{k}": v for k, v in waveform.attrs.items() if k != "parameters"}
    return ds
