"""A cell's swimming in 3-D predicted from its beat, and measured from its path (Fig. 17).

The beat comes from a record in the cell's frame (:func:`oddehd.data.frames.body_frame`:
the junction at the origin, x along the head's axis, y and z the head's normal and
binormal) as its mean beat over many beats: a Fourier series in the beat's phase
(:class:`oddehd.filament.swimming3d.PhaseGait`; the phase that of the record's
(q1, q2)), whose rate is exact.  The swimmer is force- and torque-free under one of
:data:`SWIMMING_MODELS`: RFT alone, RFT with the ellipsoidal head, or regularized
Stokeslets on the flagellum and the head's surface.  The twist of a periodic beat is
periodic: it is solved at ``n_phase`` phases of the beat and interpolated by its
Fourier series (exact for a twist with no harmonic above ``n_phase / 2``), and the path
integrated by RK4 (:func:`oddehd.filament.swimming3d.integrate_path`).  The drag ratio
and the Stokeslets' viscosity are the slender-body mapping of the flagellum's length and
radius (:func:`oddehd.filament.units.drag_coefficients`); no viscosity enters the
velocities (every drag is proportional to it).

The measures (:mod:`oddehd.analysis.swimming_measures`) are the same for the prediction
and for a laboratory record's junction path; the predicted roll angle is the body
rotation about x integrated.  Bands: the measured
ones from the spread of the values beat by beat, the predicted ones from the spread of
the predictions of ``n_blocks`` consecutive parts of the record (each its own mean
beat): the mean +- Student's t times the standard error, 95 %.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

import numpy as np
import xarray as xr

from ..filament.head import HUMAN_HEAD_UM, Ellipsoid
from ..filament.hydrodynamics import Filament
from ..filament.swimming3d import PhaseGait, integrate_path, periodic_twist
from .swimming_measures import (MEASURES, band_half_width, beat_measures, measured_swimming,
                                measures)

__all__ = ["SWIMMING_MODELS", "HEAD_POINTS", "N_HARMONICS", "N_PHASE", "record_nodes",
           "cell_filament", "cell_head", "beat_phase", "predicted_swimming",
           "swimming_3d_dataset"]

#: The hydrodynamic models of a 3-D swim: (resistance model, with a head).
SWIMMING_MODELS = {"rft": ("rft", False), "rft_head": ("rft", True),
                   "stokeslets_head": ("stokeslets", True)}
#: Surface points of the Stokeslet head (its drag within 3 % of the exact ellipsoid's).
HEAD_POINTS = 300
#: Harmonics of the mean beat and phases of a beat at which the twist is solved: the
#: swim changes by under 0.5 % from 4 to 6 harmonics and from 32 to 64 phases (a test).
N_HARMONICS, N_PHASE = 4, 32


def record_nodes(record: xr.Dataset) -> tuple[np.ndarray, np.ndarray]:
    """Times (s) and centreline nodes (um) on (time, point, 3) of a 3-D record in the
    cell's frame; frames dropped as failed (NaN) are interpolated in time."""
    if not all(k in record for k in ("x", "y", "z")):
        raise ValueError("3-D swimming needs x, y and z of the centreline")
    nodes = np.stack([record[k].transpose("time", "point").values for k in "xyz"], axis=-1)
    t = np.asarray(record.time.values, dtype=float)
    bad = ~np.isfinite(nodes).all(axis=(1, 2))
    if bad.all() or bad.sum() > len(t) // 2:
        raise ValueError(f"{int(bad.sum())} of {len(t)} frames are missing: too few to swim")
    if bad.any():
        flat = nodes.reshape(len(t), -1)
        for j in range(flat.shape[1]):
            flat[bad, j] = np.interp(t[bad], t[~bad], flat[~bad, j])
        nodes = flat.reshape(nodes.shape)
    return t, nodes


def _length_um(nodes: np.ndarray) -> float:
    return float(np.linalg.norm(np.diff(nodes, axis=1), axis=2).sum(axis=1).mean())


