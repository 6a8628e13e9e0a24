"""Resistance models of the N-link filament: resistive force theory and regularized
Stokeslets, each an object chosen by name from :data:`RESISTANCE_MODELS`.

Rows of the grand resistance matrix ``M`` are the generalised forces power-conjugate
to ``z = (x1, y1, theta1, sigma_1, ...)``: the total force, the total torque about the
base and, for each joint, the torque about that joint of the links distal to it, so
that the hydrodynamic generalised force is ``-M zdot`` (``M`` symmetric positive
definite).  Every coordinate of ``z`` moves a tail of links rigidly
(:func:`oddehd.filament.kinematics.coordinate_twists`).

``RFT``: each link feels the force density ``f = -xi_par (u.t) t - xi_perp (u.n) n``,
integrated exactly along the link; assembly costs O(n_links**2), every entry of ``M``
being a quadratic form of one suffix sum of the links' 3x3 resistances; a head is a
sphere with Stokes drag, without interaction.

``Stokeslets``: the method of regularized Stokeslets (:mod:`oddehd.filament.stokeslets`):
point forces at ``points_per_link`` points per link (blob ``eps = filament_radius``),
and the head as surface points, in one solve, so that all parts interact.  With the
point velocities ``u = T zdot`` and the point mobility ``u = S f``, the generalised
forces are ``T^T f`` and ``M = T^T S^-1 T``.

In three dimensions (:mod:`oddehd.filament.swimming3d`) each model's ``body_resistance``
gives, for a centreline of nodes in its body frame and a rigid head, the 6 x 6
resistance ``A`` to the body's twist ``(U, Omega)`` and the coupling ``C`` of the node
rates, so that the swimmer is force- and torque-free when ``A (U, Omega) = -C Xdot``.

A new model is a class with the same five methods, added to the registry.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
import numpy.typing as npt

from .kinematics import centreline, coordinate_twists, link_angles

if TYPE_CHECKING:  # the filament holds its model: no import at run time
    from .head import Ellipsoid
    from .hydrodynamics import Filament

__all__ = ["RFT", "Stokeslets", "RESISTANCE_MODELS"]


class RFT:
    """Local resistive force theory (the paper's); ``drag_ratio`` applies."""

    name = "rft"

    def check(self, filament: Filament) -> None:
        """Nothing beyond the filament's own checks."""

    def overlap_problem(self, filament: Filament, sigma: np.ndarray) -> str | None:
        """RFT sees no thickness: only crossing (checked by the filament) matters."""
        return None

    def head_clearance(self, filament: Filament) -> float:
        """How far outside the head the filament must stay: its axis on the surface."""
        return 0.0

    def resistance(self, filament: Filament, sigma: np.ndarray,
                   origin: npt.ArrayLike = (0.0, 0.0), angle: float = 0.0) -> np.ndarray:
        """``M`` of a checked shape ``sigma`` placed at ``origin``, ``angle``."""
        n, h = filament.n_links, filament.link_length
        xp, xn = filament.xi_par, filament.xi_perp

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
        if filament.head_radius > 0:  # Stokes drag of the head, moving with link 0
            r[0] += _sphere_twist_resistance(filament.head_centre(origin, angle),
                                             filament.head_radius, filament.viscosity)
        # tail[m]: resistance of the links m, m+1, ... (those distal to joint m).
        tail = np.cumsum(r[::-1], axis=0)[::-1]

        # Each coordinate of z moves a tail of links rigidly with a fixed twist:
        # x1, y1 and theta1 move all links, sigma_k the links k.. (rotation about
        # P_k).  Columns are ordered by first moved link, so for a <= b
        # M[a, b] = xi_a . tail[first_b] xi_b, a product of rank 3.
        xi, first = coordinate_twists(p)
        upper = xi @ np.einsum("bkl,bl->kb", tail[first], xi)
        return np.triu(upper) + np.triu(upper, 1).T


    def body_resistance(self, filament: Filament, nodes: npt.ArrayLike,
                        head: Ellipsoid | None) -> tuple[np.ndarray, np.ndarray]:
        """3-D: ``(A, C)`` (module docstring) of a polyline, the local drag per length
        ``xi_par t t + xi_perp (I - t t)`` integrated exactly along each segment, and the
        head's exact resistance, without interaction."""
        from .polyline import quadrature_points, twist_maps

        points, tangents, weights, interp = quadrature_points(nodes)
        tt = tangents[:, :, None] * tangents[:, None, :]
        xi = filament.xi_par * tt + filament.xi_perp * (np.eye(3) - tt)
        g = twist_maps(points)
        gxi = np.swapaxes(g, 1, 2) @ (xi * weights[:, None, None])  # G^T Xi, (p, 6, 3)
        a = gxi.reshape(-1, 6, 3).transpose(1, 0, 2).reshape(6, -1) @ g.reshape(-1, 6)
        if head is not None:
            a = a + head.resistance(filament.viscosity)
        c = np.tensordot(gxi, interp, axes=([0], [0]))  # (6, 3, n_nodes)
        return 0.5 * (a + a.T), c.transpose(0, 2, 1)


class Stokeslets:
    """Regularized Stokeslets; the drag ratio follows from the geometry."""

    name = "stokeslets"

    def check(self, filament: Filament) -> None:
        """The blob must cover the gaps between the points of a link."""
        spacing = 1.0 / (filament.n_links * filament.points_per_link)
        if filament.filament_radius < spacing:
            raise ValueError(
                f"Stokeslets {spacing:.3g} apart are too sparse for the blob of radius "
                f"filament_radius = {filament.filament_radius}: raise points_per_link")

    def points(self, filament: Filament, sigma: np.ndarray, origin: npt.ArrayLike = (0.0, 0.0),
               angle: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
        """Stokeslet positions along the links (n_links * points_per_link, 2) and
        their arclengths."""
        k = filament.points_per_link
        theta = link_angles(sigma, angle)
        starts = centreline(sigma, origin, angle)[:-1]
        frac = (np.arange(k) + 0.5) / k * filament.link_length
        t = np.stack([np.cos(theta), np.sin(theta)], axis=-1)
        points = starts[:, None, :] + frac[None, :, None] * t[:, None, :]
        s = (np.arange(filament.n_links)[:, None] * filament.link_length + frac[None, :]).ravel()
        return points.reshape(-1, 2), s

    def overlap_problem(self, filament: Filament, sigma: np.ndarray) -> str | None:
        """No two points further apart along the filament than four radii may come
        closer than two radii."""
        p, s = self.points(filament, sigma)
        dist = np.hypot(*(p[:, None, :] - p[None, :, :]).transpose(2, 0, 1))
        far = np.abs(s[:, None] - s[None, :]) > 4 * filament.filament_radius
        if np.any(far & (dist < 2 * filament.filament_radius)):
            return "two parts of the filament overlap"
        return None

    def head_clearance(self, filament: Filament) -> float:
        """The filament's surface, not its axis, must stay outside the head."""
        return filament.filament_radius

    def resistance(self, filament: Filament, sigma: np.ndarray,
                   origin: npt.ArrayLike = (0.0, 0.0), angle: float = 0.0,
                   head_centre: npt.ArrayLike | None = None) -> np.ndarray:
        """``M = T^T S^-1 T`` (module docstring); the head, moving with the first link, is
        centred at ``head_centre`` (default: ``filament.head_centre``)."""
        from scipy.linalg import blas, cho_factor, cho_solve

        from .stokeslets import LINE_BLOB_PER_RADIUS, regularized_stokeslet, sphere_surface

        n, k = filament.n_links, filament.points_per_link
        pts, _ = self.points(filament, sigma, origin, angle)
        link = np.repeat(np.arange(n), k)
        points = np.column_stack([pts, np.zeros(len(pts))])
        eps = np.full(len(pts), LINE_BLOB_PER_RADIUS * filament.filament_radius)
        planar = np.ones(len(pts), dtype=bool)
        if filament.head_radius > 0:
            if head_centre is None:
                head_centre = filament.head_centre(origin, angle)
            head, head_eps = sphere_surface(filament.head_points, filament.head_radius)
            c, s = np.cos(angle), np.sin(angle)  # the head turns with the first link
            head = head @ np.array([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]])
            head[:, :2] += head_centre
            points = np.concatenate([points, head])
            eps = np.concatenate([eps, head_eps])
            planar = np.concatenate([planar, np.zeros(len(head), dtype=bool)])
            link = np.concatenate([link, np.zeros(len(head), dtype=int)])
        # Point velocities: coordinate b moves the points of links >= first[b] with
        # the twist xi[b] (about the origin): u = v0 + omega e_z x p.
        xi, first = coordinate_twists(centreline(sigma, origin, angle)[:-1])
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
        s = regularized_stokeslet(points, eps, filament.viscosity, planar=planar)
        # scipy's BLAS throughout: numpy and scipy each bundle an OpenBLAS thread pool,
        # and alternating between them costs more than the products themselves.
        factor = cho_factor(s, overwrite_a=True, check_finite=False)  # S is ours
        m = blas.dgemm(1.0, t, cho_solve(factor, t, check_finite=False), trans_a=True)
        return 0.5 * (m + m.T)

    def body_resistance(self, filament: Filament, nodes: npt.ArrayLike,
                        head: Ellipsoid | None) -> tuple[np.ndarray, np.ndarray]:
        """3-D: ``(A, C)`` (module docstring): ``points_per_link`` Stokeslets on each
        segment (blob ``filament_radius``) and ``head_points`` on the head's surface, in
        one solve, ``A = G^T S^-1 G`` and ``C = G^T S^-1 P`` with ``G`` the twists' and
        ``P`` the node rates' point velocities (filament points inside the head are left
        out: the head's surface carries their force)."""
        from scipy.linalg import blas, cho_factor, cho_solve

        from .polyline import checked_nodes, segment_points, twist_maps
        from .stokeslets import LINE_BLOB_PER_RADIUS, regularized_stokeslet

        x, length = checked_nodes(nodes)
        k = filament.points_per_link
        if length.max() / k > filament.filament_radius:
            raise ValueError(
                f"Stokeslets {length.max() / k:.3g} apart are too sparse for the blob of "
                f"radius filament_radius = {filament.filament_radius}: raise points_per_link")
        points, interp = segment_points(x, (np.arange(k) + 0.5) / k)
        eps = np.full(len(points), LINE_BLOB_PER_RADIUS * filament.filament_radius)
        if head is not None:
            keep = ~head.inside(points)
            surface, surface_eps = head.surface(filament.head_points)
            points = np.concatenate([points[keep], surface])
            eps = np.concatenate([eps[keep], surface_eps])
            interp = np.vstack([interp[keep], np.zeros((len(surface), len(x)))])
        g = twist_maps(points).reshape(-1, 6)  # (point x component, twist)
        factor = cho_factor(regularized_stokeslet(points, eps, filament.viscosity),
                            overwrite_a=True, check_finite=False)
        y = cho_solve(factor, g, check_finite=False)  # S^-1 G; C = (S^-1 G)^T P (S = S^T)
        a = blas.dgemm(1.0, g, y, trans_a=True)
        c = np.einsum("pja,pn->anj", y.reshape(len(points), 3, 6), interp)
        return 0.5 * (a + a.T), c


#: The resistance models by name (``Filament(hydrodynamics=...)``, the config's
#: ``hydrodynamics.<name>.model``).
RESISTANCE_MODELS = {model.name: model for model in (RFT(), Stokeslets())}


def _sphere_twist_resistance(centre: npt.ArrayLike, radius: float,
                             viscosity: float) -> np.ndarray:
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
