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
from typing import Protocol

import numpy as np
import numpy.typing as npt
import xarray as xr

from .head import Ellipsoid
from .hydrodynamics import Filament

__all__ = ["body_resistance", "rigid_velocity_3d", "PhaseGait", "PeriodicGait",
           "periodic_twist", "integrate_path", "swim_3d"]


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


class PhaseGait:
    """A periodic body-frame beat: each node's coordinates a Fourier series in the beat's
    phase, the phase advancing at a constant rate, ``phase(t) = phase0 + 2 pi f t``.

    At 90 frames per s a beat of 10 Hz has only 9 frames, and a record's frames are
    irregular (a frame tracked badly moves every node at once): differences or splines
    in time give rates with spikes.  :meth:`fit` instead fits the series by least squares
    to all the frames of many beats at their own phases, so that the shape is the
    record's mean beat and the rate its exact derivative, ``2 pi f dX/dphase``.

    Parameters
    ----------
    coefficients : numpy.ndarray, shape (2 n_harmonics + 1, n_nodes, 3)
        Mean, then cosine and sine of each harmonic.
    frequency : float
        Beat frequency (cycles per time unit; its sign the direction of the phase).
    phase0 : float
        Phase at time 0 (rad).
    """

    def __init__(self, coefficients: npt.ArrayLike, frequency: float,
                 phase0: float = 0.0) -> None:
        c = np.asarray(coefficients, dtype=float)
        if c.ndim != 3 or c.shape[0] % 2 != 1 or c.shape[2] != 3:
            raise ValueError(f"coefficients must be on (2 n_harmonics + 1, node, 3), "
                             f"got shape {c.shape}")
        if not np.isfinite(frequency) or frequency == 0:
            raise ValueError(f"the beat frequency must be finite and non-zero, got {frequency}")
        self.coefficients, self.frequency, self.phase0 = c, float(frequency), float(phase0)

    @property
    def n_harmonics(self) -> int:
        return (self.coefficients.shape[0] - 1) // 2

    def _basis(self, phase: float, derivative: bool) -> np.ndarray:
        k = np.arange(1, self.n_harmonics + 1)
        if derivative:
            return np.concatenate([[0.0], -k * np.sin(k * phase), k * np.cos(k * phase)])
        return np.concatenate([[1.0], np.cos(k * phase), np.sin(k * phase)])

    def phase(self, t: float) -> float:
        """The beat's phase at time ``t`` (rad)."""
        return self.phase0 + 2 * np.pi * self.frequency * t

    def shape(self, t: float) -> np.ndarray:
        """Nodes at time ``t``."""
        return np.tensordot(self._basis(self.phase(t), False), self.coefficients, axes=1)

    def rate(self, t: float) -> np.ndarray:
        """Rates of the nodes at time ``t``."""
        return 2 * np.pi * self.frequency * np.tensordot(
            self._basis(self.phase(t), True), self.coefficients, axes=1)

    @classmethod
    def fit(cls, times: npt.ArrayLike, nodes: npt.ArrayLike, phase: npt.ArrayLike,
            n_harmonics: int) -> PhaseGait:
        """The beat of frames ``nodes`` (time, node, 3) at ``times`` whose beat phase is
        ``phase`` (rad, unwrapped): the frequency and phase0 by a straight line through
        the phase, the series by least squares at each frame's own phase."""
        t = np.asarray(times, dtype=float)
        x = np.asarray(nodes, dtype=float)
        ph = np.asarray(phase, dtype=float)
        if x.ndim != 3 or x.shape[0] != t.size or ph.shape != t.shape or x.shape[2] != 3:
            raise ValueError(f"a beat fit needs nodes on (time, node, 3) and a phase per "
                             f"frame: {t.size} times, nodes {x.shape}, phase {ph.shape}")
        turns = abs(ph[-1] - ph[0]) / (2 * np.pi)
        if t.size < 2 * (2 * n_harmonics + 1) or turns < 1:
            raise ValueError(f"{t.size} frames over {turns:.2f} beats are too few for "
                             f"{n_harmonics} harmonics")
        slope, phase0 = np.polyfit(t, ph, 1)
        gait = cls(np.zeros((2 * n_harmonics + 1, x.shape[1], 3)), slope / (2 * np.pi),
                   phase0)
        design = np.array([gait._basis(p, False) for p in ph])
        coef, *_ = np.linalg.lstsq(design, x.reshape(t.size, -1), rcond=None)
        return cls(coef.reshape(-1, x.shape[1], 3), slope / (2 * np.pi), phase0)


class PeriodicGait(Protocol):
    """A body-frame beat of constant frequency (:class:`PhaseGait`)."""

    frequency: float
    phase0: float

    def phase(self, t: float) -> float: ...

    def shape(self, t: float) -> np.ndarray: ...

    def rate(self, t: float) -> np.ndarray: ...


