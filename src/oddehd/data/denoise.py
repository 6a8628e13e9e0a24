"""Tracker output to centrelines: smoothed along the flagellum, outliers repaired,
failed frames dropped, resampled at equal arclength.

A tracker's points carry errors that are independent between frames but, for the
public cell's raw record, correlated along the flagellum: the spectrum of the error
over the spatial modes (the orthonormal DCT of each coordinate along the points) is
``a + b / (4 sin^2(pi k / 2n))``, white points plus white *steps* between them (a
random walk along the flagellum).  A single frame cannot tell slow errors from shape,
but the record can: errors are independent between frames, the beat is not, so a
mode's error is the temporally white part of its coefficients (the median of their
periodogram over frequencies, which the beat's narrow lines do not move).  That
estimate is clean on the modes shorter than any flagellar shape
(:data:`oddehd.data.noise_model.NOISE_SCALE_UM`, half-wavelength), where ``a`` and
``b`` are fitted; the model carries it to the longer modes, where the beat's own
aliased harmonics at a low frame rate would pass for noise.

Each coordinate is smoothed against the point index by the discrete smoothing spline
of order 3 (the Whittaker smoother, :class:`oddehd.data.smoother.WhittakerSmoother`:
one smoother for every frame and coordinate, so that it commutes with rotations), with
the least smoothing
that brings the *tangent angle's* error (the quantity the pipeline uses, under that
error covariance) down to :data:`oddehd.data.smoother.MAX_ANGLE_ERROR`: where the angle
is linear in the error, and never more than the smoothing of least per-frame risk (Stein's unbiased
estimate for the tangent).  More smoothing would lower the per-frame error further,
but that error averages out over frames and the fit corrects for it, while the
smoother's bias does neither (the risk's minimum alone shrank a synthetic beat by 3 %
on a long record).  Points whose residual is
improbable under the error model (chi-square, :data:`OUTLIER_PROBABILITY`) get weight 0
and the frame is refitted; the noise is re-estimated on the repaired record.  Frames
whose length departs from the median by more than :data:`FAILED_LENGTH`, or that jump
away from both neighbours, are dropped (NaN).  Each frame is then resampled at equal
arclength (a cubic interpolant through the smoothed points).  Everything chosen is
recorded in the attributes.
"""

from __future__ import annotations

import warnings
from typing import Any

import numpy as np
import xarray as xr
from scipy.interpolate import CubicSpline
from scipy.stats import chi2

from ..errors import DenoiseWarning, WaveformError
from .noise_model import dct_matrix, tracking_noise_model
from .smoother import MAX_ANGLE_ERROR, SMOOTHER_ORDER, choose_lambda, smoother_for

__all__ = ["DENOISE_METHODS", "OUTLIER_PROBABILITY", "OUTLIER_FLOOR", "SMOOTH_RECORD",
           "OUTLIER_ROUNDS", "FAILED_LENGTH", "JUMP_SIGMAS", "MAX_FAILED_FRACTION",
           "ARCLENGTH_SUBDIVISIONS", "UPSTREAM_CSAPS_P", "coordinates", "denoise_centrelines",
           "csaps_centrelines"]


#: Ways of denoising a centreline record.
DENOISE_METHODS = ("spline", "none")
#: A point whose residual has a chi-square probability below this under the error
#: model is an outlier (one in a million: about 0.03 false ones in the public record).
OUTLIER_PROBABILITY = 1e-6
#: ... and whose residual exceeds this fraction of the point spacing (below it, a point
#: hardly turns the tangent: smooth records have no outliers).
OUTLIER_FLOOR = 0.1
#: A record whose tracking error is below this fraction of its point spacing is already
#: smooth (a spline's output, say): its points are kept as they are.
SMOOTH_RECORD = 0.01
#: Rounds of outlier detection and refitting.
OUTLIER_ROUNDS = 3
#: A frame whose denoised length differs from the record's median by more than this
#: fraction is a failed frame (the tracker lost or added a part of the flagellum).
FAILED_LENGTH = 0.25
#: A frame further from the mean of its neighbours than the median frame by more than
#: this many robust standard deviations (and three times the median distance) jumped.
JUMP_SIGMAS = 8.0
#: At most this fraction of the frames may fail; more is not a record of one beat.
MAX_FAILED_FRACTION = 0.2
#: Evaluation points per point interval for the arclength of the smoothed curve.
ARCLENGTH_SUBDIVISIONS = 8


