"""The planar N-link filament and its shape mobility, for a resistance model chosen by
name: resistive force theory or regularized Stokeslets, with or without a head.

The filament of length ``ell = 1`` is made of ``n_links`` rigid links of length
``h = 1 / n_links`` (Moreau, Giraldi & Gadêlha 2018).  Its configuration is

    z = (x1, y1, theta1, sigma_1, ..., sigma_{n_links-1}),

the base point, the angle of the first link and the relative angles between
neighbouring links (the shape, ``sigma``; :mod:`oddehd.filament.kinematics`).  The
resistance model (:mod:`oddehd.filament.resistance`) gives the grand resistance matrix
``M`` (hydrodynamic generalised force ``-M zdot``); this module turns it into the shape
mobility ``Q`` (free swimmer or clamped base) and the force-free rigid velocity.

Units follow the paper: ``ell = 1``, time in ``1/|ko|`` and force from ``|ke|``,
so that ``xi_perp = Sp**4 |ke| / |ko|`` with ``Sp`` the sperm number.  Both models
take the viscosity from :func:`viscosity`, so that a straight filament has the RFT
drag ``xi_perp`` across it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from .kinematics import centreline, link_angles, segments_cross
from .resistance import RESISTANCE_MODELS, RFT, Stokeslets

#: Number of rigid-body coordinates (x1, y1, theta1) of a planar filament.
N_RIGID = 3


def viscosity(xi_perp: float, filament_radius: float, length: float = 1.0) -> float:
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


def spd_inverse(a: np.ndarray) -> np.ndarray:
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
    """Planar N-link filament in a viscous fluid (RFT or regularized Stokeslets).

    Parameters
    ----------
    n_links : int
        Number of rigid links (at least 3); the shape has ``n_links - 1``
        relative angles.
    sperm_number : float
        ``Sp = ell (xi_perp |ko| / |ke|)**(1/4)`` in units where the force unit is
        ``|ke|`` and the time unit ``1/|ko|`` (the paper's), so that ``xi_perp = Sp**4``;
        for a normal form in other units the config adapter rescales it
        (:func:`oddehd.analysis.config.build_filament`).
    drag_ratio : float
        ``xi_par / xi_perp``; 1/2 is the slender-body value.
    hydrodynamics : {"rft", "stokeslets"}
        Name of the resistance model (:data:`oddehd.filament.resistance.RESISTANCE_MODELS`):
        local resistive force theory (``drag_ratio`` applies), or regularized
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
    hydrodynamics: str = "rft"
    head_radius: float = 0.0
    filament_radius: float = 0.01
    points_per_link: int = 5
    head_points: int = 200

    def __post_init__(self) -> None:
        if int(self.n_links) != self.n_links or self.n_links < 3:
            raise ValueError(f"n_links must be an integer >= 3, got {self.n_links!r}")
        for name in ("sperm_number", "drag_ratio", "filament_radius"):
            if not getattr(self, name) > 0:
                raise ValueError(f"{name} must be positive, got {getattr(self, name)!r}")
        if self.hydrodynamics not in RESISTANCE_MODELS:
            raise ValueError(f"hydrodynamics must be one of {tuple(RESISTANCE_MODELS)}, "
                             f"got {self.hydrodynamics!r}")
        if not self.head_radius >= 0:
            raise ValueError(f"head_radius must be non-negative, got {self.head_radius!r}")
        if int(self.points_per_link) != self.points_per_link or self.points_per_link < 1:
            raise ValueError(f"points_per_link must be a positive integer, "
                             f"got {self.points_per_link!r}")
        self.resistance_model.check(self)

    @property
    def resistance_model(self) -> RFT | Stokeslets:
        """The resistance model named by ``hydrodynamics``
        (:data:`oddehd.filament.resistance.RESISTANCE_MODELS`)."""
        return RESISTANCE_MODELS[self.hydrodynamics]

    @property
    def n_shape(self) -> int:
        """Number of shape coordinates, ``n_links - 1``."""
        return self.n_links - 1

    @property
    def link_length(self) -> float:
        """``h = ell / n_links``."""
        return 1.0 / self.n_links

    @property
    def xi_perp(self) -> float:
        """Perpendicular drag coefficient per unit length."""
        return self.sperm_number**4

    @property
    def xi_par(self) -> float:
        """Tangential drag coefficient per unit length."""
        return self.drag_ratio * self.xi_perp

    @property
    def viscosity(self) -> float:
        """Viscosity of the fluid in the paper's units (:func:`viscosity`)."""
        return viscosity(self.xi_perp, self.filament_radius)

    def head_centre(self, origin: npt.ArrayLike = (0.0, 0.0), angle: float = 0.0) -> np.ndarray:
        """Centre of the head, ``head_radius`` behind the base along the first link (at
        ``origin``, at ``angle``): the head moves with the first link only."""
        t = np.array([np.cos(angle), np.sin(angle)])
        return np.asarray(origin, dtype=float) - self.head_radius * t

    def geometry_problem(self, sigma: npt.ArrayLike) -> str | None:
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
        overlap = self.resistance_model.overlap_problem(self, sigma)
        if overlap is not None:
            return overlap
        if self.head_radius > 0:
            radius = self.head_radius + self.resistance_model.head_clearance(self)
            centre = self.head_centre()
            beyond = nodes[2:]  # the first link starts on the head's surface
            if np.any(np.hypot(*(beyond - centre).T) < radius):
                return "the filament enters the head"
        return None

    def _check_sigma(self, sigma: npt.ArrayLike) -> np.ndarray:
        sigma = np.asarray(sigma, dtype=float)
        if sigma.shape != (self.n_shape,):
            raise ValueError(
                f"sigma must have shape ({self.n_shape},) for {self.n_links} links, "
                f"got {sigma.shape}"
            )
        return sigma

    def resistance(self, sigma: npt.ArrayLike, origin: npt.ArrayLike = (0.0, 0.0),
                   angle: float = 0.0) -> np.ndarray:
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
        return self.resistance_model.resistance(self, self._check_sigma(sigma), origin, angle)

    def shape_resistance(self, sigma: npt.ArrayLike, clamped: bool = False) -> np.ndarray:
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

    def shape_mobility(self, sigma: npt.ArrayLike, clamped: bool = False) -> np.ndarray:
        """Shape mobility ``Q`` in ``sigma_dot = -Q K sigma``.

        ``Q`` is the shape block of ``M^{-1}`` for a free swimmer and the
        inverse of the shape block of ``M`` for a clamped base (the paper's
        "removing the rows for the rigid body motion").

        Returns
        -------
        numpy.ndarray, shape (n_links - 1, n_links - 1)
        """
        return spd_inverse(self.shape_resistance(sigma, clamped))

    def rigid_velocity(self, sigma: npt.ArrayLike, sigma_dot: npt.ArrayLike) -> np.ndarray:
        """Body-frame rigid velocity ``(v_x, v_y, theta1_dot)`` of a free swimmer.

        Force- and torque-free motion for a prescribed shape rate:
        ``M_rr z0_dot + M_rs sigma_dot = 0`` (equivalently ``P Q^{-1} sigma_dot``).
        The velocity is that of the base, in the frame of the first link.
        """
        m = self.resistance(sigma)
        r = N_RIGID
        return -np.linalg.solve(m[:r, :r], m[:r, r:] @ np.asarray(sigma_dot, float))
