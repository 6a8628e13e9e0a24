"""From measured or modelled centrelines to relative angles of the N-link filament.

A frame is a polyline ``(x, y)`` (or ``(x, y, z)`` projected onto a plane
containing the x axis first).  Its tangent angle ``psi`` is taken on each
segment at the segment's midpoint arclength, normalised by the frame's length
so that every frame maps onto ``s in [0, 1]``, unwrapped along ``s``.  The
angle of link ``i`` is ``psi`` at the link midpoint ``(i + 1/2) / n_links``,
either interpolated or from a least-squares Legendre fit of degree ``degree``
(the smoothing for noisy data), and the relative angles are the differences
of consecutive link angles.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt
import xarray as xr
from numpy.polynomial import legendre

from ..errors import WaveformError
from .waveforms import shape_dataarray


def project_to_plane(x: npt.ArrayLike, y: npt.ArrayLike, z: npt.ArrayLike,
                     angle: float) -> tuple[np.ndarray, np.ndarray]:
    """Planar coordinates ``(x, cos(angle) y + sin(angle) z)``.

    Parameters
    ----------
    x, y, z : array_like, shape (n_time, n_points)
        Centreline in a frame whose x axis lies in the projection plane (the
        head axis of a head-fixed frame).
    angle : float
        Direction of the plane in the transverse (y, z) plane, in radians.

    Returns
    -------
    (numpy.ndarray, numpy.ndarray)
    """
    return np.asarray(x, float), np.cos(angle) * np.asarray(y, float) + np.sin(angle) * np.asarray(
        z, float
    )


def tangent_angle(x: npt.ArrayLike, y: npt.ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    """Tangent angle at segment midpoints and the normalised arclength there.

    Parameters
    ----------
    x, y : array_like, shape (n_time, n_points)

    Returns
    -------
    psi, s : numpy.ndarray, shape (n_time, n_points - 1)
        Unwrapped tangent angle (rad) and normalised midpoint arclength.
    """
    dx, dy = np.diff(np.asarray(x, float), axis=1), np.diff(np.asarray(y, float), axis=1)
    seg = np.hypot(dx, dy)
    if np.any(seg <= 0):  # (NaN frames, dropped as failed, stay NaN)
        raise ValueError("centreline has repeated consecutive points (zero-length segment)")
    s = (np.cumsum(seg, axis=1) - seg / 2) / seg.sum(axis=1, keepdims=True)
    return np.unwrap(np.arctan2(dy, dx), axis=1), s


def link_angles_from_tangent(psi: npt.ArrayLike, s: npt.ArrayLike, n_links: int,
                             degree: int | None = None) -> np.ndarray:
    """Angles of the ``n_links`` links from tangent angles sampled at ``s``.

    Parameters
    ----------
    psi, s : array_like, shape (n_time, n_samples)
        Tangent angle and normalised arclength (increasing along each row).
    n_links : int
    degree : int, optional
        Degree of a least-squares Legendre fit of ``psi`` along ``s`` per frame
        (smoothing); ``None`` interpolates linearly.

    Returns
    -------
    numpy.ndarray, shape (n_time, n_links)
    """
    psi, s = np.asarray(psi, float), np.asarray(s, float)
    mid = (np.arange(n_links) + 0.5) / n_links
    if degree is None:
        return np.array([np.interp(mid, sk, pk) if np.all(np.isfinite(pk)) else
                         np.full(n_links, np.nan) for sk, pk in zip(s, psi)])
    if degree >= s.shape[1]:
        raise ValueError(f"smoothing degree {degree} needs more than {s.shape[1]} samples")
    ok = np.all(np.isfinite(psi) & np.isfinite(s), axis=1)  # frames dropped as failed
    v = legendre.legvander(2 * s[ok] - 1, degree)  # (time, sample, degree + 1)
    coef = np.full((psi.shape[0], degree + 1), np.nan)
    coef[ok] = np.linalg.solve(np.einsum("tkd,tke->tde", v, v),
                               np.einsum("tkd,tk->td", v, psi[ok])[..., None])[..., 0]
    return coef @ legendre.legvander(2 * mid - 1, degree).T


def sigma_from_tangent(psi: npt.ArrayLike, s: npt.ArrayLike, n_links: int, time: npt.ArrayLike,
                       degree: int | None = None) -> xr.DataArray:
    """Relative angles of the N-link filament from tangent angles ``psi(time, s)``.

    Parameters
    ----------
    psi, s : array_like, shape (n_time, n_samples)
        Tangent angle and normalised arclength (see :func:`link_angles_from_tangent`).
    n_links : int
    time : array_like, shape (n_time,)
    degree : int, optional
        Smoothing degree.

    Returns
    -------
    xarray.DataArray
        ``sigma`` on (``time``, ``s``), with the first-link angle ``theta1``
        as a coordinate on ``time``.
    """
    theta = link_angles_from_tangent(psi, s, n_links, degree)
    sigma = shape_dataarray(np.diff(theta, axis=1), time, n_links)
    return sigma.assign_coords(
        theta1=("time", theta[:, 0], {"long_name": "angle of the first link", "units": "rad"})
    )


def relative_angles(x: npt.ArrayLike, y: npt.ArrayLike, n_links: int, time: npt.ArrayLike,
                    degree: int | None = None) -> xr.DataArray:
    """Relative angles of the N-link filament fitted to planar centrelines
    ``x, y (time, point)``."""
    return sigma_from_tangent(*tangent_angle(x, y), n_links, time, degree)


def dresdner_katz(a: float = 0.1087, b: float = 0.0543, k: float = 2 * np.pi, n_frames: int = 64,
                  n_points: int = 2001) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Dresdner-Katz human sperm waveform ``y = (a x + b) sin(k x - t) - b sin(-t)``.

    ``x`` in units of the projected flagellum length, sampled on ``n_points``
    in [0, 1]; ``t = 2 pi j / n_frames`` over one period.

    Returns
    -------
    x, y : numpy.ndarray, shape (n_frames, n_points)
    t : numpy.ndarray, shape (n_frames,)
    """
    t = 2 * np.pi * np.arange(n_frames) / n_frames
    x = np.linspace(0.0, 1.0, n_points)
    y = (a * x[None, :] + b) * np.sin(k * x[None, :] - t[:, None]) - b * np.sin(-t[:, None])
    return np.broadcast_to(x, y.shape).copy(), y, t