def cell_filament(model: str, nodes_um: np.ndarray, flagellum_radius_um: float,
                  drag_ratio: float | None = None, head_points: int = HEAD_POINTS) -> Filament:
    """The :class:`Filament` of a 3-D swim of a cell's centrelines (in units of its mean
    length): ``model`` from :data:`SWIMMING_MODELS`; ``drag_ratio`` None is the
    slender-body value of the length and radius (RFT); Stokeslets get points no
    further apart than the blob radius along each segment."""
    if model not in SWIMMING_MODELS:
        raise ValueError(f"the swimming model must be one of {tuple(SWIMMING_MODELS)}, "
                         f"got {model!r}")
    from ..filament.units import drag_coefficients

    length = _length_um(nodes_um)
    radius = float(flagellum_radius_um) / length
    n_segments = nodes_um.shape[1] - 1
    # The project's slender-body mapping; the viscosity cancels from the ratio.
    perp, par = drag_coefficients(1.0, length, float(flagellum_radius_um))
    resistance, _ = SWIMMING_MODELS[model]
    if resistance == "rft":
        return Filament(max(n_segments, 3), 1.0, par / perp if drag_ratio is None
                        else float(drag_ratio), filament_radius=radius)
    segment = float(np.linalg.norm(np.diff(nodes_um, axis=1), axis=2).max()) / length
    return Filament(max(n_segments, 3), 1.0, hydrodynamics="stokeslets",
                    filament_radius=radius,
                    points_per_link=max(2, int(np.ceil(segment / radius))),
                    head_points=int(head_points))


def cell_head(length_um: float, axes_um: Sequence[float] = HUMAN_HEAD_UM,
              scale: float = 1.0) -> Ellipsoid:
    """The head behind the junction (along -x), in units of the flagellum length: full
    axes ``axes_um`` times ``scale``, centred ``a1 / 1.1`` behind the junction
    (:mod:`oddehd.filament.head`)."""
    semi = np.asarray(axes_um, dtype=float) / 2 * float(scale) / float(length_um)
    return Ellipsoid((float(semi[0]), float(semi[1]), float(semi[2])),
                     (-float(semi[0]) / 1.1, 0.0, 0.0))


def predicted_swimming(record: xr.Dataset, phase: np.ndarray, model: str, *,
                       flagellum_radius_um: float = 0.25,
                       head_axes_um: Sequence[float] = HUMAN_HEAD_UM, head_scale: float = 1.0,
                       drag_ratio: float | None = None, n_harmonics: int = N_HARMONICS,
                       n_phase: int = N_PHASE, substeps: int = 2,
                       head_points: int = HEAD_POINTS) -> xr.Dataset:
    """The path of a cell from its mean beat, over the record's time.

    Parameters
    ----------
    record : xarray.Dataset
        A 3-D record in the cell's frame (x, y, z in um on time, point; time in s).
    phase : numpy.ndarray
        The beat's phase at each frame (rad, unwrapped; :func:`beat_phase`).
    model : str
        :data:`SWIMMING_MODELS`.
    flagellum_radius_um, head_axes_um, head_scale, drag_ratio, head_points :
        See :func:`cell_filament` and :func:`cell_head`.
    n_harmonics : int
        Harmonics of the mean beat (:meth:`PhaseGait.fit`).
    n_phase : int
        Phases of a beat at which the twist is solved.
    substeps : int
        RK4 steps per frame interval.

    Returns
    -------
    xarray.Dataset
        ``position`` (um, laboratory = the first frame's body frame) and ``roll_angle``
        (rad, the body rotation about x integrated) on the frames; ``beat_frequency``.
    """
    t, nodes = record_nodes(record)
    length = _length_um(nodes)
    filament = cell_filament(model, nodes, flagellum_radius_um, drag_ratio, head_points)
    head = cell_head(length, head_axes_um, head_scale) if SWIMMING_MODELS[model][1] else None
    gait = PhaseGait.fit(t, nodes / length, phase, n_harmonics)
    swim = integrate_path(periodic_twist(filament, gait, head, n_phase), float(t[0]),
                          float(t[-1]), int(substeps) * (len(t) - 1)
                          ).isel(time=slice(None, None, substeps))
    omega_x = swim.angular_velocity.sel(body_axis="x").values
    roll = np.concatenate([[0.0], np.cumsum(np.diff(t) * (omega_x[1:] + omega_x[:-1]) / 2)])
    return xr.Dataset(
        {"position": (("time", "space"), swim.position.values * length,
                      {"long_name": "predicted position of the junction", "units": "um"}),
         "roll_angle": ("time", roll, {"long_name": "predicted roll about the head axis",
                                       "units": "rad"})},
        coords={"time": ("time", t, {"units": "s", "long_name": "time"}),
                "space": swim.space},
        attrs={"flagellum_length_um": length, "drag_ratio": filament.drag_ratio,
               "beat_frequency": gait.frequency})


