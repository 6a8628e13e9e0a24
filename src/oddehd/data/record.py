"""A record on its way to the pipeline: as read, denoised along the flagellum
(:mod:`oddehd.data.denoise`), in the cell's frame (:mod:`oddehd.data.frames`), and
checked for what a beat needs on its way to the PCA basis (:func:`waveform_basis`)."""

from __future__ import annotations

import os
import warnings
from typing import Any
from typing import NamedTuple

import numpy as np
import xarray as xr

from .beat import MAX_FREQUENCY_DISAGREEMENT, beat_diagnostics
from .centreline import check_smoothing_degree, data_waveform
from .denoise import denoise_centrelines
from .frames import body_frame
from .loaders import load_waveform
from ..errors import WaveformError, WaveformWarning
from .shape_basis import basis_dataset

__all__ = ["PreparedRecord", "prepare_record", "MIN_TWO_MODE_VARIANCE", "MIN_MOTION",
           "N_LINKS", "SMOOTHING_DEGREE", "cycles_in_record", "waveform_basis",
           "checked_basis", "basis_of_files", "tracked_record", "record_attributes"]


class PreparedRecord(NamedTuple):
    """A record on its way to the pipeline: as read, denoised (in its own frame), and in
    the cell's frame (what the pipeline uses)."""

    data: xr.Dataset
    denoised: xr.Dataset
    record: xr.Dataset


def prepare_record(data: xr.Dataset, *, denoise: str = "spline", frame: str = "auto",
                   path: object = "waveform") -> PreparedRecord:
    """A record as read, denoised and in the cell's frame.

    Parameters
    ----------
    data : xarray.Dataset
        As :func:`oddehd.data.loaders.load_waveform` reads it.
    denoise : {"spline", "none"}
        :func:`oddehd.data.denoise.denoise_centrelines`.
    frame : {"auto", "body", "lab"}
        :func:`oddehd.data.frames.body_frame`.
    path : str
        Named in warnings and errors.

    Returns
    -------
    PreparedRecord
    """
    denoised = denoise_centrelines(data, denoise, path)
    return PreparedRecord(data, denoised, body_frame(denoised, frame, path))


#: Below this fraction of the shape variance in the two leading PCA modes the beat is
#: not a two-mode limit cycle (a warning; the fraction is recorded in the output).
MIN_TWO_MODE_VARIANCE = 0.5
#: Smallest change of a relative angle over the record (rad) that counts as motion.
MIN_MOTION = 1e-9
# The defaults of the functions below, each written once (the command and
# :mod:`oddehd.analysis.records` read them from the signatures).
N_LINKS = 80
SMOOTHING_DEGREE = 5


def cycles_in_record(q: xr.DataArray, time: np.ndarray) -> float:
    """Beat cycles a record covers in the (q1, q2) plane.

    For uniformly sampled time the interval from the last sample back to the first
    counts too (a period sampled with the end point left out is one whole cycle)
    when its phase step is that of one sampling interval: at most 1.5 times the
    larger of the first and last steps of the record.

    Parameters
    ----------
    q : xarray.DataArray
        Apparent coordinates on (``time``, ``mode``).
    time : array_like

    Returns
    -------
    float
    """
    q1, q2 = q.sel(mode=1).values, q.sel(mode=2).values
    ok = np.isfinite(q1) & np.isfinite(q2)  # frames dropped as failed are NaN
    phase = np.unwrap(np.arctan2(q2[ok], q1[ok]))
    time = np.asarray(time, dtype=float)[ok]
    travel = phase[-1] - phase[0]
    turns = abs(travel) / (2 * np.pi)
    dt = np.diff(np.asarray(time, dtype=float))
    if np.allclose(dt, dt.mean(), rtol=1e-6, atol=0):
        closing = np.mod(np.sign(travel) * (phase[0] - phase[-1]), 2 * np.pi)
        steps = np.abs(np.diff(phase))
        if closing <= 1.5 * max(steps[0], steps[-1]):
            turns += closing / (2 * np.pi)
    return float(turns)