def two_mode_variance(sigma: xr.DataArray) -> float:
    """Fraction of the waveform variance in its two leading PCA modes (the
    ``explained_variance`` of :func:`oddehd.data.shape_basis.pca_basis`, from the
    singular values alone)."""
    return _two_mode_share(sigma.transpose("time", "s").values)


def _two_mode_share(data: np.ndarray) -> float:
    variance = np.linalg.svd(data - data.mean(axis=0), compute_uv=False) ** 2
    total = variance.sum()
    return float(variance[:2].sum() / total) if total > 0 else 0.0


def best_projection_angle(x: np.ndarray, y: np.ndarray, z: np.ndarray, n_links: int,
                          degree: int | None = None, n_angles: int = 180) -> tuple[float, float]:
    """Projection plane (through the x axis) in which the beat is most two-dimensional.

    The angle in [0, pi) (the plane at ``angle + pi`` is the mirror image)
    that maximises the fraction of the variance of the relative angles in
    their two leading PCA modes, on a grid of ``n_angles``.

    Returns
    -------
    (float, float)
        The angle (rad) and the variance fraction there.
    """
    angles = np.pi * np.arange(n_angles) / n_angles
    ok = np.all(np.isfinite(x) & np.isfinite(y) & np.isfinite(z), axis=1)  # dropped frames
    x, y, z = x[ok], y[ok], z[ok]
    # The relative angles of each plane as bare arrays (relative_angles without the
    # labels: this loop runs 180 times).
    scores = [
        _two_mode_share(np.diff(link_angles_from_tangent(
            *tangent_angle(*project_to_plane(x, y, z, a)), n_links, degree), axis=1))
        for a in angles
    ]
    best = int(np.argmax(scores))
    return float(angles[best]), float(scores[best])


