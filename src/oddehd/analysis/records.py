"""From a waveform file to the library's inputs and results: the functions behind the
``oddehd`` command, for Python users and the workflow's scripts.

A record is read (:func:`oddehd.data.loaders.load_waveform`), denoised along the
flagellum (:func:`oddehd.data.denoise.denoise_centrelines`), brought into the cell's
frame (:func:`oddehd.data.frames.body_frame`), checked for what a beat needs, turned
into its PCA basis (:func:`oddehd.data.record.waveform_basis`), and handed to the physics:
the modulus with assumed constants (:func:`modulus_from_file`, the paper's Fig. 8), the
noisy limit cycle fitted to it (:func:`noise_from_file`, Fig. 13), and the modulus in
physical units from the record alone (:func:`modulus_from_data_file`, Fig. 15).  No
argument parsing and no plotting here (the command, :mod:`oddehd.cli`, adds those).
"""

from __future__ import annotations


import os
from collections.abc import Callable, Sequence

import numpy as np
import xarray as xr

from ..data.centreline import check_smoothing_degree, data_waveform
from ..filament.head import HUMAN_HEAD_UM
from ..data.loaders import GIVE_FRAME_RATE, load_waveform
from ..errors import WaveformError
from ..data.record import (N_LINKS, SMOOTHING_DEGREE, prepare_record, record_attributes,
                           tracked_record, waveform_basis)
from ..filament.elasticity import MIN_PHASE_FRACTION
from ..filament.hydrodynamics import Filament
from ..stochastic.normal_form import NormalForm
from ..stochastic.trajectory import check_time
from .config import N_NU_HAT, NU_HAT_MAX_OVER_2PI, nu_hat_grid
from .models import modulus_dataset
from .modulus_from_data import N_DRAWS

__all__ = ["KD", "N_PHASE", "modulus_from_file",
           "modulus_from_data_file", "noise_from_file", "swimming_from_file"]

# The defaults of the functions below, each written once (the command reads them from
# the signatures; the record's own, N_LINKS and SMOOTHING_DEGREE, are in
# oddehd.data.record, the nu_hat grid's in oddehd.analysis.config).
KD = 0.1
N_PHASE = 64


def modulus_from_file(path: str | os.PathLike[str], *, n_links: int = N_LINKS,
                      sperm_number: float = 3.0, drag_ratio: float = 0.5, clamped: bool = False,
                      kd: float = KD, frame_rate: float | None = None, cell: int | None = None,
                      smoothing_degree: int = SMOOTHING_DEGREE,
                      plane_angle: float | None = None, n_phase: int = N_PHASE,
                      nu_hat_max_over_2pi: float = NU_HAT_MAX_OVER_2PI, n_nu_hat: int = N_NU_HAT,
                      progress: Callable[[int, int], None] | None = None,
                      min_phase_fraction: float = MIN_PHASE_FRACTION, denoise: str = "spline",
                      frame: str = "auto") -> xr.Dataset:
    """Odd-bending modulus on the limit cycle of a user's waveform file.

    The limit cycle is the unit circle of the PCA plane scaled to the data's mean
    orbit, with ke = -1, ko = 1, kn = 1, kno = 0 and the given ``kd`` (paper Sec. V.D).

    Parameters
    ----------
    path : str or pathlib.Path
        Waveform file (see :func:`oddehd.data.loaders.load_waveform`).
    n_links, sperm_number, drag_ratio, clamped :
        The N-link filament.
    kd : float
        Damping of the modes outside the (q1, q2) plane.
    frame_rate, cell :
        For MATLAB files.
    smoothing_degree, plane_angle :
        See :func:`oddehd.data.centreline.data_waveform`.
    n_phase, nu_hat_max_over_2pi, n_nu_hat :
        Phase samples and the nu_hat grid.
    progress : callable, optional
        ``progress(done, total)`` after each phase sample.
    min_phase_fraction : float
        See :func:`oddehd.filament.elasticity.modulus_on_circles`.
    denoise, frame :
        See :func:`oddehd.data.record.prepare_record`.

    Returns
    -------
    xarray.Dataset
        ``modulus_real``, ``modulus_imag`` on (``r``, ``nu_hat``) and the basis
        diagnostics (``variance_two_modes``, ``phase_frequency``) as attributes.

    Raises
    ------
    oddehd.errors.WaveformError
        For unusable data (:func:`oddehd.data.record.waveform_basis`).
    """
    basis = waveform_basis(path, n_links=n_links, frame_rate=frame_rate, cell=cell,
                           smoothing_degree=smoothing_degree, plane_angle=plane_angle,
                           denoise=denoise, frame=frame)
    ds = modulus_dataset(
        basis, Filament(n_links, sperm_number, drag_ratio),
        NormalForm(ke=-1.0, ko=1.0, kn=1.0, kno=0.0, kd=kd), radii_over_limit_cycle=[1.0],
        n_phase=n_phase,
        nu_hat=nu_hat_grid(nu_hat_max_over_2pi, n_nu_hat), clamped=clamped, progress=progress,
        min_phase_fraction=min_phase_fraction,
    )
    ds.attrs |= basis.attrs
    return ds


