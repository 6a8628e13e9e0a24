"""Free swimming along a prescribed shape gait.

The force- and torque-free body-frame velocity ``z0_dot = P Q^{-1} sigma_dot``
(:meth:`oddehd.filament.hydrodynamics.Filament.rigid_velocity`) is rotated into the lab
frame and integrated with the classical fourth-order Runge-Kutta scheme on a
uniform grid, so that the error of the displacement per beat decreases as
``dt**4``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import numpy as np
import xarray as xr

from .hydrodynamics import Filament
from .kinematics import centreline
from .shape_basis import ShapeBasis


class LimitCycle(Protocol):
    """What a circle gait needs of a normal form
    (:class:`oddehd.stochastic.normal_form.NormalForm`): its limit cycle."""

    @property
    def limit_cycle_radius(self) -> float: ...

    @property
    def limit_cycle_angular_velocity(self) -> float: ...


class Gait(Protocol):
    """A shape gait: ``sigma(t)`` and ``sigma_dot(t)``."""

    def shape(self, t: float) -> np.ndarray: ...

    def rate(self, t: float) -> np.ndarray: ...


@dataclass(frozen=True)
class CircleGait:
    """Shape gait ``sigma(t) = sigma0 + W (r cos(omega t + phi0), r sin(omega t + phi0), 0...)``.

    With ``omega = ko + kno r**2`` and ``r`` the limit-cycle radius this is
    the limit cycle of the normal form, turning counter-clockwise for ``omega > 0``.
    """

    sigma0: np.ndarray
    w2: np.ndarray  # first two columns of W, shape (n_joints, 2)
    radius: float
    omega: float
    phi0: float = 0.0

    @classmethod
    def limit_cycle(cls, basis: ShapeBasis, normal_form: LimitCycle,
                    phi0: float = 0.0) -> CircleGait:
        """The normal form's limit cycle in the (q1, q2) plane of ``basis``."""
        r = normal_form.limit_cycle_radius
        return cls(
            basis.sigma0.values, basis.W.values[:, :2], r,
            normal_form.limit_cycle_angular_velocity, phi0,
        )

    @property
    def period(self) -> float:
        return 2.0 * np.pi / abs(self.omega)

    def shape(self, t: float) -> np.ndarray:
        phi = self.omega * t + self.phi0
        return self.sigma0 + self.radius * (self.w2 @ [np.cos(phi), np.sin(phi)])

    def rate(self, t: float) -> np.ndarray:
        phi = self.omega * t + self.phi0
        return self.radius * self.omega * (self.w2 @ [-np.sin(phi), np.cos(phi)])


@dataclass(frozen=True)
class LineGait:
    """Reciprocal gait ``sigma(t) = sigma0 + amplitude sin(omega t) w`` (back and forth)."""

    sigma0: np.ndarray
    w: np.ndarray
    amplitude: float
    omega: float

    @property
    def period(self) -> float:
        return 2.0 * np.pi / abs(self.omega)

    def shape(self, t: float) -> np.ndarray:
        return self.sigma0 + self.amplitude * np.sin(self.omega * t) * self.w

    def rate(self, t: float) -> np.ndarray:
        return self.amplitude * self.omega * np.cos(self.omega * t) * self.w


def swim(filament: Filament, gait: Gait, t_end: float, n_steps: int, n_snapshots: int = 0,
         origin: tuple[float, float] = (0.0, 0.0), angle: float = 0.0,
         clamped: bool = False) -> xr.Dataset:
    """Integrate the base position and angle along a gait (fixed if ``clamped``).

    Parameters
    ----------
    filament : oddehd.filament.hydrodynamics.Filament
    gait : object
        With ``shape(t)`` and ``rate(t)`` returning ``sigma`` and ``sigma_dot``.
    t_end : float
        Final time (the start is ``t = 0``).
    n_steps : int
        Number of RK4 steps.
    n_snapshots : int
        Number of centreline snapshots at equally spaced steps in ``[0, t_end)``.
    origin, angle :
        Initial position of the base and angle of the first link.
    clamped : bool
        Clamped base: position and first-link angle stay fixed.

    Returns
    -------
    xarray.Dataset
        ``x``, ``y``, ``theta`` of the base on ``time``; centreline ``x_node``,
        ``y_node`` on (``snapshot_time``, ``node``).
    """
    if n_steps < 1:
        raise ValueError(f"n_steps must be at least 1, got {n_steps}")
    dt = t_end / n_steps
    times = dt * np.arange(n_steps + 1)

    def rhs(t: float, state: np.ndarray) -> np.ndarray:
        if clamped:
            return np.zeros(3)
        vx, vy, om = filament.rigid_velocity(gait.shape(t), gait.rate(t))
        c, s = np.cos(state[2]), np.sin(state[2])
        return np.array([c * vx - s * vy, s * vx + c * vy, om])

    states = np.empty((n_steps + 1, 3))
    states[0] = [origin[0], origin[1], angle]
    for k, t in enumerate(times[:-1]):
        y = states[k]
        k1 = rhs(t, y)
        k2 = rhs(t + dt / 2, y + dt / 2 * k1)
        k3 = rhs(t + dt / 2, y + dt / 2 * k2)
        k4 = rhs(t + dt, y + dt * k3)
        states[k + 1] = y + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)

    snap = np.unique(np.linspace(0, n_steps, n_snapshots, endpoint=False).astype(int))
    nodes = np.array(
        [centreline(gait.shape(float(times[k])), states[k, :2], states[k, 2]) for k in snap]
    ).reshape(len(snap), filament.n_links + 1, 2)
    length = {"units": "1", "long_name": "position in units of the flagellum length"}
    return xr.Dataset(
        {
            "x": ("time", states[:, 0], {**length, "long_name": "lab x of the base"}),
            "y": ("time", states[:, 1], {**length, "long_name": "lab y of the base"}),
            "theta": ("time", states[:, 2], {"units": "rad", "long_name": "angle of link 1"}),
            "x_node": (("snapshot_time", "node"), nodes[..., 0],
                       {**length, "long_name": "lab x of the centreline nodes"}),
            "y_node": (("snapshot_time", "node"), nodes[..., 1],
                       {**length, "long_name": "lab y of the centreline nodes"}),
        },
        coords={
            "time": ("time", times, {"units": "1", "long_name": "time in units of 1/|ko|"}),
            "snapshot_time": ("snapshot_time", times[snap],
                              {"units": "1", "long_name": "time of the snapshot"}),
            "node": ("node", np.arange(filament.n_links + 1),
                     {"long_name": "node index from base (0) to tip"}),
        },
    )


def rotate(swimming: xr.Dataset, angle: float) -> xr.Dataset:
    """The same swim rotated by ``angle`` about the origin (the dynamics commute with it)."""
    c, s = np.cos(angle), np.sin(angle)
    out = swimming.copy()
    for x, y in (("x", "y"), ("x_node", "y_node")):
        out[x] = c * swimming[x] - s * swimming[y]
        out[y] = s * swimming[x] + c * swimming[y]
        out[x].attrs, out[y].attrs = swimming[x].attrs, swimming[y].attrs
    out["theta"] = (swimming.theta + angle).assign_attrs(swimming.theta.attrs)
    return out
