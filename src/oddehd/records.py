"""From a waveform file to the library's inputs and results: the functions behind the
``oddehd`` command, for Python users and the workflow's scripts.

A record is read (:func:`oddehd.data.loaders.load_waveform`), denoised along the
flagellum (:func:`oddehd.data.denoise.denoise_centrelines`), brought into the cell's
frame (:func:`oddehd.data.frames.body_frame`), checked for what a beat needs, turned
into its PCA basis (:func:`waveform_basis`), and handed to the physics:
the modulus with assumed constants (:func:`modulus_from_file`, the paper's Fig. 8), the
noisy limit cycle fitted to it (:func:`noise_from_file`, Fig. 13), and the modulus in
physical units from the record alone (:func:`modulus_from_data_file`, Fig. 15).  No
argument parsing and no plotting here (the command, :mod:`oddehd.cli`, adds those).
"""

from __future__ import annotations

import warnings

import numpy as np

from .data.beat import MAX_FREQUENCY_DISAGREEMENT, beat_diagnostics
from .data.centreline import data_waveform
from .data.loaders import GIVE_FRAME_RATE, WaveformError, WaveformWarning, load_waveform
from .data.record import prepare_record
from .data.shape_basis import basis_dataset
from .filament.elasticity import MIN_PHASE_FRACTION
from .figures.config import nu_hat_grid
from .figures.models import modulus_dataset
from .figures.modulus_from_data import N_DRAWS
from .filament.hydrodynamics import Filament
from .stochastic.normal_form import NormalForm
from .stochastic.trajectory import check_time

__all__ = ["MIN_TWO_MODE_VARIANCE", "MIN_MOTION", "cycles_in_record", "waveform_basis",
           "checked_basis",
           "modulus_from_file", "tracked_record", "modulus_from_data_file",
           "noise_from_file"]

#: Below this fraction of the shape variance in the two leading PCA modes the beat is
#: not a two-mode limit cycle (a warning; the fraction is recorded in the output).
MIN_TWO_MODE_VARIANCE = 0.5
#: Smallest change of a relative angle over the record (rad) that counts as motion.
MIN_MOTION = 1e-9
# The defaults of the functions below, each written once (the command reads them from
# the signatures).
N_LINKS = 80
SMOOTHING_DEGREE = 5
KD = 0.1
N_PHASE = 64
NU_HAT_MAX_OVER_2PI = 4.0
N_NU_HAT = 321


def cycles_in_record(q, time):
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


def waveform_basis(path, *, n_links=N_LINKS, frame_rate=None, cell=None,
                   smoothing_degree=SMOOTHING_DEGREE, plane_angle=None, denoise="spline",
                   frame="auto"):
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
    oddehd.data.loaders.WaveformError
        For unusable data: no motion, or a record shorter than one beat cycle.

    Warns
    -----
    oddehd.data.loaders.WaveformWarning
        When the two leading modes hold less than half of the shape variance.
    """
    data = load_waveform(path, frame_rate=frame_rate, cell=cell)
    record = prepare_record(data, denoise=denoise, frame=frame, path=path).record
    return checked_basis(record, path, n_links, smoothing_degree, plane_angle)[1]


def checked_basis(data, path, n_links, smoothing_degree, plane_angle):
    """(relative angles, basis) of a record already read and prepared
    (:func:`oddehd.data.record.prepare_record`), with :func:`waveform_basis`'s checks and
    warning."""
    sigma = data_waveform(data, n_links, smoothing_degree, plane_angle)
    if float(np.nanmax(np.ptp(sigma.sigma.values[np.all(np.isfinite(sigma.sigma.values), axis=1)],
                               axis=0))) <= MIN_MOTION:
        raise WaveformError(f"{path}: no beat: the shape does not change in time")
    basis = basis_dataset(sigma, scale_to_data_orbit=True)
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
            "beat_consistent = 0)", WaveformWarning, stacklevel=3)
    fraction = basis.attrs["variance_two_modes"]
    if fraction < MIN_TWO_MODE_VARIANCE:
        warnings.warn(f"{path}: the two leading PCA modes hold only {fraction:.0%} of the "
                      "shape variance: the beat is not a two-mode limit cycle "
                      "(recorded as variance_two_modes)", WaveformWarning, stacklevel=3)
    return sigma, basis


def modulus_from_file(path, *, n_links=N_LINKS, sperm_number=3.0, drag_ratio=0.5, clamped=False,
                      kd=KD, frame_rate=None, cell=None, smoothing_degree=SMOOTHING_DEGREE,
                      plane_angle=None, n_phase=N_PHASE, nu_hat_max_over_2pi=NU_HAT_MAX_OVER_2PI,
                      n_nu_hat=N_NU_HAT, progress=None, min_phase_fraction=MIN_PHASE_FRACTION,
                      denoise="spline", frame="auto"):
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
    oddehd.data.loaders.WaveformError
        For unusable data (:func:`waveform_basis`).
    """
    basis = waveform_basis(path, n_links=n_links, frame_rate=frame_rate, cell=cell,
                           smoothing_degree=smoothing_degree, plane_angle=plane_angle,
                           denoise=denoise, frame=frame)
    ds = modulus_dataset(
        basis, Filament(n_links, sperm_number, drag_ratio),
        NormalForm(ke=-1.0, ko=1.0, kn=1.0, kno=0.0, kd=kd), radii=[1.0], n_phase=n_phase,
        nu_hat=nu_hat_grid(nu_hat_max_over_2pi, n_nu_hat), clamped=clamped, progress=progress,
        min_phase_fraction=min_phase_fraction,
    )
    ds.attrs |= basis.attrs
    return ds