def beat_phase(record: xr.Dataset, path: object = "record") -> np.ndarray:
    """The beat's phase at each frame of a record in the cell's frame (rad, unwrapped):
    the angle of its (q1, q2) (:func:`oddehd.data.record.checked_basis`)."""
    from ..data.record import N_LINKS, SMOOTHING_DEGREE, checked_basis

    q = checked_basis(record, path, N_LINKS, SMOOTHING_DEGREE, None)[1].q
    return np.unwrap(np.arctan2(q.sel(mode=2).values, q.sel(mode=1).values))


def swimming_3d_dataset(record: xr.Dataset, lab: xr.Dataset | None, *,
                        frame_rate: float, models: Sequence[str] = tuple(SWIMMING_MODELS),
                        head_scales: Sequence[float] = (0.8, 1.0, 1.2), n_blocks: int = 4,
                        flagellum_radius_um: float = 0.25,
                        head_axes_um: Sequence[float] = HUMAN_HEAD_UM,
                        n_harmonics: int = N_HARMONICS, n_phase: int = N_PHASE,
                        substeps: int = 2, head_points: int = HEAD_POINTS,
                        path: object = "record",
                        progress: Callable[[int, int], None] | None = None) -> xr.Dataset:
    """Fig. 17 data: the predicted swimming under each model and head size, against the
    measured (with a laboratory record ``lab`` of the same cell and frames), and what
    moves the prediction.  ``progress(done, total)`` after each swim computed.

    Returns
    -------
    xarray.Dataset
        ``net_progress``, ``path_speed`` (um/s), ``roll_rate`` (Hz) on (``model``,
        ``head_scale``), their beat-to-beat bands ``_low``, ``_high`` on ``model`` (from
        ``n_blocks`` parts of the record, the human head), ``predicted_position`` on
        (``model``, ``time``, ``space``) (the human head), the ``measured_*`` (bands beat by
        beat) and ``sensitivity_*`` of the RFT-with-head prediction on ``change`` (the drag
        ratio 1/2 instead of the slender-body value; every second frame only).
    """
    if 1.0 not in head_scales:
        raise ValueError(f"the head scales must include 1 (the human head), got {head_scales}")
    phase = beat_phase(record, path)
    frequency = float(np.polyfit(record.time.values, phase, 1)[0] / (2 * np.pi))
    window = max(1, int(round(frame_rate / abs(frequency))))
    options: dict[str, Any] = {
        "flagellum_radius_um": flagellum_radius_um, "head_axes_um": head_axes_um,
        "n_harmonics": n_harmonics, "n_phase": n_phase, "substeps": substeps,
        "head_points": head_points}
    runs = sum((len(head_scales) if SWIMMING_MODELS[m][1] else 1) + n_blocks for m in models)
    done = [0]

    def run(rec: xr.Dataset, ph: np.ndarray, model: str, **kw: Any) -> xr.Dataset:
        swim = predicted_swimming(rec, ph, model, **(options | kw))
        done[0] += 1
        if progress is not None:
            progress(done[0], runs + 2)
        return swim

    central = np.full((len(models), len(head_scales), len(MEASURES)), np.nan)
    half = np.full((len(models), len(MEASURES)), np.nan)
    paths = []
    blocks = np.array_split(np.arange(record.sizes["time"]), n_blocks)
    for i, model in enumerate(models):
        has_head = SWIMMING_MODELS[model][1]
        for j, scale in enumerate(head_scales):
            if has_head or scale == 1.0:
                swim = run(record, phase, model, head_scale=scale)
                central[i, j] = list(measures(swim, window).values())
                if scale == 1.0:
                    paths.append(swim.position.values)
        if not has_head:  # no head: the same for every size
            central[i] = central[i, list(head_scales).index(1.0)]
        parts = np.array([list(measures(run(record.isel(time=b), phase[b], model),
                                        window).values()) for b in blocks])
        half[i] = [band_half_width(parts[:, m]) for m in range(len(MEASURES))]
    ds = xr.Dataset(coords={
        "model": ("model", list(models), {"long_name": "hydrodynamic model"}),
        "head_scale": ("head_scale", [float(s) for s in head_scales],
                       {"long_name": "head size / the human head's", "units": "1"}),
        "time": ("time", record.time.values, {"units": "s", "long_name": "time"}),
        "space": ("space", ["x", "y", "z"])})
    at_one = list(head_scales).index(1.0)
    for m, (name, (long, units)) in enumerate(MEASURES.items()):
        ds[name] = (("model", "head_scale"), central[..., m],
                    {"units": units, "long_name": f"predicted {long}"})
        for end, sign in (("low", -1), ("high", 1)):
            ds[f"{name}_{end}"] = ("model", central[:, at_one, m] + sign * half[:, m], {
                "units": units, "long_name": f"predicted {long}, beat-to-beat band {end}"})
    ds["predicted_position"] = (("model", "time", "space"), np.array(paths),
                                {"units": "um", "long_name": "predicted junction path"})
    if lab is not None:
        measured = measured_swimming(lab)
        values = measures(measured, window)
        beats = beat_measures(measured.time.values, measured.position.values,
                              measured.roll_angle.values, frequency, window)
        for name, (long, units) in MEASURES.items():
            ds[f"measured_{name}"] = ((), values[name], {"units": units,
                                                         "long_name": f"measured {long}"})
            for end, sign in (("low", -1), ("high", 1)):
                edge = values[name] + sign * band_half_width(beats[name])
                ds[f"measured_{name}_{end}"] = ((), edge, {
                    "units": units, "long_name": f"measured {long}, beat-to-beat band {end}"})
        ds["measured_position"] = (("time", "space"), measured.position.values,
                                   {"units": "um", "long_name": "measured junction path"})
    reference = "rft_head" if "rft_head" in models else models[0]
    base = central[list(models).index(reference), at_one]
    every_second = slice(None, None, 2)
    changes = {
        "drag ratio 1/2": run(record, phase, reference, drag_ratio=0.5),
        "every second frame": run(record.isel(time=every_second), phase[every_second],
                                  reference)}
    sensitivity = np.array([
        np.array(list(measures(swim, window if k == 0 else max(1, round(window / 2))
                                ).values())) / base - 1
        for k, swim in enumerate(changes.values())])
    ds.coords["change"] = ("change", list(changes), {"long_name": "changed assumption"})
    for m, (name, (long, _)) in enumerate(MEASURES.items()):
        ds[f"sensitivity_{name}"] = ("change", sensitivity[:, m], {
            "units": "1", "long_name": f"relative change of the {reference} {long}"})
    ds.attrs |= {"beat_frequency_hz": frequency, "frame_rate": float(frame_rate),
                 "window_frames": window, "flagellum_radius_um": float(flagellum_radius_um),
                 "flagellum_length_um": float(_length_um(record_nodes(record)[1])),
                 "head_axes_um": [float(a) for a in head_axes_um], "n_blocks": int(n_blocks),
                 "n_harmonics": int(n_harmonics), "n_phase": int(n_phase),
                 "substeps": int(substeps), "head_points": int(head_points),
                 "reference_model": reference}
    return ds
