"""The method of regularized Stokeslets (Cortez, Fauci & Medovikov 2005), 3-D blob.

A point force ``f`` at ``y`` with blob parameter ``eps`` moves the fluid at ``x`` with

    u(x) = [f (r^2 + 2 eps^2) + (f . d) d] / (8 pi mu (r^2 + eps^2)^(3/2)),   d = x - y,

exact Stokes flow for the blob ``15 eps^4 / (8 pi (r^2 + eps^2)^(7/2))``.  Between
blobs of different sizes the symmetric mean ``eps^2 = (eps_i^2 + eps_j^2) / 2`` is used,
so that the point-mobility matrix stays symmetric (and positive definite: it is
factorised by Cholesky).  The bodies here are mirror-symmetric about the plane
z = 0 of the motion (a planar filament, spheres centred in the plane), so the forces
on points in the plane have no z component: those rows are dropped.

Regularisation, validated in ``tests/unit/filament/test_stokeslets.py`` (numbers in
docs/hydrodynamics.md):

- a line of blobs of radius ``eps = a`` (:data:`LINE_BLOB_PER_RADIUS`) has the drag of
  the prolate spheroid of semi-minor axis ``a`` (Chwang & Wu 1975) in translation;
- a sphere of ``n`` surface points has ``eps = 0.35 h`` (:data:`SURFACE_BLOB_PER_SPACING`),
  ``h = sqrt(4 pi a^2 / n)`` the mean spacing.
"""

from __future__ import annotations

import numba as nb
import numpy as np
import numpy.typing as npt
from scipy.linalg import cho_factor, cho_solve

#: Blob parameter of a line of Stokeslets per filament radius (prolate-spheroid drag).
LINE_BLOB_PER_RADIUS = 1.0
#: Blob parameter of surface Stokeslets per mean point spacing.
SURFACE_BLOB_PER_SPACING = 0.35


@nb.njit(cache=True)
def _assemble(x: np.ndarray, e2: np.ndarray, offset: np.ndarray, n_comp: np.ndarray,
              scale: float) -> np.ndarray:
    """Fill the (reduced) mobility matrix, pairs i <= j mirrored: O(n^2), no temporaries."""
    n = x.shape[0]
    m = offset[-1] + n_comp[-1]
    s = np.empty((m, m))
    for i in range(n):
        for j in range(i, n):
            d0, d1, d2 = x[i, 0] - x[j, 0], x[i, 1] - x[j, 1], x[i, 2] - x[j, 2]
            r2 = d0 * d0 + d1 * d1 + d2 * d2
            b2 = 0.5 * (e2[i] + e2[j])
            inv = scale / ((r2 + b2) * np.sqrt(r2 + b2))
            diagonal = (r2 + 2.0 * b2) * inv
            d = (d0, d1, d2)
            for a in range(n_comp[i]):
                for b in range(n_comp[j]):
                    value = d[a] * d[b] * inv + (diagonal if a == b else 0.0)
                    s[offset[i] + a, offset[j] + b] = value
                    s[offset[j] + b, offset[i] + a] = value
    return s


def regularized_stokeslet(points: npt.ArrayLike, eps: npt.ArrayLike, viscosity: float,
                          planar: npt.ArrayLike | None = None) -> np.ndarray:
    """Point-mobility matrix ``S`` with ``u = S f`` for point forces on ``points``.

    Parameters
    ----------
    points : array_like, shape (n, 3)
    eps : array_like, shape (n,)
        Blob parameter of each point.
    viscosity : float
    planar : array_like of bool, shape (n,), optional
        Points in the mirror plane z = 0 whose z component is dropped.

    Returns
    -------
    numpy.ndarray, shape (m, m)
        ``m = 3 n - planar.sum()``, components ordered point by point (x, y[, z]).
    """
    x = np.ascontiguousarray(points, dtype=float)
    planar = np.zeros(x.shape[0], bool) if planar is None else np.asarray(planar, bool)
    n_comp = np.where(planar, 2, 3)
    offset = np.concatenate(([0], np.cumsum(n_comp)[:-1]))
    e2 = np.ascontiguousarray(eps, dtype=float) ** 2
    return _assemble(x, e2, offset, n_comp, 1.0 / (8 * np.pi * viscosity))