def coordinates(data: xr.Dataset) -> list[str]:
    """Names of the centreline coordinates of ``data`` (``x``, ``y`` and ``z`` if present)."""
    return [k for k in ("x", "y", "z") if k in data]


#: The public cell's authors' smoothing parameters (MATLAB's ``csaps`` ``p``) for x, y, z
#: (upstream ``Smooth_Spline_Data.m``).
UPSTREAM_CSAPS_P = (0.1, 0.1, 0.01)


def csaps_centrelines(data: xr.Dataset, p: tuple[float, ...] = UPSTREAM_CSAPS_P) -> xr.Dataset:
    """The public cell's authors' smoothing, to compare with :func:`denoise_centrelines`.

    Upstream (``Smooth_Spline_Data.m``), each frame's coordinates are smoothed by MATLAB's
    cubic smoothing spline ``csaps(s, x, p)`` against the raw polyline's arclength ``s``
    (um) and read at as many points equally spaced in ``s``.  ``csaps`` minimises
    ``p sum (x - f)^2 + (1 - p) int f''^2``: scipy's ``make_smoothing_spline`` with
    ``lam = (1 - p) / p``.  Applied to ``lab_frame_raw.mat`` it gives
    ``lab_frame_smoothed.mat`` to 1e-10 um (tested).  Its natural end conditions force the
    curvature to zero at both ends; docs/raw_records.md measures what that does to the
    odd modulus.

    Parameters
    ----------
    data : xarray.Dataset
        ``x, y[, z]`` on (``time``, ``point``) in um, without NaN.
    p : tuple of float
        ``csaps``'s ``p`` for x, y, z in turn (a 2-D record takes the first two).

    Returns
    -------
    xarray.Dataset
        ``data`` with its coordinates smoothed.
    """
    from scipy.interpolate import make_smoothing_spline

    names = coordinates(data)
    points = np.stack([data[c].values for c in names], axis=-1)
    s = np.concatenate([np.zeros((points.shape[0], 1)), np.cumsum(
        np.linalg.norm(np.diff(points, axis=1), axis=2), axis=1)], axis=1)
    out = np.empty_like(points)
    for t, (frame, along) in enumerate(zip(points, s)):
        at = np.linspace(0.0, along[-1], len(along))
        for k, pk in enumerate(p[:len(names)]):
            out[t, :, k] = make_smoothing_spline(along, frame[:, k], lam=(1 - pk) / pk)(at)
    return data.assign({c: (data[c].dims, out[..., k], data[c].attrs)
                        for k, c in enumerate(names)})


def _resample(points: np.ndarray, n_out: int) -> tuple[np.ndarray, np.ndarray]:
    """Each frame's cubic spline through its (smoothed) points, sampled at
    ``n_out`` points equally spaced in arclength.  ``points`` (time, n, dim); returns
    (time, n_out, dim) and each frame's arclength."""
    n_time, n, dim = points.shape
    u = np.arange(n, dtype=float)
    spline = CubicSpline(u, points, axis=1)  # not-a-knot: no condition on the end curvature
    fine = np.linspace(0.0, n - 1.0, (n - 1) * ARCLENGTH_SUBDIVISIONS + 1)
    curve = spline(fine)  # (time, fine, dim)
    s = np.concatenate([np.zeros((n_time, 1)), np.cumsum(
        np.linalg.norm(np.diff(curve, axis=1), axis=2), axis=1)], axis=1)
    at = np.stack([np.interp(np.linspace(0.0, s[t, -1], n_out), s[t], fine)
                   for t in range(n_time)])  # (time, n_out): where each frame is sampled
    # Each frame's own polynomial pieces (spline(at) would evaluate every frame at every
    # frame's points): c[m, piece, time, dim] times (at - piece)^(3 - m).
    piece = np.clip(at.astype(int), 0, n - 2)
    local = (at - piece)[..., None]
    c = spline.c[:, piece, np.arange(n_time)[:, None], :]  # (4, time, n_out, dim)
    out = ((c[0] * local + c[1]) * local + c[2]) * local + c[3]
    return out, s[:, -1]