def modulus_from_data_file(path: str | os.PathLike[str], *, viscosity_pa_s: float,
                           flagellum_radius_um: float = 0.25,
                           flagellum_length_um: float | None = None,
                           noise: str = "multiplicative", estimator: str = "parametric",
                           n_bootstrap: int = 40, block_beats: float = 2.0, kd: float = KD,
                           n_links: int = N_LINKS, frame_rate: float | None = None,
                           cell: int | None = None, smoothing_degree: int = SMOOTHING_DEGREE,
                           plane_angle: float | None = None, n_phase: int = N_PHASE,
                           nu_hat_max_over_2pi: float = NU_HAT_MAX_OVER_2PI,
                           n_nu_hat: int = N_NU_HAT, n_draws: int = N_DRAWS, seed: int = 0,
                           progress: Callable[[int, int], None] | None = None,
                           denoise: str = "spline", frame: str = "auto",
                           waveform: xr.Dataset | None = None,
                           basis: xr.Dataset | None = None) -> xr.Dataset:
    """Odd-bending modulus in pN um^2 of a waveform file from the record alone.

    The normal form is fitted to the record's (q1, q2) (with the tracking noise,
    estimated from the points, corrected for), and the modulus on its limit cycle is
    computed in physical units with 95 % bands
    (:func:`oddehd.analysis.modulus_from_data.modulus_from_data`), one of them the
    change with a smoothing of two more degrees.

    Parameters
    ----------
    path : str or pathlib.Path
        Waveform file (:func:`oddehd.data.loaders.load_waveform`); centrelines in
        um unless their ``units`` attribute says otherwise, time in s.
    viscosity_pa_s : float
    flagellum_radius_um : float
    flagellum_length_um : float, optional
        Default: measured from the centrelines (required for a tangent-angle record).
    noise, estimator, n_bootstrap, block_beats, kd, n_draws, seed :
        See :func:`oddehd.analysis.modulus_from_data.modulus_from_data`.
    n_links, frame_rate, cell, smoothing_degree, plane_angle, denoise, frame :
        As :func:`oddehd.data.record.waveform_basis`.
    n_phase, nu_hat_max_over_2pi, n_nu_hat :
        Phase samples and the nu_hat grid.
    progress : callable, optional
        ``progress(done, total)`` after each bootstrap replicate.
    waveform, basis : xarray.Dataset, optional
        The record's relative angles and their basis, already made with these settings
        (the workflow's ``waveform.nc`` and ``shape_basis.nc``), both or neither:
        read instead of made again (:func:`oddehd.data.record.basis_of_files`).

    Returns
    -------
    xarray.Dataset
    """
    from ..data.tracking import length_scale_um

    if (waveform is None) != (basis is None):
        raise ValueError("give both the waveform and its basis, or neither")
    from .modulus_from_data import modulus_from_data

    data = load_waveform(path, frame_rate=frame_rate, cell=cell)
    units = data.time.attrs.get("units")
    if units != "s":
        raise WaveformError(f"{path}: the time is not in seconds "
                            f"({f'units {units!r}' if units else 'no units'}): "
                            f"{GIVE_FRAME_RATE}, or a time coordinate in s; the fitted rates "
                            "need it")
    if "x" in data:
        length_scale_um(data, path)  # a unit that is not a length fails here
    elif flagellum_length_um is None:
        raise WaveformError(f"{path}: a tangent-angle record has no length unit: give the "
                            "flagellum length (--flagellum-length UM)")
    check_smoothing_degree(data, smoothing_degree, path, also_two_more=True)
    prepared = prepare_record(data, denoise=denoise, frame=frame, path=path)
    files = None if waveform is None or basis is None else (waveform, basis)
    basis, waveform, tracking = tracked_record(path, prepared, n_links, smoothing_degree,
                                               plane_angle, seed, files)
    if flagellum_length_um is None:
        flagellum_length_um = tracking["flagellum_length_um"]
    lam = tracking["measurement_noise"]
    alternative = None
    if smoothing_degree is not None:  # the smoothing's systematic error: two degrees more
        alternative = data_waveform(prepared.record, n_links, smoothing_degree + 2,
                                    basis.attrs.get("waveform_projection_angle_deg",
                                                    plane_angle)).sigma
    ds = modulus_from_data(
        waveform.sigma, viscosity_pa_s=viscosity_pa_s, flagellum_length_um=flagellum_length_um,
        flagellum_radius_um=flagellum_radius_um, noise=noise, estimator=estimator, kd=kd,
        measurement_noise=lam, n_phase=n_phase,
        nu_hat=nu_hat_grid(nu_hat_max_over_2pi, n_nu_hat), n_draws=n_draws,
        n_bootstrap=n_bootstrap, block_beats=block_beats, seed=seed, alternative=alternative,
        progress=progress)
    ds.attrs["smoothing_degree"] = -1 if smoothing_degree is None else int(smoothing_degree)
    if alternative is not None:
        ds.attrs["alternative_smoothing_degree"] = int(smoothing_degree) + 2
    ds.attrs["tracking_noise_um"] = (np.nan if tracking["tracking_noise_um"] is None
                                     else tracking["tracking_noise_um"])
    ds.attrs["variance_two_modes"] = basis.attrs["variance_two_modes"]
    ds.attrs |= record_attributes(prepared.record)
    return ds