def sphere_surface(n_points: int, radius: float, centre: npt.ArrayLike = (0.0, 0.0, 0.0)
                   ) -> tuple[np.ndarray, np.ndarray]:
    """Quasi-uniform points on a sphere, mirror-symmetric about the plane z = c_z.

    A Fibonacci lattice on the upper hemisphere (``n_points // 2`` points) and its
    mirror image.

    Returns
    -------
    (numpy.ndarray (n, 3), numpy.ndarray (n,))
        Points and their blob parameters ``SURFACE_BLOB_PER_SPACING * h``.
    """
    half = int(n_points) // 2
    if half < 4:
        raise ValueError(f"a sphere needs at least 8 surface points, got {n_points}")
    i = np.arange(half) + 0.5
    z = 1.0 - i / half  # (0, 1): the upper hemisphere, equal areas
    rho = np.sqrt(1.0 - z**2)
    theta = np.pi * (1.0 + np.sqrt(5.0)) * i
    upper = np.stack([rho * np.cos(theta), rho * np.sin(theta), z], axis=1)
    unit = np.concatenate([upper, upper * [1.0, 1.0, -1.0]])
    spacing = np.sqrt(4 * np.pi / unit.shape[0]) * radius
    eps = np.full(unit.shape[0], SURFACE_BLOB_PER_SPACING * spacing)
    return np.asarray(centre, dtype=float) + radius * unit, eps


def rigid_resistance(points: npt.ArrayLike, eps: npt.ArrayLike, viscosity: float) -> np.ndarray:
    """Planar resistance of a rigid body of Stokeslets: the 3x3 matrix of force
    (x, y) and torque (z) about the origin for unit twists (v_x, v_y, omega_z).

    Parameters
    ----------
    points : array_like, shape (n, 3)
    eps : array_like, shape (n,)
    viscosity : float

    Returns
    -------
    numpy.ndarray, shape (3, 3)
    """
    x = np.asarray(points, dtype=float)
    factor = cho_factor(regularized_stokeslet(x, eps, viscosity))
    twists = np.zeros((x.shape[0], 3, 3))  # (point, component, twist)
    twists[:, 0, 0] = twists[:, 1, 1] = 1.0
    twists[:, 0, 2], twists[:, 1, 2] = -x[:, 1], x[:, 0]
    t = twists.reshape(-1, 3)
    f = cho_solve(factor, t).reshape(x.shape[0], 3, 3)
    force = f[:, :2].sum(axis=0)
    torque = (x[:, 0, None] * f[:, 1] - x[:, 1, None] * f[:, 0]).sum(axis=0)
    return np.vstack([force, torque])


def spheroid_drag(length: float, radius: float,
                  viscosity: float = 1.0) -> tuple[float, float, float]:
    """Exact drag of a prolate spheroid (Chwang & Wu 1975): semi-axes ``length / 2``
    and ``radius``.

    Returns
    -------
    (float, float, float)
        Force for unit translation along and across the axis, torque for unit
        rotation about a minor axis.
    """
    a = length / 2
    e = np.sqrt(1 - (radius / a) ** 2)
    log = np.log((1 + e) / (1 - e))
    par = 16 * np.pi * viscosity * a * e**3 / ((1 + e**2) * log - 2 * e)
    perp = 32 * np.pi * viscosity * a * e**3 / (2 * e + (3 * e**2 - 1) * log)
    rot = 32 * np.pi * viscosity * a**3 * e**3 * (2 - e**2) / (3 * ((1 + e**2) * log - 2 * e))
    return float(par), float(perp), float(rot)


def cylinder_drag(length: float, radius: float,
                  viscosity: float = 1.0) -> tuple[float, float, float]:
    """Drag of a straight cylinder with end effects (Tirado, Martínez & García de la
    Torre 1984, fits for aspect ratios p = length / diameter of 2 to 30).

    Returns
    -------
    (float, float, float)
        As :func:`spheroid_drag`.
    """
    p = length / (2 * radius)
    par = 2 * np.pi * viscosity * length / (np.log(p) - 0.207 + 0.980 / p - 0.133 / p**2)
    perp = 4 * np.pi * viscosity * length / (np.log(p) + 0.839 + 0.185 / p + 0.233 / p**2)
    rot = np.pi * viscosity * length**3 / (3 * (np.log(p) - 0.662 + 0.917 / p - 0.050 / p**2))
    return float(par), float(perp), float(rot)