def _jumps(points: np.ndarray, ok: np.ndarray) -> np.ndarray:
    """Frames that jump away from both neighbours: the distances of the points from the
    junction (unchanged by the cell's own turning and rolling, which in a laboratory
    frame moves the points by several micrometres a frame), against the mean of the
    neighbours' and the record's median, flagged one at a time (a failed frame also
    moves its neighbours' comparisons)."""
    radial = np.linalg.norm(points - points[:, :1], axis=2)
    failed = ~ok.copy()
    for _ in range(int(MAX_FAILED_FRACTION * points.shape[0]) + 1):
        good = np.flatnonzero(~failed)
        if good.size < 5:
            break
        r = radial[good]
        d = np.sqrt(np.mean((r[1:-1] - 0.5 * (r[:-2] + r[2:])) ** 2, axis=1))
        med = np.median(d)
        mad = 1.4826 * np.median(np.abs(d - med))
        worst = int(np.argmax(d))
        if not (d[worst] > med + JUMP_SIGMAS * mad and d[worst] > 3 * med):
            break
        failed[good[worst + 1]] = True
    return failed & ok


def denoise_centrelines(data: xr.Dataset, method: str = "spline", path: object = "waveform",
                        smoothing: float | None = None) -> xr.Dataset:
    """Denoise a centreline record along the flagellum (module docstring).

    Parameters
    ----------
    data : xarray.Dataset
        ``x, y[, z]`` on (``time``, ``point``), as :func:`oddehd.data.loaders.load_waveform`
        reads them (in um unless the ``units`` attribute says otherwise); other
        variables are kept.
    method : {"spline", "none"}
        ``"none"`` returns ``data`` with ``denoise_method = "none"`` only.
    path : str
        Named in warnings and errors.
    smoothing : float, optional
        The smoothing parameter (``denoise_lambda`` of an earlier run): the same smoother
        replayed, without estimating the error or looking for outliers and failed
        frames (for the tracking error's image in the shape coordinates,
        :func:`oddehd.data.tracking.record_noise`).

    Returns
    -------
    xarray.Dataset
        The centrelines at the same number of points, equally spaced in arclength, the
        failed frames NaN; attributes ``denoise_*`` (method, smoothing per coordinate in
        index and um units, its degrees of freedom, the error model's white and step
        standard deviations, the residual, outliers, failed frames, the lengths before
        and after) and ``tracking_noise_um`` (the points' fourth differences,
        :func:`oddehd.data.tracking.tracking_noise`).

    Raises
    ------
    WaveformError
        For a record too short to denoise, or with too many failed frames.

    Warns
    -----
    DenoiseWarning
        When outliers were repaired or frames dropped (counted in the attributes).
    """
    if method not in DENOISE_METHODS:
        raise ValueError(f"denoise method must be one of {DENOISE_METHODS}, got {method!r}")
    if "x" not in data:
        return data  # a tangent-angle record has no points to denoise
    if method == "none":
        out = data.copy()
        out.attrs = dict(data.attrs) | {"denoise_method": "none"}
        return out
    from .tracking import length_scale_um, tracking_noise

    names = coordinates(data)
    scale = length_scale_um(data, path)
    raw = np.stack([data[k].transpose("time", "point").values for k in names], axis=-1)
    n_time, n, dim = raw.shape
    if n < 5:
        raise WaveformError(f"{path}: denoising needs at least 5 points per frame, got {n} "
                            "(or give --denoise none)")
    raw_lengths = np.linalg.norm(np.diff(raw, axis=1), axis=2).sum(axis=1)
    spacing_um = float(np.median(raw_lengths)) * scale / (n - 1)
    if smoothing is not None:
        return _replay(data, raw, float(smoothing))
    model = tracking_noise_model(raw * scale, spacing_um)
    noise_um = tracking_noise(data, path)
    if noise_um < SMOOTH_RECORD * spacing_um:  # rounding, not data: keep the points
        smooth, lam, weights, error = raw, 0.0, np.ones((n_time, n)), 0.0
        points, lengths = raw.copy(), raw_lengths
        method = (f"none needed: the tracking error ({noise_um:.2g} um) is below "
                  f"{SMOOTH_RECORD:.0%} of the point spacing; points kept")
    else:
        smooth, lam, weights, model, error = _smooth(raw, scale, spacing_um, path)
        if error > MAX_ANGLE_ERROR:
            warnings.warn(f"{path}: the tracking error is large for this point spacing: "
                          f"the tangent angle keeps an error of {error:.3g} rad at the "
                          f"smoothing of least risk (target {MAX_ANGLE_ERROR:g}); the fit "
                          "corrects for the rest (recorded as denoise_angle_error_rad)",
                          DenoiseWarning, stacklevel=2)
        smooth = _pin_origin(smooth, raw)
        points, lengths = _resample(smooth, n)
        method = ("Whittaker smoother of order 3 along the flagellum (point index), the "
                  f"least smoothing with a tangent-angle error of {MAX_ANGLE_ERROR:g} rad "
                  "under the tracking error's spectrum, resampled at equal arclength")
    failed = _failed_frames(points, lengths, n_time, path)
    points[failed] = np.nan
    n_outliers = int((weights == 0).sum())
    if n_outliers or failed.any():
        warnings.warn(f"{path}: denoising repaired {n_outliers} outlier points and dropped "
                      f"{int(failed.sum())} failed frames (recorded as denoise_n_outliers, "
                      "denoise_failed_frames)", DenoiseWarning, stacklevel=2)
    residual = (raw - smooth)[~failed]
    attrs = dict(data.attrs) | {
        "denoise_method": method,
        "denoise_n_outliers": n_outliers,
        "denoise_n_failed_frames": int(failed.sum()),
        "denoise_failed_frames": np.flatnonzero(failed).astype(np.int32),
        "denoise_residual_rms_um": float(np.sqrt(np.mean(np.sum(residual**2, axis=2)))) * scale,
        "denoise_raw_length_um": float(np.median(raw_lengths)) * scale,
        "denoise_length_um": float(np.median(lengths[~failed])) * scale,
        "denoise_point_spacing_um": spacing_um,
        "denoise_angle_error_rad": error,
        "tracking_noise_um": tracking_noise(data, path),
    }
    attrs |= {"denoise_lambda": lam,
              f"denoise_lambda_um{2 * SMOOTHER_ORDER - 1}": lam * spacing_um ** (
                  2 * SMOOTHER_ORDER - 1),
              "denoise_dof": smoother_for(n).dof(lam),
              "tracking_noise_white_um": float(np.sqrt(model["white"])),
              "tracking_noise_step_um": float(np.sqrt(model["step"])),
              "tracking_noise_modes": model["n_modes"],
              "tracking_noise_first_mode": model["first_mode"]}
    out = data.copy()
    for c, name in enumerate(names):
        out[name] = (("time", "point"), points[..., c], dict(data[name].attrs))
    out.attrs = attrs
    return out