def noise_from_file(path: str | os.PathLike[str], *,
                    noise: str | Sequence[str] = ("additive", "multiplicative"),
                    estimator: str | Sequence[str] = ("linear", "parametric"),
                    select_model: bool = True, n_links: int = N_LINKS,
                    frame_rate: float | None = None, cell: int | None = None,
                    smoothing_degree: int = SMOOTHING_DEGREE, plane_angle: float | None = None,
                    denoise: str = "spline", frame: str = "auto") -> xr.Dataset:
    """The noisy limit cycle inferred from a trajectory or waveform file (Fig. 13 data).

    For a centreline record the tracking noise is estimated from the points and the
    fit corrected for it (:func:`oddehd.data.tracking.record_noise`); a trajectory
    file's q is taken as exact.

    Parameters
    ----------
    path : str or pathlib.Path
        A NetCDF file with ``q`` on (``time``, ``mode``) and a ``time`` coordinate
        (such as the workflow's ``shape_basis.nc``), or any waveform file that
        :func:`modulus_from_file` reads (its PCA as there:
        :func:`oddehd.data.record.waveform_basis`).
    noise, estimator, select_model :
        See :func:`oddehd.stochastic.inference.fit_normal_form`.
    n_links, frame_rate, cell, smoothing_degree, plane_angle, denoise, frame :
        For waveform files, as :func:`oddehd.data.record.waveform_basis`.

    Returns
    -------
    xarray.Dataset
        :func:`oddehd.analysis.noise_fit.noise_fit_dataset`.
    """
    from ..data.loaders import is_trajectory_file, load_trajectory
    from ..errors import MissingVariableError
    from ..errors import InferenceError
    from .noise_fit import noise_fit_dataset

    tracking = {"tracking_noise_um": None, "measurement_noise": None}
    attrs = {}
    if is_trajectory_file(path):
        q = load_trajectory(path)
    else:
        try:
            data = load_waveform(path, frame_rate=frame_rate, cell=cell)
            check_smoothing_degree(data, smoothing_degree, path)
            prepared = prepare_record(data, denoise=denoise, frame=frame, path=path)
            basis, _, tracking = tracked_record(path, prepared, n_links, smoothing_degree,
                                                plane_angle, 0)
            attrs = record_attributes(prepared.record)
        except MissingVariableError as err:
            raise MissingVariableError(f"{err}; or a trajectory 'q' on (time, mode)") from None
        q = basis.q
        check_time(q.time.values, path, q.time.attrs.get("units", ""), uniform=True)
    try:
        ds = noise_fit_dataset(q, noise, estimator, select_model,
                               measurement_noise=tracking["measurement_noise"])
    except InferenceError as err:
        raise InferenceError(f"{path}: {err}") from err
    if tracking["tracking_noise_um"] is not None:
        ds.attrs["tracking_noise_um"] = tracking["tracking_noise_um"]
    ds.attrs |= attrs
    return ds


