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
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from ..stochastic.noise import NoisyLimitCycle
from ..stochastic.normal_form import NormalForm
from ..stochastic.sde import trajectories
from .waveforms import shape_dataarray

__all__ = ["microscopy_record", "true_basis"]

#: Points of the fine grid on which each centreline is integrated.
FINE_POINTS = 4001


def _tangent_angle(s, q, nu, amplitude, mean_curvature):
    """psi(s) for each frame: the integral of the curvature from the base (angle 0)."""
    q1, q2 = q[:, :1], q[:, 1:2]
    return mean_curvature * s + amplitude / nu * (q1 * np.sin(nu * s) + q2 * (1 - np.cos(nu * s)))


def _centrelines(q, nu, amplitude, mean_curvature, n_points, frames_per_block=64):
    """Points (time, point, xy) of each frame's centreline of unit length: the
    trapezoidal integral of the unit tangent on the fine grid, read at ``n_points``
    equally spaced points.  Frames are independent: done in blocks that stay in the
    cache (the whole record at once is 0.2 GB a temporary at 6500 frames)."""
    s = np.linspace(0.0, 1.0, FINE_POINTS)
    h = s[1] - s[0]
    along = np.linspace(0.0, 1.0, n_points)
    out = np.empty((q.shape[0], n_points, 2))
    for start in range(0, q.shape[0], frames_per_block):
        block = slice(start, start + frames_per_block)
        psi = _tangent_angle(s, q[block], nu, amplitude, mean_curvature)
        for k, f in enumerate((np.cos, np.sin)):
            v = f(psi)
            c = np.concatenate([np.zeros((v.shape[0], 1)),
                                np.cumsum(0.5 * h * (v[:, 1:] + v[:, :-1]), axis=1)], axis=1)
            out[block, :, k] = [np.interp(along, s, row) for row in c]
    return out


def microscopy_record(*, ke=-30.0, ko=80.0, kn=30.0, kno=-15.0, noise="additive", D=1.5,
                      D_r=None, D_theta=None, frame_rate=90.0, n_frames=279, length_um=46.0,
                      tracking_noise_um=0.2, n_points=41, wavenumber_over_2pi=1.0,
                      tangent_amplitude=0.8, mean_curvature=0.5, steps_per_frame=40, seed=0):
    """A planar centreline record of a beat on the noisy limit cycle.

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

    Returns
    -------
    xarray.Dataset
        ``x``, ``y`` (um) on (``time``, ``point``), ``time`` in s, the true
        ``q_true`` on (``time``, ``mode``); everything needed to rebuild the truth
        as attributes (:func:`true_basis`).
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
    nu = 2 * np.pi * wavenumber_over_2pi
    points = _centrelines(q, nu, tangent_amplitude * nu, mean_curvature, int(n_points))
    rng = np.random.default_rng([int(seed), 1])  # a stream apart from the SDE's
    points = length_um * points + tracking_noise_um * rng.standard_normal(points.shape)
    um = {"units": "um", "long_name": "centreline coordinate"}
    return xr.Dataset(
        {"x": (("time", "point"), points[..., 0], um), "y": (("time", "point"), points[..., 1], um),
         "q_true": (("time", "mode"), q, {"long_name": "true shape coordinates", "units": "1"})},
        coords={"time": ("time", np.arange(int(n_frames)) / frame_rate,
                         {"units": "s", "long_name": "time"}),
                "point": ("point", np.arange(int(n_points))), "mode": ("mode", [1, 2])},
        attrs={"ke": ke, "ko": ko, "kn": kn, "kno": kno, "noise": noise, "D": D, "D_r": d_r,
               "D_theta": d_theta, "frame_rate": frame_rate, "length_um": length_um,
               "tracking_noise_um": tracking_noise_um, "wavenumber_over_2pi": wavenumber_over_2pi,
               "tangent_amplitude": tangent_amplitude, "mean_curvature": mean_curvature,
               "seed": seed},
    )


def true_basis(record, n_links):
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
    psi = _tangent_angle(mid, np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]), nu, amplitude,
                         a["mean_curvature"])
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
