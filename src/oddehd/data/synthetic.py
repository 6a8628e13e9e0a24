"""Synthetic microscopy of a noisy beat with known constants (the twin of real records).

A record is made as a microscope and a tracker would make it.  The flagellum's
curvature is a mean shape plus two smooth modes,

    kappa(s, t) = kappa0 + A [q1(t) cos(nu s) + q2(t) sin(nu s)],   s in [0, 1],

whose amplitudes follow the stochastic normal form (:func:`oddehd.stochastic.sde.trajectories`,
integrated finely between frames).  Each frame's centreline is integrated from the
tangent angle on a fine grid, sampled at ``n_points`` equally spaced points of a
flagellum of ``length_um``, at the frame rate, and Gaussian tracking noise is added
to every coordinate.  The truth (constants, noise, shape basis) is kept, so that a
test can check that the pipeline recovers it: :func:`true_basis` is the exact shape
basis of the N-link filament that the pipeline fits to such a record.

A tracker's other errors (:class:`TrackerErrors`): error correlated along the
flagellum (exponentially, over ``correlation_um``), growing towards the tip and larger
along the microscope's axis (z), outlier points, unevenly spaced points, failed
frames (the distal part lost).  A moving frame (:class:`LabMotion`): the cell swims
head first along a turning path and rolls about its axis (with a wobble at the beat),
seen in three dimensions from the laboratory, with the head's orientation recorded
(vectors, or the roll angle) or not.  :func:`public_record_twin` makes a record at the
public cell's conditions (100 points on 46 um, 90 fps, 272 frames, its raw record's
measured error).
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np
import xarray as xr

from ..stochastic.noise import NoisyLimitCycle
from ..stochastic.normal_form import NormalForm
from ..stochastic.sde import trajectories
from .synthetic_errors import (LabMotion, TrackerErrors, arclengths, correlated_noise, grown,
                               lab_rotations)
from .waveforms import shape_dataarray

# TrackerErrors and LabMotion are microscopy_record's arguments: importable from here too.
__all__ = ["FINE_POINTS", "TangentShape", "microscopy_record", "public_record_twin",
           "true_basis", "TrackerErrors", "LabMotion"]


#: Points of the fine grid on which each centreline is integrated.
FINE_POINTS = 4001


class TangentShape(NamedTuple):
    """A beat's tangent angle ``psi(s) = mean(s) + q1 modes[0](s) + q2 modes[1](s)`` on a
    grid of ``s`` in [0, 1] (``psi(0) = 0``), read between the grid's points by a cubic
    spline: the twin of a cell whose beat is not one travelling wave
    (:meth:`of_basis`)."""

    s: np.ndarray
    mean: np.ndarray
    modes: np.ndarray  # (2, len(s))

    def __call__(self, s: np.ndarray, q: np.ndarray) -> np.ndarray:
        """psi on ``s`` for each row of ``q`` (frame, 2)."""
        from scipy.interpolate import CubicSpline

        parts = CubicSpline(self.s, np.vstack([self.mean, self.modes]), axis=1)(s)
        return parts[0] + q[:, :1] * parts[1] + q[:, 1:2] * parts[2]

    @classmethod
    def of_basis(cls, basis: xr.Dataset) -> TangentShape:
        """The tangent angle of a record's shape basis (``sigma0``, the two leading
        columns of ``W`` on the relative angles of the links,
        :func:`oddehd.data.shape_basis.basis_dataset`): the link angles (the first
        link's 0) at the links' midpoints, the base's angle 0 by a half link of the
        first relative angle's curvature."""
        parts = np.vstack([basis.sigma0.values, basis.W.values[:, :2].T])
        n_links = parts.shape[1] + 1
        links = np.concatenate([np.zeros((3, 1)), np.cumsum(parts, axis=1)], axis=1)
        s = np.concatenate([[0.0], (np.arange(n_links) + 0.5) / n_links])
        psi = np.concatenate([-0.5 * parts[:, :1], links], axis=1)
        psi = psi - psi[:, :1]
        return cls(s, psi[0], psi[1:])


def _tangent_angle(s: np.ndarray, q: np.ndarray, nu: float, amplitude: float,
                   mean_curvature: float, shape: TangentShape | None = None) -> np.ndarray:
    """psi(s) for each frame: the integral of the curvature from the base (angle 0)."""
    if shape is not None:
        return shape(s, q)
    q1, q2 = q[:, :1], q[:, 1:2]
    return mean_curvature * s + amplitude / nu * (q1 * np.sin(nu * s) + q2 * (1 - np.cos(nu * s)))


def _centrelines(q: np.ndarray, nu: float, amplitude: float, mean_curvature: float,
                 along: np.ndarray, frames_per_block: int = 64,
                 shape: TangentShape | None = None) -> np.ndarray:
    """Points (time, point, xy) of each frame's centreline of unit length: the
    trapezoidal integral of the unit tangent on the fine grid, read at the arclengths
    ``along`` (one row per frame, or one row for all).  Frames are independent: done in
    blocks that stay in the cache (the whole record at once is 0.2 GB a temporary at
    6500 frames)."""
    s = np.linspace(0.0, 1.0, FINE_POINTS)
    h = s[1] - s[0]
    along = np.broadcast_to(np.atleast_2d(along), (q.shape[0], np.shape(along)[-1]))
    n_points = along.shape[1]
    out = np.empty((q.shape[0], n_points, 2))
    for start in range(0, q.shape[0], frames_per_block):
        block = slice(start, start + frames_per_block)
        psi = _tangent_angle(s, q[block], nu, amplitude, mean_curvature, shape)
        for k, f in enumerate((np.cos, np.sin)):
            v = f(psi)
            c = np.concatenate([np.zeros((v.shape[0], 1)),
                                np.cumsum(0.5 * h * (v[:, 1:] + v[:, :-1]), axis=1)], axis=1)
            out[block, :, k] = [np.interp(a, s, row) for a, row in zip(along[block], c)]
    return out


def microscopy_record(*, ke: float = -30.0, ko: float = 80.0, kn: float = 30.0,
                      kno: float = -15.0, noise: str = "additive", D: float = 1.5,
                      D_r: float | None = None, D_theta: float | None = None,
                      frame_rate: float = 90.0, n_frames: int = 279, length_um: float = 46.0,
                      tracking_noise_um: float = 0.2, n_points: int = 41,
                      wavenumber_over_2pi: float = 1.0, tangent_amplitude: float = 0.8,
                      mean_curvature: float = 0.5, steps_per_frame: int = 40, seed: int = 0,
                      errors: TrackerErrors | None = None, lab: LabMotion | None = None,
                      mirror: bool = False, shape: TangentShape | None = None) -> xr.Dataset:
    """A centreline record of a beat on the noisy limit cycle: planar in the cell's
    frame, three-dimensional seen from the laboratory.

    Parameters
    ----------
    ke, ko, kn, kno : float
        Normal-form constants in s^-1 (the limit cycle is the circle
        ``r = sqrt(-ke / kn)`` of (q1, q2)).
    noise : {"additive", "multiplicative"}
    D : float
        Additive noise strength (s^-1).
    D_r, D_theta : float, optional
        Multiplicative noise strengths (s^-1); default ``D`` each.
    frame_rate : float
        Frames per second.
    n_frames : int
    length_um : float
        Flagellum length (micrometres).
    tracking_noise_um : float
        Standard deviation of the Gaussian error on each point's x and y.
    n_points : int
        Tracked points along the flagellum.
    wavenumber_over_2pi : float
        Waves of curvature along the flagellum (``nu / 2 pi``).
    tangent_amplitude : float
        Amplitude ``A / nu`` (rad) of the tangent angle's oscillation at ``|q| = 1``.
    mean_curvature : float
        ``kappa0`` (rad per flagellum length).
    steps_per_frame : int
        Integration steps of the SDE per frame.
    seed : int
    errors : TrackerErrors, optional
        The tracker's other errors (default: none).
    lab : LabMotion, optional
        Seen from the laboratory (then ``x, y, z``); default the cell's frame (``x, y``,
        the junction at the origin, the flagellum along x).
    mirror : bool
        The image mirrored (``y -> -y``), as by a microscope's mirror.
    shape : TangentShape, optional
        The beat's tangent angle instead of the travelling wave of
        ``wavenumber_over_2pi``, ``tangent_amplitude`` and ``mean_curvature`` (a cell's
        own, :meth:`TangentShape.of_basis`); kept in the record (``shape_mean``,
        ``shape_modes`` on ``shape_s``) for :func:`true_basis`.

    Returns
    -------
    xarray.Dataset
        ``x``, ``y`` [, ``z``] (um) on (``time``, ``point``), ``time`` in s, the true
        ``q_true`` on (``time``, ``mode``), the head's orientation for a lab record with
        ``head``; everything needed to rebuild the truth as attributes
        (:func:`true_basis`; ``failed_frames`` lists the frames with the distal part lost).
    """
    if noise not in ("additive", "multiplicative"):
        raise ValueError(f"noise must be 'additive' or 'multiplicative', got {noise!r}")
    normal_form = NormalForm(ke=ke, ko=ko, kn=kn, kno=kno)
    d_r = D if D_r is None else D_r
    d_theta = D if D_theta is None else D_theta
    limit_cycle = (NoisyLimitCycle.additive(normal_form, D) if noise == "additive" else
                   NoisyLimitCycle(normal_form, "multiplicative", d_r, d_theta))
    q = trajectories(limit_cycle, n_samples=int(n_frames), sample_interval=1.0 / frame_rate,
                     steps_per_sample=int(steps_per_frame), t_burn=20.0 / abs(ke),
                     seed=seed).isel(trajectory=0).values
    errors = TrackerErrors() if errors is None else errors
    nu = 2 * np.pi * wavenumber_over_2pi
    extra = np.random.default_rng([int(seed), 2])  # the other errors' own stream
    along, failed = arclengths(int(n_frames), int(n_points), errors, extra)
    points = length_um * _centrelines(q, nu, tangent_amplitude * nu, mean_curvature, along,
                                      shape=shape)
    time = np.arange(int(n_frames)) / frame_rate
    head: dict[str, Any] = {}
    if lab is not None:
        rotation = lab_rotations(time, q, lab)
        body = np.concatenate([points, np.zeros(points.shape[:2] + (1,))], axis=2)
        axis = rotation[:, :, 0]
        path = -lab.speed_um_s * np.concatenate([np.zeros((1, 3)), np.cumsum(
            0.5 * (axis[1:] + axis[:-1]) / frame_rate, axis=0)])  # head first
        points = path[:, None, :] + np.einsum("tij,tpj->tpi", rotation, body)
        seen = rotation  # the head's orientation as the tracker sees it
        if lab.head_error_deg:
            from scipy.spatial.transform import Rotation

            tilt = np.radians(lab.head_error_deg) * extra.standard_normal((q.shape[0], 3))
            if lab.head == "roll_angle":
                tilt[:, 1:] = 0.0  # the roll's error only, about the head's axis
            seen = np.einsum("tij,tjk->tik", rotation, Rotation.from_rotvec(tilt).as_matrix())
        if lab.head == "vectors":
            head = {name: (("time", "component"), seen[:, :, c], {"units": "1"})
                    for c, name in enumerate(("head_tangent", "head_normal", "head_binormal"))}
        elif lab.head == "roll_angle":
            z = np.array([0.0, 0.0, 1.0])
            ref = z - (axis @ z)[:, None] * axis
            ref /= np.linalg.norm(ref, axis=1, keepdims=True)
            normal = seen[:, :, 1]
            angle = np.arctan2(np.sum(np.cross(ref, normal) * axis, axis=1),
                               np.sum(normal * ref, axis=1))
            head = {"head_roll_angle": ("time", np.degrees(np.unwrap(angle)),
                                        {"units": "degree"})}
        elif lab.head is not None:
            raise ValueError(f"lab.head must be 'vectors', 'roll_angle' or None, got {lab.head!r}")
    rng = np.random.default_rng([int(seed), 1])  # a stream apart from the SDE's
    points = points + tracking_noise_um * grown(rng.standard_normal(points.shape), errors)
    if errors.correlated_um:
        along_um = length_um * np.broadcast_to(np.atleast_2d(along), points.shape[:2])
        points = points + errors.correlated_um * grown(
            correlated_noise(points.shape, along_um, errors.correlation_um, extra), errors)
    if errors.outlier_fraction:
        hit = extra.random(points.shape[:2]) < errors.outlier_fraction
        hit[:, 0] = False
        direction = extra.standard_normal(points.shape)
        direction /= np.linalg.norm(direction, axis=2, keepdims=True)
        size = errors.outlier_um * extra.uniform(1.0, 2.0, points.shape[:2])
        points = points + np.where(hit[..., None], size[..., None] * direction, 0.0)
    if mirror:
        points[..., 1] *= -1
    um = {"units": "um", "long_name": "centreline coordinate"}
    names = ("x", "y", "z")[:points.shape[2]]
    variables: dict[str, Any] = {k: (("time", "point"), points[..., c], um)
                                 for c, k in enumerate(names)}
    variables["q_true"] = (("time", "mode"), q, {"long_name": "true shape coordinates",
                                                 "units": "1"})
    coords: dict[str, Any] = {"time": ("time", time, {"units": "s", "long_name": "time"}),
              "point": ("point", np.arange(int(n_points))), "mode": ("mode", [1, 2])}
    if "head_tangent" in head:
        coords["component"] = ("component", ["x", "y", "z"])
    if shape is not None:
        variables["shape_mean"] = (("shape_s",), shape.mean, {"units": "rad"})
        variables["shape_modes"] = (("mode", "shape_s"), shape.modes, {"units": "rad"})
        coords["shape_s"] = ("shape_s", shape.s, {"units": "1"})
    return xr.Dataset(
        variables | head, coords=coords,
        attrs={"ke": ke, "ko": ko, "kn": kn, "kno": kno, "noise": noise, "D": D, "D_r": d_r,
               "D_theta": d_theta, "frame_rate": frame_rate, "length_um": length_um,
               "tracking_noise_um": tracking_noise_um, "wavenumber_over_2pi": wavenumber_over_2pi,
               "tangent_amplitude": tangent_amplitude, "mean_curvature": mean_curvature,
               "seed": seed, "failed_frames": failed.astype(np.int32),
               "mirror": int(bool(mirror)), "lab_frame": int(lab is not None)} | {
            f"errors_{k}": v for k, v in vars(errors).items()} | (
            {} if lab is None else {f"lab_{k}": ("none" if v is None else v)
                                    for k, v in vars(lab).items()}),
    )


def public_record_twin(seed: int = 0, lab: LabMotion | None = None,
                       **kwargs: Any) -> xr.Dataset:
    """A synthetic record at the public cell's conditions: 100 points on 46 um, 90 fps,
    272 frames, and the raw record's error as measured (:mod:`oddehd.data.denoise`: a
    fourth-difference equivalent of 0.125 um, its polyline lengthened from 46 to 58.8 um;
    here white 0.05 um and 0.15 um correlated along the flagellum over 1.24 um, whose
    spectrum turns over at mode 12 as the raw record's does, 1.3 times larger at the
    tip, twice larger along the microscope's axis in the laboratory: 0.13 um and 56 um),
    with a few outliers and unevenly spaced points.

    Parameters
    ----------
    seed : int
    lab : LabMotion, optional
        Seen from the laboratory (the public lab-frame record's speed and roll).
    **kwargs
        Passed to :func:`microscopy_record` (constants, noise model ...).
    """
    errors = kwargs.pop("errors", TrackerErrors(
        correlated_um=0.15, correlation_um=1.24, tip_factor=1.3,
        depth_factor=2.0 if lab is not None else 1.0, outlier_fraction=5e-4, outlier_um=1.5,
        spacing_jitter=0.3))
    settings: dict[str, Any] = dict(frame_rate=90.0, n_frames=272, length_um=46.0, n_points=100,
                    tracking_noise_um=0.05) | kwargs
    return microscopy_record(seed=seed, errors=errors, lab=lab, **settings)


def true_basis(record: xr.Dataset, n_links: int) -> xr.Dataset:
    """The exact shape basis of the ``n_links`` filament for a :func:`microscopy_record`.

    The link angles are the tangent angle at the link midpoints ``m_k`` (as the
    pipeline reads a record), so the relative angles ``psi(m_{k+1}) - psi(m_k)`` are
    linear in (q1, q2): ``sigma0`` and the first two columns of ``W`` exactly; the
    other columns are an orthonormal complement (the damped modes).

    Returns
    -------
    xarray.Dataset
        ``sigma0`` on ``s`` and ``W`` on (``s``, ``mode``), as
        :func:`oddehd.data.shape_basis.basis_dataset`.
    """
    a = record.attrs
    nu = 2 * np.pi * a["wavenumber_over_2pi"]
    amplitude = a["tangent_amplitude"] * nu
    mid = (np.arange(n_links) + 0.5) / n_links
    tangent = (TangentShape(record.shape_s.values, record.shape_mean.values,
                            record.shape_modes.values) if "shape_modes" in record else None)
    psi = _tangent_angle(mid, np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]), nu, amplitude,
                         a["mean_curvature"], tangent)
    sigma = np.diff(psi, axis=1)
    sigma0, plane = sigma[0], (sigma[1:] - sigma[0]).T  # (joint, 2)
    u, _, _ = np.linalg.svd(plane, full_matrices=True)
    w = np.concatenate([plane, u[:, 2:]], axis=1)
    shape = shape_dataarray(sigma0[None], [0.0], n_links).isel(time=0, drop=True)
    return xr.Dataset(
        {"sigma0": shape.rename("sigma0"),
         "W": (("s", "mode"), w, {"long_name": "shape basis (columns)", "units": "rad"})},
        coords={"mode": ("mode", np.arange(1, w.shape[1] + 1))},
    )
