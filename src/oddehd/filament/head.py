"""A rigid head in three dimensions: an ellipsoid and its exact Stokes resistance.

The resistance of a triaxial ellipsoid of semi-axes ``a1, a2, a3`` (Oberbeck 1876,
Edwardes 1892; Kim & Karrila 1991, Sec. 3.3) is diagonal in its own axes:

    F_i = 16 pi mu / (chi + a_i^2 alpha_i) U_i,
    T_i = 16 pi mu (a_j^2 + a_k^2) / (3 (a_j^2 alpha_j + a_k^2 alpha_k)) Omega_i,

with ``chi = int_0^inf dl / D``, ``alpha_i = int_0^inf dl / ((a_i^2 + l) D)``,
``D = sqrt((a1^2 + l)(a2^2 + l)(a3^2 + l))``: Carlson's symmetric integrals
``chi = 2 R_F(a1^2, a2^2, a3^2)`` and ``alpha_i = (2/3) R_D(a_j^2, a_k^2, a_i^2)``
(:func:`scipy.special.elliprf`, :func:`scipy.special.elliprd`).  A sphere gets
``6 pi mu a`` and ``8 pi mu a^3``; a prolate spheroid Chwang & Wu's drags
(:func:`oddehd.filament.stokeslets.spheroid_drag`, a test).

The human sperm head is close to an ellipsoid of 4.5 x 2.8 x 1.12 um (full axes: length
along the head axis, width, thickness), its centre ``a1 / 1.1`` behind the
head-flagellum junction: the "humanoid" head of the upstream reconstruction of the public
cell (``sperm_head3D_shape.m`` of polymaths-lab/3d-sperm-counter-vortices, which tapers
it slightly), within the WHO laboratory manual's normal ranges (4th ed. 1999: length
4.0-5.5 um, width 2.5-3.5 um).  :data:`HUMAN_HEAD_UM` holds the axes.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from .polyline import twist_maps

__all__ = ["Ellipsoid", "ellipsoid_drag", "HUMAN_HEAD_UM"]

#: Full axes (length, width, thickness) of the human sperm head in um (module docstring).
HUMAN_HEAD_UM = (4.5, 2.8, 1.12)


def ellipsoid_drag(semi_axes: npt.ArrayLike,
                   viscosity: float = 1.0) -> tuple[np.ndarray, np.ndarray]:
    """Translational and rotational drag of an ellipsoid along its own axes.

    Parameters
    ----------
    semi_axes : array_like, shape (3,)
        Positive semi-axes.
    viscosity : float

    Returns
    -------
    (numpy.ndarray, numpy.ndarray)
        Force per velocity and torque per angular velocity along each axis, shape (3,).
    """
    from scipy.special import elliprd, elliprf

    a = np.asarray(semi_axes, dtype=float)
    if a.shape != (3,) or not np.all(a > 0):
        raise ValueError(f"an ellipsoid needs three positive semi-axes, got {semi_axes!r}")
    sq = a**2
    chi = 2.0 * elliprf(*sq)
    alpha = np.array([2.0 / 3.0 * elliprd(sq[(i + 1) % 3], sq[(i + 2) % 3], sq[i])
                      for i in range(3)])
    force = 16 * np.pi * viscosity / (chi + sq * alpha)
    j, k = [1, 2, 0], [2, 0, 1]
    torque = 16 * np.pi * viscosity * (sq[j] + sq[k]) / (3 * (sq[j] * alpha[j]
                                                             + sq[k] * alpha[k]))
    return force, torque


@dataclass(frozen=True)
class Ellipsoid:
    """A rigid ellipsoid fixed in the body frame.

    Parameters
    ----------
    semi_axes : tuple of float
        Semi-axes along the columns of ``axes``.
    centre : tuple of float
        Centre in the body frame.
    axes : tuple of tuple of float, optional
        Rows: the ellipsoid's axes as unit vectors in the body frame (default: the
        body axes).
    """

    semi_axes: tuple[float, float, float]
    centre: tuple[float, float, float] = (0.0, 0.0, 0.0)
    axes: tuple[tuple[float, float, float], ...] = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0),
                                                    (0.0, 0.0, 1.0))

    def __post_init__(self) -> None:
        rows = np.asarray(self.axes, dtype=float)
        if rows.shape != (3, 3) or not np.allclose(rows @ rows.T, np.eye(3), atol=1e-12):
            raise ValueError(f"the ellipsoid's axes must be three orthonormal rows, "
                             f"got {self.axes!r}")
        ellipsoid_drag(self.semi_axes)  # checks the semi-axes

    @classmethod
    def sphere(cls, radius: float, centre: npt.ArrayLike = (0.0, 0.0, 0.0)) -> Ellipsoid:
        """A sphere of ``radius`` at ``centre``."""
        c = np.asarray(centre, dtype=float)
        return cls((radius,) * 3, (float(c[0]), float(c[1]), float(c[2])))

    def resistance(self, viscosity: float) -> np.ndarray:
        """6 x 6 resistance for twists ``(U, Omega)`` about the body origin: the force and
        torque about the origin that the fluid needs to move the head with the twist
        (symmetric positive definite)."""
        force, torque = ellipsoid_drag(self.semi_axes, viscosity)
        rows = np.asarray(self.axes, dtype=float)
        local = np.zeros((6, 6))
        local[:3, :3] = rows.T @ np.diag(force) @ rows
        local[3:, 3:] = rows.T @ np.diag(torque) @ rows
        move = np.eye(6)
        move[:3, :] = twist_maps([self.centre])[0]  # the centre's velocity, the rotation
        return move.T @ local @ move

    def surface(self, n_points: int) -> tuple[np.ndarray, np.ndarray]:
        """Surface points for regularized Stokeslets and their blob parameters.

        The sphere's quasi-uniform lattice (:func:`oddehd.filament.stokeslets.sphere_surface`)
        stretched onto the ellipsoid; the blob is ``SURFACE_BLOB_PER_SPACING`` times the
        mean spacing ``sqrt(area / n)`` (the area by Thomsen's formula, within 1.1 %).
        """
        from .stokeslets import SURFACE_BLOB_PER_SPACING, sphere_surface

        unit, _ = sphere_surface(n_points, 1.0)
        a = np.asarray(self.semi_axes, dtype=float)
        p = 1.6075
        area = 4 * np.pi * ((a[0]**p * a[1]**p + a[0]**p * a[2]**p + a[1]**p * a[2]**p)
                            / 3) ** (1 / p)
        eps = np.full(len(unit), SURFACE_BLOB_PER_SPACING * np.sqrt(area / len(unit)))
        return np.asarray(self.centre) + (unit * a) @ np.asarray(self.axes, dtype=float), eps

    def inside(self, points: npt.ArrayLike) -> np.ndarray:
        """Whether each point is inside the ellipsoid."""
        local = (np.asarray(points, dtype=float) - np.asarray(self.centre)) @ np.asarray(
            self.axes).T
        return np.sum((local / np.asarray(self.semi_axes)) ** 2, axis=1) < 1.0
