"""Gauge-field view of swimming (paper Eqs. M04-M05d) for the planar N-link filament.

The body-frame velocity ``xi = (v_x, v_y, omega)`` of the base frame is linear in
the shape rate: ``xi = A_alpha(q) q_dot_alpha`` with ``A_alpha = P Q^{-1} w_alpha``
(:meth:`oddehd.filament.hydrodynamics.Filament.rigid_velocity` along the basis vector
``w_alpha``).  With ``g_dot = g xi_hat`` in SE(2), a small loop of signed area
``S`` in the (q1, q2) plane gives ``g(T) = g(0) exp(S F_12)`` to second order, with
the curvature

    F_12 = d_1 A_2 - d_2 A_1 + [A_1, A_2]

(matrix commutator of the se(2) matrices), evaluated at the mean shape.  The
mean body velocity over a loop traversed at areal velocity ``J`` is then
``F_12 J``; on the limit cycle ``J = ko |ke| / 2kn + kno (|ke|/kn)^2 / 2`` (Eq. M05d).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import numpy.typing as npt
import xarray as xr

from .hydrodynamics import Filament
from .shape_basis import ShapeBasis


def hat(xi: Sequence[float] | np.ndarray) -> np.ndarray:
    """se(2) matrix of ``xi = (v_x, v_y, omega)``."""
    vx, vy, w = xi
    return np.array([[0.0, -w, vx], [w, 0.0, vy], [0.0, 0.0, 0.0]])


def vee(m: np.ndarray) -> np.ndarray:
    """Inverse of :func:`hat`."""
    return np.array([m[0, 2], m[1, 2], m[1, 0]])


def connection(filament: Filament, basis: ShapeBasis,
               q: npt.ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    """``(A_1, A_2)``: body velocity per unit ``q1_dot`` and ``q2_dot`` at ``sigma0 + W q``.

    ``q`` holds (q1, q2); the other apparent coordinates are zero.
    """
    w = basis.W.values
    sigma = basis.sigma0.values + w[:, :2] @ np.asarray(q, float)
    return filament.rigid_velocity(sigma, w[:, 0]), filament.rigid_velocity(sigma, w[:, 1])


def curvature(filament: Filament, basis: ShapeBasis, step: float = 1e-4) -> np.ndarray:
    """Curvature ``F_12`` of the connection at the mean shape (central differences).

    Returns
    -------
    numpy.ndarray, shape (3,)
        ``(v_x, v_y, omega)`` components in the base frame.
    """
    a1, a2 = connection(filament, basis, (0.0, 0.0))
    d1_a2 = (connection(filament, basis, (step, 0.0))[1]
             - connection(filament, basis, (-step, 0.0))[1]) / (2 * step)
    d2_a1 = (connection(filament, basis, (0.0, step))[0]
             - connection(filament, basis, (0.0, -step))[0]) / (2 * step)
    bracket = vee(hat(a1) @ hat(a2) - hat(a2) @ hat(a1))
    return d1_a2 - d2_a1 + bracket


def log_se2(x: float, y: float, theta: float) -> np.ndarray:
    """Body velocity ``xi`` with ``exp(hat(xi)) = (x, y, theta)`` (``T = 1``)."""
    if abs(theta) < 1e-12:
        return np.array([x, y, theta])
    a, b = np.sin(theta) / theta, (1 - np.cos(theta)) / theta
    v = np.linalg.solve([[a, -b], [b, a]], [x, y])
    return np.array([v[0], v[1], theta])


def mean_body_velocity(swimming: xr.Dataset, period: float) -> np.ndarray:
    """Mean body-frame velocity over one period from a :func:`oddehd.filament.swimming.swim` run.

    The displacement ``g(0)^-1 g(T)`` expressed through :func:`log_se2`, divided by T.
    """
    x0, y0, t0 = (float(swimming[k][0]) for k in ("x", "y", "theta"))
    x1, y1, t1 = (float(swimming[k][-1]) for k in ("x", "y", "theta"))
    c, s = np.cos(t0), np.sin(t0)
    dx, dy = x1 - x0, y1 - y0
    return log_se2(c * dx + s * dy, -s * dx + c * dy, t1 - t0) / period
