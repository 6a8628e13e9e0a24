"""Hydrodynamics of the planar N-link filament: resistive force theory or regularized
Stokeslets, with or without a head.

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

``hydrodynamics="stokeslets"`` replaces RFT by the method of regularized
Stokeslets (:mod:`oddehd.filament.stokeslets`): point forces at ``points_per_link`` points
per link (blob ``eps = filament_radius``), and the head as surface points, in one
solve, so that all parts interact.  With the point velocities ``u = T zdot``
(every coordinate moves a tail of points rigidly) and the point mobility
``u = S f``, the generalised forces are ``T^T f`` and ``M = T^T S^-1 T``.  Both
models take the viscosity from :func:`viscosity`, so that a straight filament has
the RFT drag ``xi_perp`` across it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .kinematics import centreline, link_angles, segments_cross

#: Number of rigid-body coordinates (x1, y1, theta1) of a planar filament.
N_RIGID = 3
#: Hydrodynamic models of :class:`Filament`.
HYDRODYNAMICS = ("rft", "stokeslets")


def viscosity(xi_perp, filament_radius, length=1.0):
    """Viscosity at which a straight filament has the perpendicular drag ``xi_perp``
    per unit length.

    The filament of the Stokeslet model (a line of blobs of radius ``a``) has the
    drag of the prolate spheroid of semi-axes ``length / 2`` and ``a`` (Chwang & Wu
    1975; :mod:`oddehd.filament.stokeslets`), so ``mu = xi_perp length / F_perp(mu = 1)``.
    Calibrated on the straight rod, not on a wave, it needs no wavelength (unlike
    Lighthill's or Gray & Hancock's coefficients) and makes a straight filament
    equally draggy in both models; what differs is then nonlocal.

    Parameters
    ----------
    xi_perp : float
        RFT perpendicular drag per length (``Sp^4 |ke| / |ko|``, paper units).
    filament_radius : float
        In units of the flagellum length.
    length : float

    Returns
    -------
    float
    """
    from .stokeslets import spheroid_drag

    return float(xi_perp * length / spheroid_drag(length, filament_radius)[1])


def spd_inverse(a):
    """Inverse of a symmetric positive-definite matrix by Cholesky (LAPACK potri).

    About twice as fast as a general inverse, and exactly symmetric.
    """
    from scipy.linalg import lapack  # here: scipy.linalg costs a job 0.3 s to import

    chol, info = lapack.dpotrf(a)
    if info == 0:
        inv, info = lapack.dpotri(chol)
    if info != 0:
        raise np.linalg.LinAlgError(f"matrix is not positive definite (LAPACK info {info})")
    return np.triu(inv) + np.triu(inv, 1).T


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
    hydrodynamics : {"rft", "stokeslets"}
        Local resistive force theory (``drag_ratio`` applies), or regularized
        Stokeslets (the drag ratio follows from the geometry).
    head_radius : float
        Radius of a rigid spherical head behind the base, moving with the first
        link (0: none).  RFT: Stokes drag 6 pi mu a, 8 pi mu a^3 without
        interaction; Stokeslets: a surface of ``head_points`` in the same solve.
        With a clamped base the head is a fixed cell body.
    filament_radius : float
        Radius of the flagellum (Stokeslets, and the viscosity of the head's drag).
    points_per_link : int
        Stokeslets along each link.
    head_points : int
        Surface points of the head (Stokeslets).
    """

    n_links: int
    sperm_number: float
    drag_ratio: float = 0.5
    ke_over_ko: float = 1.0
    hydrodynamics: str = "rft"
    head_radius: float = 0.0
    filament_radius: float = 0.01
    points_per_link: int = 5
    head_points: int = 200

    def __post_init__(self):
        if int(self.n_links) != self.n_links or self.n_links < 3:
            raise ValueError(f"n_links must be an integer >= 3, got {self.n_links!r}")
        for name in ("sperm_number", "drag_ratio", "ke_over_ko", "filament_radius"):
            if not getattr(self, name) > 0:
                raise ValueError(f"{name} must be positive, got {getattr(self, name)!r}")
        if self.hydrodynamics not in HYDRODYNAMICS:
            raise ValueError(f"hydrodynamics must be one of {HYDRODYNAMICS}, "
                             f"got {self.hydrodynamics!r}")
        if not self.head_radius >= 0:
            raise ValueError(f"head_radius must be non-negative, got {self.head_radius!r}")
        if int(self.points_per_link) != self.points_per_link or self.points_per_link < 1:
            raise ValueError(f"points_per_link must be a positive integer, "
                             f"got {self.points_per_link!r}")
        spacing = 1.0 / (self.n_links * self.points_per_link)
        if self.hydrodynamics == "stokeslets" and self.filament_radius < spacing:
            raise ValueError(
                f"Stokeslets {spacing:.3g} apart are too sparse for the blob of radius "
                f"filament_radius = {self.filament_radius}: raise points_per_link")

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

    @property
    def viscosity(self):
        """Viscosity of the fluid in the paper's units (:func:`viscosity`)."""
        return viscosity(self.xi_perp, self.filament_radius)

    def head_centre(self, origin=(0.0, 0.0), angle=0.0):
        """Centre of the head, ``head_radius`` behind the base along the first link (at
        ``origin``, at ``angle``): the head moves with the first link only."""
        t = np.array([np.cos(angle), np.sin(angle)])
        return np.asarray(origin, dtype=float) - self.head_radius * t

    def geometry_problem(self, sigma):
        """Why a shape is outside the model, or ``None``.

        The filament must not cross itself (for Stokeslets: no two points further
        apart along it than four radii may come closer than two radii) and must
        stay out of the head.

        Returns
        -------
        str or None
        """
        sigma = self._check_sigma(sigma)
        nodes = centreline(sigma)
        if segments_cross(nodes, link_angles(sigma)):
            return "the filament crosses itself"
        if self.hydrodynamics == "stokeslets":
            p, s = self._points(sigma)
            dist = np.hypot(*(p[:, None, :] - p[None, :, :]).transpose(2, 0, 1))
            far = np.abs(s[:, None] - s[None, :]) > 4 * self.filament_radius
            if np.any(far & (dist < 2 * self.filament_radius)):
                return "two parts of the filament overlap"
        if self.head_radius > 0:
            radius = self.head_radius + (self.filament_radius
                                         if self.hydrodynamics == "stokeslets" else 0.0)
            centre = self.head_centre()
            beyond = nodes[2:]  # the first link starts on the head's surface
            if np.any(np.hypot(*(beyond - centre).T) < radius):
                return "the filament enters the head"
        return None

    def _points(self, sigma, origin=(0.0, 0.0), angle=0.0):
        """Stokeslet positions along the links (n_links * points_per_link, 2) and
        their arclengths."""
        k = self.points_per_link
        theta = link_angles(sigma, angle)
        starts = centreline(sigma, origin, angle)[:-1]
        frac = (np.arange(k) + 0.5) / k * self.link_length
        t = np.stack([np.cos(theta), np.sin(theta)], axis=-1)
        points = starts[:, None, :] + frac[None, :, None] * t[:, None, :]
        s = (np.arange(self.n_links)[:, None] * self.link_length + frac[None, :]).ravel()
        return points.reshape(-1, 2), s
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
        if self.hydrodynamics == "stokeslets":
            return self._stokeslet_resistance(sigma, origin, angle)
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
        if self.head_radius > 0:  # Stokes drag of the head, moving with link 0
            r[0] += _sphere_twist_resistance(self.head_centre(origin, angle),
                                             self.head_radius, self.viscosity)
        # tail[m]: resistance of the links m, m+1, ... (those distal to joint m).
        tail = np.cumsum(r[::-1], axis=0)[::-1]

        # Each coordinate of z moves a tail of links rigidly with a fixed twist:
        # x1, y1 and theta1 move all links, sigma_k the links k.. (rotation about
        # P_k).  Columns are ordered by first moved link, so for a <= b
        # M[a, b] = xi_a . tail[first_b] xi_b, a product of rank 3.
        xi, first = _coordinate_twists(p)
        upper = xi @ np.einsum("bkl,bl->kb", tail[first], xi)
        return np.triu(upper) + np.triu(upper, 1).T

    def _stokeslet_resistance(self, sigma, origin, angle, head_centre=None):
        """``M = T^T S^-1 T`` with regularized Stokeslets (module docstring); the head,
        moving with the first link, is centred at ``head_centre`` (default
        :meth:`head_centre`)."""
        from scipy.linalg import blas, cho_factor, cho_solve

        from .stokeslets import LINE_BLOB_PER_RADIUS, regularized_stokeslet, sphere_surface

        n, k = self.n_links, self.points_per_link
        pts, _ = self._points(sigma, origin, angle)
        link = np.repeat(np.arange(n), k)
        points = np.column_stack([pts, np.zeros(len(pts))])
        eps = np.full(len(pts), LINE_BLOB_PER_RADIUS * self.filament_radius)
        planar = np.ones(len(pts), dtype=bool)
        if self.head_radius > 0:
            if head_centre is None:
                head_centre = self.head_centre(origin, angle)
            head, head_eps = sphere_surface(self.head_points, self.head_radius)
            c, s = np.cos(angle), np.sin(angle)  # the head turns with the first link
            head = head @ np.array([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]])
            head[:, :2] += head_centre
            points = np.concatenate([points, head])
            eps = np.concatenate([eps, head_eps])
            planar = np.concatenate([planar, np.zeros(len(head), dtype=bool)])
            link = np.concatenate([link, np.zeros(len(head), dtype=int)])
        # Point velocities: coordinate b moves the points of links >= first[b] with
        # the twist xi[b] (about the origin): u = v0 + omega e_z x p.
        xi, first = _coordinate_twists(centreline(sigma, origin, angle)[:-1])
        # S and T are finite where the points and twists are (LAPACK would not
        # notice a NaN): check those before assembling, not the largest matrices.
        if not (np.isfinite(points).all() and np.isfinite(xi).all()):
            raise ValueError("the filament's shape has NaN or infinite coordinates")
        moved = link[:, None] >= first[None, :]
        u_x = (xi[:, 0][None, :] - xi[:, 2][None, :] * points[:, 1:2]) * moved
        u_y = (xi[:, 1][None, :] + xi[:, 2][None, :] * points[:, 0:1]) * moved
        rows = [u_x, u_y, np.zeros_like(u_x)]
        t = np.stack(rows, axis=1)  # (point, component, coordinate)
        keep = np.ones((len(points), 3), dtype=bool)
        keep[planar, 2] = False
        t = t[keep]
        s = regularized_stokeslet(points, eps, self.viscosity, planar=planar)
        # scipy's BLAS throughout: numpy and scipy each bundle an OpenBLAS thread pool,
        # and alternating between them costs more than the products themselves.
        factor = cho_factor(s, overwrite_a=True, check_finite=False)  # S is ours
        m = blas.dgemm(1.0, t, cho_solve(factor, t, check_finite=False), trans_a=True)
        return 0.5 * (m + m.T)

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


def _coordinate_twists(starts):
    """Twists (about the origin) of the coordinates z and the first link each moves.

    x1, y1 translate every link; theta1 and sigma_k rotate the links from 0 and k on
    about the start of that link: twist (P_y, -P_x, 1).
    """
    n = starts.shape[0]
    xi = np.empty((n + 2, 3))
    xi[:2] = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]
    xi[2:, 0], xi[2:, 1], xi[2:, 2] = starts[:, 1], -starts[:, 0], 1.0
    return xi, np.concatenate(([0, 0], np.arange(n)))


def _sphere_twist_resistance(centre, radius, viscosity):
    """3x3 resistance of a sphere for twists (v0, omega) about the origin: Stokes drag
    6 pi mu a on the velocity of its centre, 8 pi mu a^3 on the rotation."""
    c = np.asarray(centre, dtype=float)
    ft, fr = 6 * np.pi * viscosity * radius, 8 * np.pi * viscosity * radius**3
    jc = np.array([-c[1], c[0]])  # velocity of the centre per unit omega
    r = np.zeros((3, 3))
    r[:2, :2] = ft * np.eye(2)
    r[:2, 2] = r[2, :2] = ft * jc
    r[2, 2] = ft * (jc @ jc) + fr
    return r