def periodic_twist(filament: Filament, gait: PeriodicGait, head: Ellipsoid | None,
                   n_phase: int) -> Callable[[float], np.ndarray]:
    """The twist of a periodic beat as a function of time: solved at ``n_phase`` phases of
    one beat and interpolated by its Fourier series (exact for a twist without harmonics
    above ``n_phase / 2``; the twist of a smooth beat converges spectrally)."""
    phases = 2 * np.pi * np.arange(n_phase) / n_phase
    times = (phases - gait.phase0) / (2 * np.pi * gait.frequency)
    samples = np.array([rigid_velocity_3d(filament, gait.shape(s), gait.rate(s), head)
                        for s in times])
    spectrum = np.fft.rfft(samples, axis=0) / n_phase
    k = np.arange(spectrum.shape[0])
    weight = np.where((k == 0) | ((n_phase % 2 == 0) & (k == n_phase // 2)), 1.0, 2.0)

    def twist(t: float) -> np.ndarray:
        return np.real((weight * np.exp(1j * k * gait.phase(t))) @ spectrum)

    return twist


def integrate_path(twist: Callable[[float], np.ndarray], t_start: float, t_end: float,
                   n_steps: int) -> xr.Dataset:
    """The laboratory path and orientation of a body with the body-frame twist
    ``twist(t) = (U, Omega)``.

    ``r' = R U``, ``R' = R [Omega]x`` are integrated by the classical fourth-order
    Runge-Kutta scheme on the rotation matrix, projected back onto rotations after each
    step (a Newton step of its polar decomposition): the error decreases as ``dt**4``.
    The body frame starts at the laboratory's.

    Returns
    -------
    xarray.Dataset
        ``position`` (of the body origin) and ``rotation`` (the matrix ``R``, body axes
        as columns) on ``time``, and the body-frame ``velocity`` and ``angular_velocity``.
    """
    if n_steps < 1:
        raise ValueError(f"n_steps must be at least 1, got {n_steps}")
    times = np.linspace(t_start, t_end, n_steps + 1)
    dt = (t_end - t_start) / n_steps

    def rhs(t: float, rot: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        u, w = np.split(np.asarray(twist(t), dtype=float), 2)
        cross = np.array([[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]])
        return rot @ u, rot @ cross

    position = np.zeros((n_steps + 1, 3))
    rotation = np.empty((n_steps + 1, 3, 3))
    rotation[0] = np.eye(3)
    for k, t in enumerate(times[:-1]):
        rot = rotation[k]
        v1, a1 = rhs(t, rot)
        v2, a2 = rhs(t + dt / 2, rot + dt / 2 * a1)
        v3, a3 = rhs(t + dt / 2, rot + dt / 2 * a2)
        v4, a4 = rhs(t + dt, rot + dt * a3)
        position[k + 1] = position[k] + dt / 6 * (v1 + 2 * v2 + 2 * v3 + v4)
        step = rot + dt / 6 * (a1 + 2 * a2 + 2 * a3 + a4)
        # Back onto the rotations: a Newton step of the polar decomposition, exact to
        # the square of the step's drift (1e-12 or less), 20x cheaper than scipy's
        # Rotation.from_matrix per step.
        rotation[k + 1] = 1.5 * step - 0.5 * step @ step.T @ step
    twists = np.array([twist(float(t)) for t in times])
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
        coords={"time": ("time", times, {"long_name": "time"}),
                "space": ("space", ["x", "y", "z"]),
                "body_axis": ("body_axis", ["x", "y", "z"])},
    )


def swim_3d(filament: Filament, shape: Callable[[float], np.ndarray],
            rate: Callable[[float], np.ndarray], t_start: float, t_end: float, n_steps: int,
            head: Ellipsoid | None = None) -> xr.Dataset:
    """The laboratory path of a free swimmer whose body-frame centreline and node rates
    are ``shape(t)`` and ``rate(t)`` (:class:`PhaseGait`): :func:`integrate_path` of
    :func:`rigid_velocity_3d` at each stage time.

    Parameters
    ----------
    filament : Filament
    shape, rate : callable
    t_start, t_end : float
    n_steps : int
        RK4 steps.
    head : Ellipsoid, optional

    Returns
    -------
    xarray.Dataset
        As :func:`integrate_path`.
    """
    cache: dict[float, np.ndarray] = {}

    def twist(t: float) -> np.ndarray:
        if t not in cache:
            cache[t] = rigid_velocity_3d(filament, shape(t), rate(t), head)
        return cache[t]

    return integrate_path(twist, t_start, t_end, n_steps)