def tracked_record(path, prepared, n_links, smoothing_degree, plane_angle, seed):
    """(basis, relative angles, :func:`oddehd.data.tracking.record_noise`) of a
    :class:`oddehd.data.record.PreparedRecord`."""
    from .data.tracking import record_noise

    waveform, basis = checked_basis(prepared.record, path, n_links, smoothing_degree,
                                    plane_angle)
    return basis, waveform, record_noise(
        prepared.data, prepared.denoised, waveform.sigma, basis, smoothing_degree, seed, path,
        prepared.record.attrs.get("frame", "body"),
        waveform.attrs.get("projection_angle_deg", plane_angle))


def modulus_from_data_file(path, *, viscosity_pa_s, flagellum_radius_um=0.25,
                           flagellum_length_um=None, noise="multiplicative",
                           estimator="parametric", n_bootstrap=40, block_beats=2.0, kd=KD,
                           n_links=N_LINKS, frame_rate=None, cell=None,
                           smoothing_degree=SMOOTHING_DEGREE, plane_angle=None, n_phase=N_PHASE,
                           nu_hat_max_over_2pi=NU_HAT_MAX_OVER_2PI, n_nu_hat=N_NU_HAT,
                           n_draws=N_DRAWS, seed=0, progress=None, denoise="spline", frame="auto"):
    """Odd-bending modulus in pN um^2 of a waveform file from the record alone.

    The normal form is fitted to the record's (q1, q2) (with the tracking noise,
    estimated from the points, corrected for), and the modulus on its limit cycle is
    computed in physical units with 95 % bands
    (:func:`oddehd.figures.modulus_from_data.modulus_from_data`), one of them the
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
        See :func:`oddehd.figures.modulus_from_data.modulus_from_data`.
    n_links, frame_rate, cell, smoothing_degree, plane_angle, denoise, frame :
        As :func:`waveform_basis`.
    n_phase, nu_hat_max_over_2pi, n_nu_hat :
        Phase samples and the nu_hat grid.
    progress : callable, optional
        ``progress(done, total)`` after each bootstrap replicate.

    Returns
    -------
    xarray.Dataset
    """
    from .data.tracking import length_scale_um
    from .figures.modulus_from_data import modulus_from_data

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
    prepared = prepare_record(data, denoise=denoise, frame=frame, path=path)
    basis, waveform, tracking = tracked_record(path, prepared, n_links, smoothing_degree,
                                               plane_angle, seed)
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


def record_attributes(record):
    """The choices made on the way from the file (denoising, frame) as attributes."""
    return {k: v for k, v in record.attrs.items()
            if k.startswith(("denoise_", "frame", "tracking_noise_"))}


def noise_from_file(path, *, noise=("additive", "multiplicative"),
                    estimator=("linear", "parametric"), select_model=True, n_links=N_LINKS,
                    frame_rate=None, cell=None, smoothing_degree=SMOOTHING_DEGREE,
                    plane_angle=None, denoise="spline", frame="auto"):
    """The noisy limit cycle inferred from a trajectory or waveform file (Fig. 13 data).

    For a centreline record the tracking noise is estimated from the points and the
    fit corrected for it (:func:`oddehd.data.tracking.record_noise`); a trajectory
    file's q is taken as exact.

    Parameters
    ----------
    path : str or pathlib.Path
        A NetCDF file with ``q`` on (``time``, ``mode``) and a ``time`` coordinate
        (such as the workflow's ``shape_basis.nc``), or any waveform file that
        :func:`modulus_from_file` reads (its PCA as there: :func:`waveform_basis`).
    noise, estimator, select_model :
        See :func:`oddehd.stochastic.inference.fit_normal_form`.
    n_links, frame_rate, cell, smoothing_degree, plane_angle, denoise, frame :
        For waveform files, as :func:`waveform_basis`.

    Returns
    -------
    xarray.Dataset
        :func:`oddehd.figures.noise_fit.noise_fit_dataset`.
    """
    from .data.loaders import MissingVariableError, is_trajectory_file, load_trajectory
    from .stochastic.inference import InferenceError
    from .figures.noise_fit import noise_fit_dataset

    tracking = {"tracking_noise_um": None, "measurement_noise": None}
    attrs = {}
    if is_trajectory_file(path):
        q = load_trajectory(path)
    else:
        try:
            data = load_waveform(path, frame_rate=frame_rate, cell=cell)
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
