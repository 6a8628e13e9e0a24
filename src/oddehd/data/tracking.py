"""Tracking noise of a centreline record and its image in the shape coordinates.

A tracker's error on each point is, to a good approximation, white: independent
between points and frames, of standard deviation ``s`` per coordinate.  Along a
smooth centreline sampled at spacing ``h``, the fourth difference of the points
``p_{i-2} - 4 p_{i-1} + 6 p_i - 4 p_{i+1} + p_{i+2}`` is the shape's ``h^4 p''''``
(1e-3 um for a sperm flagellum at 0.5 um spacing) plus noise of variance
``70 s^2``: the noise is read off the points alone, at any frame rate.  Its image
in (q1, q2), the covariance ``Lambda`` that the noise fit corrects for
(:func:`oddehd.stochastic.inference.fit_normal_form`), follows by running the
record's own pipeline on the record plus simulated noise of that amplitude
(linear in the noise for errors small beside the beat).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
import numpy.typing as npt
import xarray as xr

from ..filament.kinematics import centreline
from .centreline import data_waveform, relative_angles
from ..filament.shape_basis import ShapeBasis

__all__ = ["LENGTH_UNITS", "length_scale_um", "centreline_length_um", "tracking_noise",
           "simulated_error", "measurement_noise", "shapes_as_centrelines", "record_noise"]

#: Length units of a centreline's ``units`` attribute, in micrometres.  A file
#: without one (MATLAB, CSV, NetCDF without the attribute) is taken to be in um.
LENGTH_UNITS = {"um": 1.0, "µm": 1.0, "micrometre": 1.0, "micrometer": 1.0,
                "micrometres": 1.0, "micrometers": 1.0, "micron": 1.0, "microns": 1.0,
                "m": 1e6, "mm": 1e3, "nm": 1e-3}
#: Variance of the fourth difference of white noise per unit noise variance
#: (1 + 16 + 36 + 16 + 1).
FOURTH_DIFFERENCE_GAIN = 70.0


def _coordinates(data: xr.Dataset) -> list[np.ndarray]:
    return [data[k].transpose("time", "point").values for k in ("x", "y", "z") if k in data]


def length_scale_um(data: xr.Dataset, path: object = "waveform") -> float:
    """Micrometres per unit of a centreline's coordinates (its ``units`` attribute).

    Raises
    ------
    ValueError
        For a tangent-angle record (no length) or a unit that is not a length.
    """
    if "x" not in data:
        raise ValueError(f"{path}: a tangent-angle record has no length unit: give the "
                         "flagellum length (--flagellum-length UM)")
    units = str(data.x.attrs.get("units", "um")).strip()
    if units in ("", "1"):  # the loaders' mark for "no unit in the file": um by contract
        units = "um"
    if units not in LENGTH_UNITS:
        raise ValueError(f"{path}: centreline unit {units!r} is not a length unit the "
                         f"project knows ({', '.join(sorted(LENGTH_UNITS))})")
    return LENGTH_UNITS[units]


def centreline_length_um(data: xr.Dataset, tracking_noise_um: float = 0.0,
                         path: object = "waveform") -> float:
    """The centreline's length, in um: the sum over segments of the root of each
    segment's mean square length over frames (an inextensible flagellum's segments
    keep their length), corrected for the tracking noise, which adds ``2 s^2`` per
    coordinate to it (0.3 um of noise on 41 points of a 46 um flagellum lengthens it
    by 6 % otherwise)."""
    coords = _coordinates(data)
    scale = length_scale_um(data, path)
    bias = 2 * len(coords) * (tracking_noise_um / scale) ** 2
    seg2 = np.asarray(sum(np.diff(c, axis=1) ** 2 for c in coords))
    seg2 = seg2[np.all(np.isfinite(seg2), axis=1)]  # frames dropped as failed are NaN
    return float(np.sqrt(np.maximum(seg2.mean(axis=0) - bias, 0.0)).sum()) * scale


def tracking_noise(data: xr.Dataset, path: object = "waveform") -> float:
    """Standard deviation of the tracking noise on each coordinate of each point, in um.

    Parameters
    ----------
    data : xarray.Dataset
        Centreline ``x, y[, z]`` on (``time``, ``point``), at least 5 points.
    path : str
        Named in errors.

    Returns
    -------
    float
        ``sqrt(mean(fourth difference^2) / 70)`` over points, frames and coordinates:
        an upper bound where the shape itself bends on the scale of four point
        spacings.
    """
    coords = _coordinates(data)
    if coords[0].shape[1] < 5:
        raise ValueError(f"{path}: the tracking noise needs at least 5 points per frame, "
                         f"got {coords[0].shape[1]}")
    d4 = np.concatenate([np.diff(c, n=4, axis=1).ravel() for c in coords])
    return float(np.sqrt(np.mean(d4**2) / FOURTH_DIFFERENCE_GAIN)) * length_scale_um(data, path)


def simulated_error(shape: tuple[int, ...], spectra: npt.ArrayLike,
                    rng: np.random.Generator) -> np.ndarray:
    """Tracking error on ``shape`` = (time, point, coordinate) points, stationary along the
    flagellum with variance ``spectra[c][k]`` on DCT mode ``k`` of coordinate ``c``
    (:func:`oddehd.data.noise_model.error_spectrum`), independent between frames."""
    from scipy.fft import idct

    spectra = np.broadcast_to(np.atleast_2d(np.asarray(spectra, dtype=float)).T,
                              (shape[1], shape[2]))
    modes = np.sqrt(spectra) * rng.standard_normal(shape)
    return idct(modes, type=2, norm="ortho", axis=1)


def measurement_noise(base: xr.Dataset, pipeline: Callable[[xr.Dataset], np.ndarray],
                      spectra: npt.ArrayLike, n_draws: int = 4, seed: int = 0) -> np.ndarray:
    """Covariance ``Lambda`` of the tracking error's image in (q1, q2).

    The record's own pipeline runs again on smooth centrelines ``base`` plus simulated
    error (:func:`simulated_error`); ``Lambda`` is the covariance of the change of
    (q1, q2) over frames and ``n_draws`` draws.  Smooth centrelines, not the record
    itself: error added to already noisy points changes q more than it would change
    the clean shapes (the map is not linear at that level), which would overestimate
    ``Lambda`` several times.

    Parameters
    ----------
    base : xarray.Dataset
        Smooth centrelines ``x, y[, z]`` on (``time``, ``point``): the denoised record,
        or the record's smoothed shapes drawn as centrelines (:func:`shapes_as_centrelines`).
    pipeline : callable
        ``pipeline(centrelines) -> numpy.ndarray (time, 2)``: (q1, q2) of a record as the
        record's own were made.
    spectra : array_like, shape (coordinate, point) or (point,)
        The error's variance on each DCT mode along the flagellum, per coordinate, in the
        units of ``base`` squared (:func:`simulated_error`).
    n_draws : int
    seed : int

    Returns
    -------
    numpy.ndarray, shape (2, 2)
    """
    names = [k for k in ("x", "y", "z") if k in base]
    if not np.any(np.asarray(spectra) > 0):
        return np.zeros((2, 2))
    points = np.stack([base[k].transpose("time", "point").values for k in names], axis=-1)
    clean = pipeline(base)
    rng = np.random.default_rng(seed)
    changes = []
    for _ in range(int(n_draws)):
        noisy = base.copy()
        moved = points + simulated_error(points.shape, spectra, rng)
        for c, name in enumerate(names):
            noisy[name] = (("time", "point"), moved[..., c], dict(base[name].attrs))
        changes.append(pipeline(noisy) - clean)
    dq = np.concatenate(changes)
    dq = dq[np.all(np.isfinite(dq), axis=1)]
    return dq.T @ dq / dq.shape[0]


def shapes_as_centrelines(sigma: xr.DataArray, n_points: int) -> xr.Dataset:
    """The relative angles ``sigma`` drawn as planar centrelines of unit length at
    ``n_points`` equally spaced points (the smooth base of a record that was not
    denoised)."""
    import xarray as xr

    n_links = sigma.sizes["s"] + 1
    nodes = np.stack([centreline(row) for row in sigma.transpose("time", "s").values])
    along = np.linspace(0.0, 1.0, int(n_points))
    grid = np.linspace(0.0, 1.0, n_links + 1)
    x, y = (np.stack([np.interp(along, grid, f[:, k]) for f in nodes]) for k in (0, 1))
    unit = {"units": "1"}
    return xr.Dataset({"x": (("time", "point"), x, unit), "y": (("time", "point"), y, unit)},
                      coords={"time": sigma.time})


def record_noise(data: xr.Dataset, denoised: xr.Dataset, sigma: xr.DataArray,
                 basis: ShapeBasis | xr.Dataset, smoothing_degree: int | None = None,
                 seed: int = 0, path: object = "waveform", frame: str = "body",
                 plane_angle: float | None = None) -> dict[str, Any]:
    """Tracking noise of a record, its length, and the noise's image in (q1, q2).

    Parameters
    ----------
    data : xarray.Dataset
        The record as read (:func:`oddehd.data.loaders.load_waveform`).
    denoised : xarray.Dataset
        The record denoised (:func:`oddehd.data.denoise.denoise_centrelines`), in the frame
        it was recorded in; for a record smoothed there its attributes hold the error
        model and the smoothing, replayed on simulated error.
    sigma : xarray.DataArray
        Its relative angles (:func:`oddehd.data.centreline.data_waveform`).
    basis : ShapeBasis or xarray.Dataset
        Their shape basis (a basis file's Dataset is read by
        :meth:`ShapeBasis.from_dataset`).
    smoothing_degree : int, optional
    seed : int
    path : str
        Named in errors.
    frame : {"body", "lab"}
        The record's frame as found (:func:`oddehd.data.frames.body_frame`).
    plane_angle : float, optional
        The projection plane of a 3-D record, degrees (as ``sigma`` was made: the
        waveform's ``projection_angle_deg``).

    Returns
    -------
    dict
        ``tracking_noise_um``, ``flagellum_length_um`` (None for a tangent-angle
        record, which has no length) and ``measurement_noise`` (2 x 2, or None for a
        tangent-angle record, whose noise cannot be read off).
    """
    if "x" not in data:
        return {"tracking_noise_um": None, "flagellum_length_um": None,
                "measurement_noise": None}
    n_links = sigma.sizes["s"] + 1
    shape_basis = ShapeBasis.from_dataset(basis)
    scale = length_scale_um(data, path)
    attrs = denoised.attrs
    if attrs.get("denoise_lambda", 0) > 0:  # denoised: replay its pipeline
        from .denoise import denoise_centrelines
        from .noise_model import error_spectrum
        from .frames import body_frame

        noise_um = attrs["tracking_noise_um"]
        length = centreline_length_um(denoised, 0.0, path)
        white, step = ((attrs[f"tracking_noise_{part}_um"] / scale) ** 2
                       for part in ("white", "step"))
        spectra = error_spectrum(white, step, data.sizes["point"],
                                 attrs["tracking_noise_first_mode"])
        smoothing = attrs["denoise_lambda"]
        ok = ~np.isin(np.arange(data.sizes["time"]), attrs["denoise_failed_frames"])
        base = denoised.isel(time=ok)  # the head's orientation comes along

        def pipeline(points: xr.Dataset) -> np.ndarray:
            replayed = denoise_centrelines(points, "spline", path, smoothing=smoothing)
            moved = body_frame(replayed, frame, path)
            angles = data_waveform(moved, n_links, smoothing_degree, plane_angle,
                                   path=path).sigma
            return shape_basis.project(angles).isel(mode=[0, 1]).values
    else:
        noise_um = tracking_noise(data, path)
        length = centreline_length_um(data, noise_um, path)
        spectra = np.full(data.sizes["point"], (noise_um / length) ** 2)  # white
        base = shapes_as_centrelines(sigma, data.sizes["point"])

        def pipeline(points: xr.Dataset) -> np.ndarray:
            angles = relative_angles(points.x.values, points.y.values, n_links,
                                     points.time.values, smoothing_degree)
            return shape_basis.project(angles).isel(mode=[0, 1]).values
    lam = measurement_noise(base, pipeline, spectra, seed=seed)
    return {"tracking_noise_um": noise_um, "flagellum_length_um": length,
            "measurement_noise": lam}
