"""Free swimming in three dimensions: a centreline prescribed in its body frame, the
rigid velocities that make the swimmer force- and torque-free, and its path.

The swimmer's centreline is given in its body frame (the frame of the head, or of the
first link of a headless filament) as nodes ``X_k(t)`` and their rates ``Xdot_k(t)``;
in the laboratory a point is at ``x = r + R X`` and moves with
``R (Xdot + U + Omega x X)``, ``(U, Omega)`` the body-frame twist of the frame about
its origin.  The filament's resistance model gives the 6 x 6 resistance ``A`` to the
twist and the coupling ``C`` of the node rates
(:mod:`oddehd.filament.resistance`: RFT in 3-D, exact along each straight segment, with
a head's exact resistance; or regularized Stokeslets on the segments and the head's
surface, in one solve); force- and torque-free, ``A (U, Omega) = -C Xdot``.  For a
planar centreline with RFT this is the planar N-link filament's force-free velocity
(:meth:`oddehd.filament.hydrodynamics.Filament.rigid_velocity`; a test compares them).

Lengths are in units of the flagellum (the :class:`Filament`'s length 1); time in any
unit, which the velocities carry.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import numpy.typing as npt
import xarray as xr

from .head import Ellipsoid
from .hydrodynamics import Filament

__all__ = ["body_resistance", "rigid_velocity_3d", "FrameGait", "swim_3d"]


def _head_of(filament: Filament, head: Ellipsoid | None) -> Ellipsoid | None:
    if head is not None:
        return head
    if filament.head_radius > 0:  # the planar model's head: behind the base along x
        return Ellipsoid.sphere(filament.head_radius, (-filament.head_radius, 0.0, 0.0))
    return None


def body_resistance(filament: Filament, nodes: npt.ArrayLike,
                    head: Ellipsoid | None = None) -> tuple[np.ndarray, np.ndarray]:
    """The swimmer's 6 x 6 resistance to rigid twists and the coupling of its node rates,
    by the filament's resistance model
    (:meth:`oddehd.filament.resistance.RFT.body_resistance`,
    :meth:`oddehd.filament.resistance.Stokeslets.body_resistance`).

    Parameters
    ----------
    filament : Filament
        Its resistance model, ``xi_par``, ``xi_perp``, ``viscosity`` and, for Stokeslets,
        ``filament_radius``, ``points_per_link`` (per segment) and ``head_points``.
    nodes : array_like, shape (n_nodes, 3)
        Body-frame centreline.
    head : Ellipsoid, optional
        Default: the filament's spherical head, if it has one.

    Returns
    -------
    resistance : numpy.ndarray, shape (6, 6)
    coupling : numpy.ndarray, shape (6, n_nodes, 3)
        The force and torque that the node rates need: ``b = coupling . Xdot``.
    """
    return filament.resistance_model.body_resistance(filament, nodes, _head_of(filament, head))


def rigid_velocity_3d(filament: Filament, nodes: npt.ArrayLike, rates: npt.ArrayLike,
                      head: Ellipsoid | None = None) -> np.ndarray:
    """The force- and torque-free body-frame twist ``(U, Omega)`` of a swimmer.

    Parameters
    ----------
    filament : Filament
    nodes, rates : array_like, shape (n_nodes, 3)
        Body-frame centreline and the rates of its nodes.
    head : Ellipsoid, optional
        See :func:`body_resistance`.

    Returns
    -------
    numpy.ndarray, shape (6,)
        ``U`` (velocity of the body origin) and ``Omega``, in the body frame.
    """
    resistance, coupling = body_resistance(filament, nodes, head)
    b = np.einsum("anj,nj->a", coupling, np.asarray(rates, dtype=float))
    return -np.linalg.solve(resistance, b)


class FrameGait:
    """A body-frame centreline known at frames, as a function of time: each coordinate
    of each node a cubic spline in time (:func:`scipy.interpolate.make_interp_spline`,
    not-a-knot), its derivative the rate.

    At 90 frames per s a beat of 10 Hz has 9 frames: the spline's rate of a harmonic
    of the beat is then within 0.5 % of the exact one (a test measures it).

    Parameters
    ----------
    times : array_like, shape (n_frames,)
        Increasing, at least 4.
    nodes : array_like, shape (n_frames, n_nodes, 3)
    """

    def __init__(self, times: npt.ArrayLike, nodes: npt.ArrayLike) -> None:
        from scipy.interpolate import make_interp_spline

        t = np.asarray(times, dtype=float)
        x = np.asarray(nodes, dtype=float)
        if x.ndim != 3 or x.shape[0] != t.size or x.shape[2] != 3 or t.size < 4:
            raise ValueError(f"a frame gait needs nodes on (time >= 4, node, 3) matching "
                             f"{t.size} times, got shape {x.shape}")
        if not np.all(np.diff(t) > 0):
            raise ValueError("the frames' times must increase")
        self.times, self.nodes = t, x
        self._spline = make_interp_spline(t, x, k=3, axis=0)
        self._derivative = self._spline.derivative()

    def shape(self, t: float) -> np.ndarray:
        """Nodes at time ``t``."""
        return np.asarray(self._spline(t))

    def rate(self, t: float) -> np.ndarray:
        """Rates of the nodes at time ``t``."""
        return np.asarray(self._derivative(t))


def swim_3d(filament: Filament, shape: Callable[[float], np.ndarray],
            rate: Callable[[float], np.ndarray], t_start: float, t_end: float, n_steps: int,
            head: Ellipsoid | None = None) -> xr.Dataset:
    """The laboratory path and orientation of a free swimmer.

    ``r' = R U``, ``R' = R [Omega]x`` with ``(U, Omega)`` from
    :func:`rigid_velocity_3d` are integrated by the classical fourth-order Runge-Kutta
    scheme on the rotation matrix, projected back onto rotations after each step
    (:meth:`scipy.spatial.transform.Rotation.from_matrix`): the error decreases as
    ``dt**4``.  The body frame starts at the laboratory's.

    Parameters
    ----------
    filament : Filament
    shape, rate : callable
        Body-frame nodes and their rates at a time (:class:`FrameGait`).
    t_start, t_end : float
    n_steps : int
    head : Ellipsoid, optional

    Returns
    -------
    xarray.Dataset
        ``position`` (of the body origin) and ``rotation`` (the matrix ``R``) on
        ``time``, and the body-frame ``velocity`` and ``angular_velocity``.
    """
    from scipy.spatial.transform import Rotation

    if n_steps < 1:
        raise ValueError(f"n_steps must be at least 1, got {n_steps}")
    times = np.linspace(t_start, t_end, n_steps + 1)
    dt = (t_end - t_start) / n_steps
    cache: dict[float, np.ndarray] = {}

    def twist(t: float) -> np.ndarray:
        if t not in cache:
            cache[t] = rigid_velocity_3d(filament, shape(t), rate(t), head)
        return cache[t]

    def rhs(t: float, rot: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        u, w = np.split(twist(t), 2)
        cross = np.array([[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]])
        return rot @ u, rot @ cross

    position = np.zeros((n_steps + 1, 3))
    rotation = np.empty((n_steps + 1, 3, 3))
    rotation[0] = np.eye(3)
    for k, t in enumerate(times[:-1]):
        r, rot = position[k], rotation[k]
        v1, a1 = rhs(t, rot)
        v2, a2 = rhs(t + dt / 2, rot + dt / 2 * a1)
        v3, a3 = rhs(t + dt / 2, rot + dt / 2 * a2)
        v4, a4 = rhs(t + dt, rot + dt * a3)
        position[k + 1] = r + dt / 6 * (v1 + 2 * v2 + 2 * v3 + v4)
        rotation[k + 1] = Rotation.from_matrix(
            rot + dt / 6 * (a1 + 2 * a2 + 2 * a3 + a4)).as_matrix()
    twists = np.array([twist(float(t)) for t in times])
    space = {"space": ("space", ["x", "y", "z"])}
    return xr.Dataset(
        {"position": (("time", "space"), position,
                      {"long_name": "laboratory position of the body origin",
                       "units": "flagellum length"}),
         "rotation": (("time", "space", "body_axis"), rotation,
                      {"long_name": "body axes in the laboratory (columns)", "units": "1"}),
         "velocity": (("time", "body_axis"), twists[:, :3],
                      {"long_name": "velocity of the body origin, body frame",
                       "units": "flagellum length per time unit"}),
         "angular_velocity": (("time", "body_axis"), twists[:, 3:],
                              {"long_name": "angular velocity, body frame",
                               "units": "rad per time unit"})},
        coords={"time": ("time", times, {"long_name": "time"}), **space,
                "body_axis": ("body_axis", ["x", "y", "z"])},
    )