def waveform_basis(path: str | os.PathLike[str], *, n_links: int = N_LINKS,
                   frame_rate: float | None = None, cell: int | None = None,
                   smoothing_degree: int = SMOOTHING_DEGREE,
                   plane_angle: float | None = None, denoise: str = "spline",
                   frame: str = "auto") -> xr.Dataset:
    """PCA basis of a user's waveform file, scaled to the data's mean orbit, after the
    checks that a beat needs.

    Parameters
    ----------
    path : str or pathlib.Path
        Waveform file (see :func:`oddehd.data.loaders.load_waveform`).
    n_links : int
    frame_rate, cell :
        For MATLAB files.
    smoothing_degree, plane_angle :
        See :func:`oddehd.data.centreline.data_waveform`.
    denoise, frame :
        See :func:`oddehd.data.record.prepare_record`.

    Returns
    -------
    xarray.Dataset
        As :func:`oddehd.data.shape_basis.basis_dataset`, with ``cycles_in_record``.

    Raises
    ------
    oddehd.errors.WaveformError
        For unusable data: no motion, or a record shorter than one beat cycle.

    Warns
    -----
    oddehd.errors.WaveformWarning
        When the two leading modes hold less than half of the shape variance.
    """
    data = load_waveform(path, frame_rate=frame_rate, cell=cell)
    check_smoothing_degree(data, smoothing_degree, path)
    record = prepare_record(data, denoise=denoise, frame=frame, path=path).record
    return checked_basis(record, path, n_links, smoothing_degree, plane_angle)[1]


def checked_basis(data: xr.Dataset, path: object, n_links: int, smoothing_degree: int | None,
                  plane_angle: float | None) -> tuple[xr.Dataset, xr.Dataset]:
    """(relative angles, basis) of a record already read and prepared
    (:func:`oddehd.data.record.prepare_record`), with :func:`waveform_basis`'s checks and
    warning."""
    sigma = data_waveform(data, n_links, smoothing_degree, plane_angle, path=path)
    _check_motion(sigma, path)
    return sigma, _beat_checked(sigma, basis_dataset(sigma, scale_to_data_orbit=True), path)


def basis_of_files(waveform: xr.Dataset, basis: xr.Dataset, path: object, n_links: int,
                   smoothing_degree: int | None) -> tuple[xr.Dataset, xr.Dataset]:
    """(relative angles, basis) as :func:`checked_basis` makes them, from a waveform
    file's relative angles and its basis file (the workflow's ``waveform.nc`` and
    ``shape_basis.nc``) instead of made again.

    A basis file with W orthonormal is scaled to the data's mean orbit here, as
    :func:`checked_basis` scales it.  The files must be those of the record at ``path``
    with ``n_links`` and ``smoothing_degree``, and the basis that of the waveform; what
    does not match is named in a :class:`oddehd.errors.WaveformError`.
    """
    from ..filament.shape_basis import ShapeBasis

    if "sigma" not in waveform or "q" not in basis:
        raise WaveformError(f"{path}: a waveform file needs 'sigma' and a basis file 'q' "
                            f"(have {sorted(map(str, waveform.data_vars))} and "
                            f"{sorted(map(str, basis.data_vars))})")
    degree = -1 if smoothing_degree is None else int(smoothing_degree)
    wrong = [f"{what} {have} (expected {want})" for what, have, want in (
        ("links", waveform.sizes.get("s", 0) + 1, n_links),
        ("smoothing degree", waveform.attrs.get("smoothing_degree"), degree))
        if have != want]
    if not (np.array_equal(basis.s.values, waveform.s.values)
            and np.array_equal(basis.time.values, waveform.time.values)):
        wrong.append("a basis on another s or time than the waveform's")
    if wrong:
        raise WaveformError(f"{path}: the waveform and basis files are not this record's: "
                            + "; ".join(wrong))
    _check_motion(waveform, path)
    if not basis.attrs.get("scaled_to_data_orbit", 0):
        scaled, radius = ShapeBasis.from_dataset(basis).scaled_to_mean_orbit(basis.q)
        attrs = basis.attrs | {"scaled_to_data_orbit": 1}
        basis = scaled.to_dataset().assign(q=scaled.project(waveform.sigma))
        basis.attrs = attrs | {"mean_orbit_radius": radius}
    return waveform, _beat_checked(waveform, basis.copy(), path)