def _pin_origin(smooth: np.ndarray, raw: np.ndarray) -> np.ndarray:
    """A junction fixed in every frame (a head-fixed record's origin) stays where it is:
    each smoothed frame is translated back onto it (the shape does not change)."""
    if np.ptp(raw[:, 0], axis=0).max() == 0:
        return smooth - smooth[:, :1] + raw[:, :1]
    return smooth


def _replay(data: xr.Dataset, raw: np.ndarray, lam: float) -> xr.Dataset:
    """The smoother of an earlier run (fixed smoothing, every frame kept); smoothing 0 is
    a record kept as it was."""
    out = data.copy()
    if lam == 0:
        return out
    smooth = np.einsum("ij,tjc->tic", smoother_for(raw.shape[1]).matrix(lam), raw)
    points, _ = _resample(_pin_origin(smooth, raw), raw.shape[1])
    for c, name in enumerate(coordinates(data)):
        out[name] = (("time", "point"), points[..., c], dict(data[name].attrs))
    return out


def _smooth(raw: np.ndarray, scale: float, spacing_um: float, path: object
            ) -> tuple[np.ndarray, float, np.ndarray, dict[str, Any], float]:
    """The smoothing rounds: the error model, the smoothing per coordinate, outliers
    (weight 0, their frames refitted), the error re-estimated on the repaired record.
    Returns (smoothed points, lambda, point weights, the error model, the tangent
    angle's error reached)."""
    n_time, n, _ = raw.shape
    smoother = smoother_for(n)
    c_mat = dct_matrix(n)
    weights = np.ones((n_time, n))
    work = raw
    for _ in range(OUTLIER_ROUNDS + 1):
        model = tracking_noise_model(work * scale, spacing_um)
        cov = c_mat.T @ (model["spectrum"][:, None] / scale**2 * c_mat)
        lam, error = choose_lambda(smoother, work, cov, spacing_um / scale)
        smooth = np.einsum("ij,tjc->tic", smoother.matrix(lam), work)
        for t in np.flatnonzero((weights < 1).any(axis=1)):  # refitted without outliers
            smooth[t] = smoother.weighted(raw[t], weights[t], lam)
        new = _outliers(raw - smooth, weights, OUTLIER_FLOOR * spacing_um / scale)
        if not new.any():
            break
        weights[new] = 0.0
        if np.any(weights.sum(axis=1) < 4):
            raise WaveformError(f"{path}: a frame has fewer than 4 points left after its "
                                "outliers were removed (or give --denoise none)")
        work = np.where(weights[..., None] > 0, raw, smooth)  # repaired, for the noise
    return smooth, lam, weights, model, error