def tangent_samples(data: xr.Dataset) -> int:
    """Tangent-angle samples per frame of a waveform: its ``s``, or its points less one
    (one per segment)."""
    return data.sizes["s"] if "tangent_angle" in data else data.sizes["point"] - 1


def check_smoothing_degree(data: xr.Dataset, degree: int | None, path: object,
                           also_two_more: bool = False) -> None:
    """Refuse a smoothing degree that the record's tangent-angle samples per frame
    cannot carry (:func:`tangent_samples`; the denoiser keeps the points' count), before
    any work; ``also_two_more`` for a fit that also smooths at ``degree + 2`` (the
    smoothing's systematic error of the modulus from data).

    Raises
    ------
    oddehd.errors.WaveformError
    """
    if degree is None:
        return
    samples, extra = tangent_samples(data), 2 if also_two_more else 0
    if degree + extra >= samples:
        also = (f" is also fitted at {degree + extra} (the smoothing's systematic error), "
                "which" if extra else "")
        raise WaveformError(f"{path}: a smoothing degree of {degree}{also} needs more than the "
                            f"record's {samples} tangent-angle samples per frame: give a "
                            f"degree below {samples - extra}, or no smoothing")


def data_waveform(data: xr.Dataset, n_links: int, smoothing_degree: int | None = None,
                  plane_angle: float | None = None, *,
                  path: object = "the record") -> xr.Dataset:
    """Relative angles of a waveform read by :func:`oddehd.data.loaders.load_waveform`.

    Parameters
    ----------
    data : xarray.Dataset
        Centreline ``x, y[, z]`` on (``time``, ``point``) or ``tangent_angle``
        on (``time``, ``s``).
    n_links : int
    smoothing_degree : int, optional
        Degree of the Legendre fit of the tangent angle along s (None: none).
    plane_angle : float, optional
        For 3-D centrelines, the projection plane's direction in (y, z), in
        degrees; ``None`` picks the plane in which the beat is most
        two-dimensional (:func:`oddehd.data.centreline.best_projection_angle`).
    path : object, optional
        The record's name in the error.

    Returns
    -------
    xarray.Dataset
        ``sigma`` on (``time``, ``s``), with the choices made as attributes.

    Raises
    ------
    oddehd.errors.WaveformError
        If the smoothing degree is not below the tangent-angle samples per frame.
    """
    check_smoothing_degree(data, smoothing_degree, path)
    time = data.time.values
    attrs = {"smoothing_degree": -1 if smoothing_degree is None else int(smoothing_degree)} | {
        k: v for k, v in data.attrs.items()  # the way from the file (denoising, frame)
        if k.startswith(("denoise_", "frame", "tracking_noise"))}
    if "tangent_angle" in data:
        psi = data.tangent_angle.transpose("time", "s").values
        s = np.broadcast_to(data.s.values, psi.shape)
        sigma = sigma_from_tangent(psi, s, n_links, time, smoothing_degree)
    else:
        x, y = data.x.transpose("time", "point").values, data.y.transpose("time", "point").values
        if "z" in data:
            z = data.z.transpose("time", "point").values
            if plane_angle is None:
                angle, _ = best_projection_angle(x, y, z, n_links, smoothing_degree)
            else:
                angle = np.radians(plane_angle)
            x, y = project_to_plane(x, y, z, angle)
            attrs["projection_angle_deg"] = float(np.degrees(angle))
        sigma = relative_angles(x, y, n_links, time, smoothing_degree)
    sigma = sigma.assign_coords(time=sigma.time.assign_attrs(data.time.attrs))
    ds = sigma.to_dataset()
    ds.attrs = attrs
    return ds


def dresdner_katz_waveform(n_links: int, a: float, b: float, k: float, n_frames: int,
                           n_points: int) -> xr.Dataset:
    """Relative angles of the Dresdner-Katz human sperm waveform over one period."""
    x, y, t = dresdner_katz(a, b, k, n_frames, n_points)
    return relative_angles(x, y, n_links, t).to_dataset()
