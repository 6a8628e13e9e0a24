"""Resistive-force-theory hydrodynamics of the planar N-link filament.

The filament of length ``ell = 1`` is made of ``n_links`` rigid links of length
``h = 1 / n_links`` (Moreau, Giraldi & Gadêlha 2018).  Its configuration is

    z = (x1, y1, theta1, sigma_1, ..., sigma_{n_links-1}),

the base point, the angle of the first link and the relative angles between
neighbouring links (the shape, ``sigma``).  Each link feels the RFT force
density ``f = -xi_par (u.t) t - xi_perp (u.n) n``, integrated exactly along
the link.  Rows of the resistance matrix ``M`` are the generalised forces
power-conjugate to ``z``: the total force, the total torque about the base and,
for each joint, the torque about that joint of the links distal to it, so that
the hydrodynamic generalised force is ``-M zdot`` and ``M`` is symmetric
positive definite.

Units follow the paper: ``ell = 1``, time in ``1/|ko|`` and force from ``|ke|``,
so that ``xi_perp = Sp**4 |ke| / |ko|`` with ``Sp`` the sperm number.

Assembly costs O(n_links**2): each coordinate of ``z`` moves a tail of links
rigidly, so every entry of ``M`` is a quadratic form of one suffix sum of the
links' 3x3 resistances, and the shape mobility is dominated by one inversion.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.linalg import lapack

#: Number of rigid-body coordinates (x1, y1, theta1) of a planar filament.
N_RIGID = 3


def spd_inverse(a):
    """Inverse of a symmetric positive-definite matrix by Cholesky (LAPACK potri).

    About twice as fast as a general inverse, and exactly symmetric.
    """
    chol, info = lapack.dpotrf(a)
    if info == 0:
        inv, info = lapack.dpotri(chol)
    if info != 0:
        raise np.linalg.LinAlgError(f"matrix is not positive definite (LAPACK info {info})")
    return np.triu(inv) + np.triu(inv, 1).T


def link_angles(sigma, angle=0.0):
    """Absolute angle of each link.

    Parameters
    ----------
    sigma : array_like, shape (n_links - 1,)
        Relative angles between neighbouring links.
    angle : float
        Angle of the first link with the x axis.

    Returns
    -------
    numpy.ndarray, shape (n_links,)
    """
    sigma = np.asarray(sigma, dtype=float)
    return angle + np.concatenate(([0.0], np.cumsum(sigma)))


def centreline(sigma, origin=(0.0, 0.0), angle=0.0):
    """Positions of the ``n_links + 1`` nodes (base, joints, tip).

    Parameters
    ----------
    sigma : array_like, shape (n_links - 1,)
        Relative angles between neighbouring links.
    origin : (float, float)
        Position of the base.
    angle : float
        Angle of the first link.

    Returns
    -------
    numpy.ndarray, shape (n_links + 1, 2)
    """
    theta = link_angles(sigma, angle)
    h = 1.0 / theta.size
    steps = h * np.stack([np.cos(theta), np.sin(theta)], axis=-1)
    return np.asarray(origin, dtype=float) + np.concatenate(
        [np.zeros((1, 2)), np.cumsum(steps, axis=0)]
    )


def joint_positions(n_links):
    """Arclength of the joints, ``s_alpha = alpha / n_links``, alpha = 1..n_links-1."""
    return np.arange(1, n_links) / n_links


@dataclass(frozen=True)
class Filament:
    """Planar N-link filament in resistive force theory.

    Parameters
    ----------
    n_links : int
        Number of rigid links (at least 3); the shape has ``n_links - 1``
        relative angles.
    sperm_number : float
        ``Sp = ell (xi_perp |ko| / |ke|)**(1/4)``.
    drag_ratio : float
        ``xi_par / xi_perp``; 1/2 is the slender-body value.
    ke_over_ko : float
        ``|ke| / |ko|``, which converts the sperm number into a drag
        coefficient in the paper's units (1 for all figures of the paper).
    """

    n_links: int
    sperm_number: float
    drag_ratio: float = 0.5
    ke_over_ko: float = 1.0

    def __post_init__(self):
        if int(self.n_links) != self.n_links or self.n_links < 3:
            raise ValueError(f"n_links must be an integer >= 3, got {self.n_links!r}")
        for name in ("sperm_number", "drag_ratio", "ke_over_ko"):
            if not getattr(self, name) > 0:
                raise ValueError(f"{name} must be positive, got {getattr(self, name)!r}")

    @property
    def n_shape(self):
        """Number of shape coordinates, ``n_links - 1``."""
        return self.n_links - 1

    @property
    def link_length(self):
        """``h = ell / n_links``."""
        return 1.0 / self.n_links

    @property
    def xi_perp(self):
        """Perpendicular drag coefficient per unit length."""
        return self.sperm_number**4 * self.ke_over_ko

    @property
    def xi_par(self):
        """Tangential drag coefficient per unit length."""
        return self.drag_ratio * self.xi_perp

    def _check_sigma(self, sigma):
        sigma = np.asarray(sigma, dtype=float)
        if sigma.shape != (self.n_shape,):
            raise ValueError(
                f"sigma must have shape ({self.n_shape},) for {self.n_links} links, "
                f"got {sigma.shape}"
            )
        return sigma

    def resistance(self, sigma, origin=(0.0, 0.0), angle=0.0):
        """Grand resistance matrix ``M`` with ``f_hyd = -M zdot``.

        Parameters
        ----------
        sigma : array_like, shape (n_links - 1,)
            Relative angles.
        origin, angle : optional
            Rigid placement of the base.  The default is the body frame (base
            at the origin, first link along x), in which ``(x1, y1)`` rates
            are body-frame velocity components.

        Returns
        -------
        numpy.ndarray, shape (n_links + 2, n_links + 2)
        """
        sigma = self._check_sigma(sigma)
        n, h = self.n_links, self.link_length
        xp, xn = self.xi_par, self.xi_perp

        theta = link_angles(sigma, angle)
        c, s = np.cos(theta), np.sin(theta)
        p = centreline(sigma, origin, angle)[:-1]  # start of each link (n, 2)

        # Resistance of link i in its own coordinates (velocity of its start,
        # angular velocity), RFT integrated exactly along the link:
        # [[h R, a n], [a n^T, b]] with R = xp t t^T + xn n n^T.
        a, b = xn * h * h / 2.0, xn * h**3 / 3.0
        r = np.empty((n, 3, 3))
        r[:, 0, 0] = h * (xp * c * c + xn * s * s)
        r[:, 1, 1] = h * (xp * s * s + xn * c * c)
        r[:, 0, 1] = r[:, 1, 0] = h * (xp - xn) * c * s
        r[:, 0, 2] = r[:, 2, 0] = -a * s
        r[:, 1, 2] = r[:, 2, 1] = a * c
        r[:, 2, 2] = b
        # Moved to twists (v0, omega) about the global origin: V_i = v0 + omega J P_i.
        tw = np.zeros((n, 3, 3))
        tw[:, 0, 0] = tw[:, 1, 1] = tw[:, 2, 2] = 1.0
        tw[:, 0, 2] = -p[:, 1]
        tw[:, 1, 2] = p[:, 0]
        r = np.swapaxes(tw, 1, 2) @ r @ tw
        # tail[m]: resistance of the links m, m+1, ... (those distal to joint m).
        tail = np.cumsum(r[::-1], axis=0)[::-1]

        # Each coordinate of z moves a tail of links rigidly with a fixed twist:
        # x1, y1 and theta1 move all links, sigma_k the links k.. (rotation about
        # P_k).  Columns are ordered by first moved link, so for a <= b
        # M[a, b] = xi_a . tail[first_b] xi_b, a product of rank 3.
        xi = np.empty((n + 2, 3))
        xi[:2] = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]
        xi[2:, 0], xi[2:, 1], xi[2:, 2] = p[:, 1], -p[:, 0], 1.0
        first = np.concatenate(([0, 0], np.arange(n)))
        upper = xi @ np.einsum("bkl,bl->kb", tail[first], xi)
        return np.triu(upper) + np.triu(upper, 1).T

    def shape_resistance(self, sigma, clamped=False):
        """Inverse shape mobility ``Q^{-1}`` (no matrix inversion needed).

        For a free swimmer ``Q^{-1}`` is the Schur complement of the rigid
        block of ``M``; for a clamped base it is the shape block of ``M``.

        Returns
        -------
        numpy.ndarray, shape (n_links - 1, n_links - 1)
        """
        m = self.resistance(sigma)
        r = N_RIGID
        m_ss = m[r:, r:]
        if clamped:
            return m_ss
        return m_ss - m[r:, :r] @ np.linalg.solve(m[:r, :r], m[:r, r:])

    def shape_mobility(self, sigma, clamped=False):
        """Shape mobility ``Q`` in ``sigma_dot = -Q K sigma``.

        ``Q`` is the shape block of ``M^{-1}`` for a free swimmer and the
        inverse of the shape block of ``M`` for a clamped base (the paper's
        "removing the rows for the rigid body motion").

        Returns
        -------
        numpy.ndarray, shape (n_links - 1, n_links - 1)
        """
        return spd_inverse(self.shape_resistance(sigma, clamped))

    def rigid_velocity(self, sigma, sigma_dot):
        """Body-frame rigid velocity ``(v_x, v_y, theta1_dot)`` of a free swimmer.

        Force- and torque-free motion for a prescribed shape rate:
        ``M_rr z0_dot + M_rs sigma_dot = 0`` (equivalently ``P Q^{-1} sigma_dot``).
        The velocity is that of the base, in the frame of the first link.
        """
        m = self.resistance(sigma)
        r = N_RIGID
        return -np.linalg.solve(m[:r, :r], m[:r, r:] @ np.asarray(sigma_dot, float))