def _outliers(resid: np.ndarray, weights: np.ndarray, floor: float) -> np.ndarray:
    """Points whose residual is improbable (chi-square, :data:`OUTLIER_PROBABILITY`)
    against its point's covariance over frames (the error grows towards the tip and is
    larger along the microscope's axis: neither is stationary nor isotropic), and
    larger than ``floor``; the points already out are not counted again."""
    dim = resid.shape[2]
    kept = np.where((weights > 0)[..., None], resid, np.nan)
    centred = kept - np.nanmean(kept, axis=0)
    count = np.sum(weights > 0, axis=0)[:, None, None]
    cov = np.einsum("tpi,tpj->pij", np.nan_to_num(centred), np.nan_to_num(centred)) / count
    # A floor: a coordinate without error (a planar record's exact x, say) is not one
    # whose every rounding is improbable.
    cov += np.eye(dim) * (1e-6 * np.trace(cov, axis1=1, axis2=2)[:, None, None] + 1e-300)
    d2 = np.einsum("tpi,pij,tpj->tp", resid, np.linalg.inv(cov), resid)
    size = np.sqrt(np.sum(resid**2, axis=2))
    return (d2 > chi2.isf(OUTLIER_PROBABILITY, dim)) & (size > floor) & (weights > 0)


def _failed_frames(points: np.ndarray, lengths: np.ndarray, n_time: int,
                   path: object) -> np.ndarray:
    """Frames whose length departs from the median by over :data:`FAILED_LENGTH`, or
    that jump (:func:`_jumps`); refused when more than :data:`MAX_FAILED_FRACTION`."""
    ok = np.abs(lengths / np.median(lengths) - 1.0) <= FAILED_LENGTH
    failed = ~ok | _jumps(points, ok)
    if failed.mean() > MAX_FAILED_FRACTION:
        raise WaveformError(f"{path}: {int(failed.sum())} of {n_time} frames failed (a "
                            f"length more than {FAILED_LENGTH:.0%} from the median, or a "
                            "jump): not a record of one tracked flagellum")
    return failed