def swimming_from_file(path: str | os.PathLike[str], *,
                       models: Sequence[str] = ("rft", "rft_head", "stokeslets_head"),
                       head_scale: float = 1.0, flagellum_radius_um: float = 0.25,
                       n_blocks: int = 4, frame_rate: float | None = None,
                       cell: int | None = None, denoise: str = "spline", frame: str = "auto",
                       progress: Callable[[int, int], None] | None = None) -> xr.Dataset:
    """A 3-D record's swimming predicted from its beat, and measured where the record is in
    the laboratory.

    :func:`oddehd.analysis.swimming_3d.swimming_3d_dataset` of the record.  A record in
    the cell's frame gives the beat, and the prediction only; a laboratory-frame record
    is brought into the cell's frame (:func:`oddehd.data.frames.body_frame`) for the
    beat, and its junction's path and head roll are the measured ones.

    Parameters
    ----------
    path : str or pathlib.Path
        A 3-D centreline record (:func:`oddehd.data.loaders.load_waveform`), time in s.
    models : sequence of str
        :data:`oddehd.analysis.swimming_3d.SWIMMING_MODELS`.
    head_scale : float
        The head's size over the human head's
        (:data:`oddehd.filament.head.HUMAN_HEAD_UM`); the bands take it times 0.8 and 1.2.
    flagellum_radius_um, n_blocks :
        See :func:`oddehd.analysis.swimming_3d.swimming_3d_dataset`.
    frame_rate, cell, denoise, frame :
        As :func:`oddehd.data.record.waveform_basis`.
    progress : callable, optional
        ``progress(done, total)`` after each swim computed.

    Returns
    -------
    xarray.Dataset
    """
    from ..data.tracking import length_scale_um
    from .swimming_3d import swimming_3d_dataset

    data = load_waveform(path, frame_rate=frame_rate, cell=cell)
    if not all(k in data for k in ("x", "y", "z")):
        raise WaveformError(f"{path}: 3-D swimming needs the centrelines' x, y and z")
    if data.time.attrs.get("units") != "s":
        raise WaveformError(f"{path}: the time is not in seconds: {GIVE_FRAME_RATE}, or a "
                            "time coordinate in s")
    scale = length_scale_um(data, path)
    prepared = prepare_record(data, denoise=denoise, frame=frame, path=path)

    def in_um(ds: xr.Dataset) -> xr.Dataset:
        return ds.assign({k: ds[k] * scale for k in ("x", "y", "z")})

    lab = None
    if prepared.record.attrs.get("frame") == "lab":
        lab = in_um(prepared.denoised)
    frames_per_s = float(1 / np.diff(data.time.values).mean())
    try:
        ds = swimming_3d_dataset(in_um(prepared.record), lab, frame_rate=frames_per_s,
                                 models=models, head_scales=(0.8, 1.0, 1.2),
                                 n_blocks=n_blocks, flagellum_radius_um=flagellum_radius_um,
                                 head_axes_um=[a * head_scale for a in HUMAN_HEAD_UM],
                                 path=path, progress=progress)
    except ValueError as err:
        raise WaveformError(f"{path}: {err}") from err
    ds.attrs |= record_attributes(prepared.record) | {"head_size_scale": float(head_scale),
                                                      "source_file": str(path)}
    return ds