def _check_motion(sigma: xr.Dataset, path: object) -> None:
    values = sigma.sigma.values
    if float(np.nanmax(np.ptp(values[np.all(np.isfinite(values), axis=1)],
                              axis=0))) <= MIN_MOTION:
        raise WaveformError(f"{path}: no beat: the shape does not change in time")


def _beat_checked(sigma: xr.Dataset, basis: xr.Dataset, path: object) -> xr.Dataset:
    """``basis`` with the beat's diagnostics, after the checks and warnings a beat needs."""
    turns = cycles_in_record(basis.q, sigma.time.values)
    if turns < 1 - 1e-6:
        raise WaveformError(f"{path}: not periodic: the record covers {turns:.2f} of a beat "
                            "cycle in the (q1, q2) plane (need at least one)")
    basis.attrs["cycles_in_record"] = turns
    beat = beat_diagnostics(sigma.sigma, basis)
    basis.attrs |= beat
    if not beat["beat_consistent"]:
        units = basis.attrs["phase_frequency_units"].replace("cycles per s", "Hz")
        warnings.warn(
            f"{path}: the beat frequency is uncertain: the phase of (q1, q2) advances at "
            f"{beat['beat_frequency']:.4g} {units}, the spectrum of q1 peaks at "
            f"{beat['beat_frequency_spectrum']:.4g} {units} (limit "
            f"{MAX_FREQUENCY_DISAGREEMENT:.0%}); the wave travels {beat['wave_direction']} in "
            f"the kymograph, {beat['mode_wave_direction']} by the modes (recorded as "
            "beat_consistent = 0)", WaveformWarning, stacklevel=4)
    fraction = basis.attrs["variance_two_modes"]
    if fraction < MIN_TWO_MODE_VARIANCE:
        warnings.warn(f"{path}: the two leading PCA modes hold only {fraction:.0%} of the "
                      "shape variance: the beat is not a two-mode limit cycle "
                      "(recorded as variance_two_modes)", WaveformWarning, stacklevel=4)
    return basis


def tracked_record(path: object, prepared: PreparedRecord, n_links: int,
                   smoothing_degree: int | None, plane_angle: float | None,
                   seed: int, files: tuple[xr.Dataset, xr.Dataset] | None = None
                   ) -> tuple[xr.Dataset, xr.Dataset, dict[str, Any]]:
    """(basis, relative angles, :func:`oddehd.data.tracking.record_noise`) of a
    :class:`oddehd.data.record.PreparedRecord`; the relative angles and basis from
    ``files`` (waveform and basis file: :func:`basis_of_files`) where given."""
    from .tracking import record_noise

    waveform, basis = (
        checked_basis(prepared.record, path, n_links, smoothing_degree, plane_angle)
        if files is None else basis_of_files(*files, path, n_links, smoothing_degree))
    return basis, waveform, record_noise(
        prepared.data, prepared.denoised, waveform.sigma, basis, smoothing_degree, seed, path,
        prepared.record.attrs.get("frame", "body"),
        waveform.attrs.get("projection_angle_deg", plane_angle))


def record_attributes(record: xr.Dataset) -> dict[str, Any]:
    """The choices made on the way from the file (denoising, frame) as attributes."""
    return {k: v for k, v in record.attrs.items()
            if k.startswith(("denoise_", "frame", "tracking_noise_"))}
