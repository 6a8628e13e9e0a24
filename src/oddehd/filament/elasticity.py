"""Intrinsic elasticity and the odd-elastic (odd-bending) modulus.

``K = Q^{-1} W K_hat W^{-1}`` (Eq. I01) evaluated at ``sigma = sigma0 + W q``,
so that ``sigma_dot = -Q K (sigma - sigma0)`` (Eq. F06a) reproduces the
normal-form dynamics.  The odd-elastic modulus (Eq. I21b, discretised as in
Eq. I02a3) is

    kappa(nu_hat) = sum_{alpha beta} (K_{alpha beta} / dl) exp(-i nu_hat (s_alpha - s_beta)) dl**2

with ``s_alpha`` the joint positions and ``dl = 1 / n_links`` the joint
spacing.  Its real part is the transform of the symmetric (reciprocal) part of
``K`` and is even in ``nu_hat``; its imaginary part is the transform of the
antisymmetric (non-reciprocal) part and is odd.
"""

from __future__ import annotations

import warnings
from collections.abc import Callable, Sequence
from typing import Protocol

import numpy as np
import numpy.typing as npt
import xarray as xr

from ..errors import GeometryWarning, SparseCircleWarning
from .hydrodynamics import Filament
from .shape_basis import ShapeBasis


class ApparentElasticity(Protocol):
    """What the mechanics need of a normal form
    (:class:`oddehd.stochastic.normal_form.NormalForm`): its ``K_hat(q)``."""

    def apparent_elasticity(self, q: npt.ArrayLike) -> np.ndarray: ...


#: Smallest fraction of a circle's phase samples that must describe shapes the model
#: takes for its average to stand for the circle; below it the modulus is NaN.
MIN_PHASE_FRACTION = 0.9


def _too_sparse(r: float, kept: int, samples: int, min_phase_fraction: float) -> bool:
    """Whether a circle keeps fewer than ``min_phase_fraction`` of its phase samples
    (then with a :class:`SparseCircleWarning`)."""
    if kept >= min_phase_fraction * samples and kept:
        return False
    warnings.warn(f"r = {r:g}: only {kept} of {samples} phase samples ({kept / samples:.0%}) "
                  f"are shapes the model takes, below min_phase_fraction = "
                  f"{min_phase_fraction:g}: the modulus there is NaN", SparseCircleWarning,
                  stacklevel=3)
    return True


def intrinsic_elasticity(filament: Filament, basis: ShapeBasis,
                         normal_form: ApparentElasticity, q: npt.ArrayLike,
                         clamped: bool = False) -> np.ndarray:
    """Intrinsic elastic matrix ``K(q) = Q^{-1}(sigma) W K_hat(q) W^{-1}``.

    Parameters
    ----------
    filament : oddehd.filament.hydrodynamics.Filament
    basis : ShapeBasis
    normal_form : oddehd.stochastic.normal_form.NormalForm
    q : array_like, shape (n_joints,)
        Apparent shape coordinates.
    clamped : bool
        Clamped base instead of a free swimmer.

    Returns
    -------
    numpy.ndarray, shape (n_joints, n_joints)
    """
    w = basis.W.values
    q = np.asarray(q, dtype=float)
    sigma = basis.sigma0.values + w @ q
    k_hat_w_inv = np.linalg.solve(w.T, normal_form.apparent_elasticity(q).T).T
    return filament.shape_resistance(sigma, clamped) @ w @ k_hat_w_inv


def odd_elastic_modulus(k: npt.ArrayLike, s: npt.ArrayLike, nu_hat: npt.ArrayLike,
                        dl: float) -> np.ndarray:
    """Odd-elastic modulus of an elastic matrix.

    Parameters
    ----------
    k : array_like, shape (n, n)
        Elastic matrix ``K_{alpha beta}``.
    s : array_like, shape (n,)
        Lagrangian positions ``s_alpha``.
    nu_hat : array_like
        Wavenumbers (radians per unit length).
    dl : float
        Spacing ``Delta l`` of the material points.

    Returns
    -------
    numpy.ndarray (complex), shape (len(nu_hat),)
    """
    phase = np.exp(-1j * np.outer(np.asarray(nu_hat, float), np.asarray(s, float)))
    return dl * np.einsum("na,ab,nb->n", phase, np.asarray(k, float), phase.conj())


def passive_bending_modulus(bending_rigidity: float, n_links: int) -> float:
    """Odd-elastic modulus of a passive filament of bending rigidity ``B`` on ``n_links``
    links: ``(n_links - 1) B`` at every ``nu_hat`` (real).

    Its joints are springs ``K = (B / dl) I`` (the moment ``B`` times the curvature
    ``sigma / dl``; their relaxation converges to the Euler-Bernoulli beam's), so
    :func:`odd_elastic_modulus` sums ``dl B / dl`` over the ``n_links - 1`` joints.  The
    modulus of joint torques grows with the number of links (the density ``K / dl`` of
    the paper's Eq. I02a3 has no continuum limit for them: docs/errata.md), so a modulus
    is compared with a bending rigidity through this, at the same ``n_links``.

    Parameters
    ----------
    bending_rigidity : float
        In the units the modulus is wanted in (pN um^2 for a modulus in pN um^2).
    n_links : int
        At least 2.

    Returns
    -------
    float
    """
    if int(n_links) < 2:
        raise ValueError(f"a filament with joints needs at least 2 links, got {n_links}")
    return (int(n_links) - 1) * float(bending_rigidity)


def modulus_on_circles(filament: Filament, basis: ShapeBasis,
                       normal_form: ApparentElasticity, radii: Sequence[float], n_phase: int,
                       nu_hat: npt.ArrayLike, clamped: bool = False,
                       progress: Callable[[int, int], None] | None = None,
                       min_phase_fraction: float = MIN_PHASE_FRACTION) -> xr.Dataset:
    """Intrinsic elasticity and modulus averaged uniformly over circles in (q1, q2).

    The modulus is linear in ``K``, so the phase average of the modulus is the
    modulus of the phase-averaged ``K``.

    Parameters
    ----------
    filament : oddehd.filament.hydrodynamics.Filament
    basis : ShapeBasis
    normal_form : oddehd.stochastic.normal_form.NormalForm
    radii : sequence of float
        Radii ``r`` of the circles (``r = 0`` is the mean shape: computed once).
    n_phase : int
        Phase samples ``phi_j = 2 pi j / n_phase`` on each circle.
    nu_hat : array_like
        Wavenumbers (radians per unit length).
    clamped : bool
    progress : callable, optional
        Called as ``progress(done, total)`` after each phase sample.
    min_phase_fraction : float
        Below this fraction of kept phase samples a circle's ``K`` and modulus are
        NaN (with a :class:`SparseCircleWarning`): an average over part of a circle
        is not the circle's.

    Returns
    -------
    xarray.Dataset
        ``modulus_real``, ``modulus_imag`` on (``r``, ``nu_hat``) and the
        averaged matrix ``K`` on (``r``, ``s``, ``s_prime``), averaged over the
        phase samples whose shape the filament's hydrodynamics can describe
        (:meth:`oddehd.filament.hydrodynamics.Filament.geometry_problem`); the others are
        counted in ``n_excluded_phase_samples`` with a :class:`GeometryWarning`.
        Attribute ``min_phase_fraction``.
    """
    if n_phase < 1:
        raise ValueError(f"n_phase must be at least 1, got {n_phase}")
    s = basis.s.values
    q = np.zeros(s.size)  # one phase sample at a time: n_phase may be large
    k_mean = np.empty((len(radii), s.size, s.size))
    excluded = np.zeros(len(radii), dtype=int)
    total = len(radii) * n_phase
    for i, r in enumerate(radii):
        # Radius 0 is the mean shape at every phase: one sample stands for all.
        samples = 1 if r == 0 else n_phase
        weight = n_phase // samples  # phase samples each computed shape stands for
        k_sum, kept = np.zeros((s.size, s.size)), 0
        for j in range(samples):
            phi = 2.0 * np.pi * j / n_phase
            q[0], q[1] = r * np.cos(phi), r * np.sin(phi)
            # Shapes the hydrodynamics cannot describe are left out, and counted.
            problem = filament.geometry_problem(basis.sigma0.values + basis.W.values @ q)
            if problem is None:
                k_sum += intrinsic_elasticity(filament, basis, normal_form, q, clamped)
                kept += 1
            else:
                warnings.warn(f"r = {r:g}, phase {phi:.3f}: {problem}; phase sample "
                              "left out of the average", GeometryWarning, stacklevel=2)
            if progress is not None:
                progress(i * n_phase + (j + 1) * weight, total)
        excluded[i] = (samples - kept) * weight
        k_mean[i] = np.nan if _too_sparse(r, kept, samples, min_phase_fraction) else k_sum / kept
    nu_hat = np.asarray(nu_hat, dtype=float)
    kappa = np.stack(
        [odd_elastic_modulus(k, s, nu_hat, filament.link_length) for k in k_mean]
    )
    return xr.Dataset(
        {
            "modulus_real": (
                ("r", "nu_hat"),
                kappa.real,
                {"long_name": "real (reciprocal, even) part of the odd-bending modulus",
                 "units": "1"},
            ),
            "modulus_imag": (
                ("r", "nu_hat"),
                kappa.imag,
                {"long_name": "imaginary (non-reciprocal, odd) part of the odd-bending modulus",
                 "units": "1"},
            ),
            "K": (
                ("r", "s", "s_prime"),
                k_mean,
                {"long_name": "phase-averaged intrinsic elastic matrix", "units": "1"},
            ),
            "n_excluded_phase_samples": (
                "r",
                excluded,
                {"long_name": "phase samples left out (shape outside the hydrodynamic "
                              "model: self-crossing or inside the head)", "units": "1"},
            ),
        },
        coords={
            "r": ("r", np.asarray(radii, float),
                  {"long_name": "radius in the (q1, q2) plane", "units": "1"}),
            "nu_hat": ("nu_hat", nu_hat,
                       {"long_name": "wavenumber across the diagonal "
                                     "(radians per flagellum length)",
                        "units": "rad"}),
            "s": basis.s,
            "s_prime": ("s_prime", s, {"long_name": "arclength of the joint", "units": "1"}),
        },
        attrs={"min_phase_fraction": float(min_phase_fraction)},
    )


#: The parts of ``K_hat`` on a circle of (q1, q2): ``(ke + kn r^2) delta + (ko + kno r^2)
#: epsilon`` on the plane and ``kd`` on the damped modes.
ELASTIC_PARTS = ("even", "odd", "damped")


def elastic_parts_on_circles(filament: Filament, basis: ShapeBasis, radii: Sequence[float],
                             n_phase: int, clamped: bool = False,
                             min_phase_fraction: float = MIN_PHASE_FRACTION
                             ) -> tuple[np.ndarray, np.ndarray]:
    """Phase averages of ``Q^{-1}(sigma) W P W^{-1}`` for the three parts ``P`` of ``K_hat``.

    ``K_hat`` depends on q only through ``r``, so on a circle the phase-averaged
    ``K`` of any normal form is ``a E + b O + kd D`` with ``a = ke + kn r^2``,
    ``b = ko + kno r^2`` and the parts ``E, O, D`` returned here: one pass over the
    shapes serves every set of constants (the draws of an error band).  On the
    limit cycle ``a = 0`` and ``b`` is the beat's angular frequency.

    Parameters
    ----------
    filament, basis, radii, n_phase, clamped, min_phase_fraction :
        As :func:`modulus_on_circles`.

    Returns
    -------
    (numpy.ndarray, numpy.ndarray)
        Parts of shape (radius, 3, n, n) in the order of :data:`ELASTIC_PARTS`
        (NaN where no phase sample is kept), and the phase samples left out per
        radius (with a :class:`GeometryWarning` each, as in :func:`modulus_on_circles`).
    """
    w = basis.W.values
    n = w.shape[0]
    projectors = np.zeros((3, n, n))
    projectors[0, :2, :2] = np.eye(2)
    projectors[1, :2, :2] = [[0.0, 1.0], [-1.0, 0.0]]  # epsilon_12 = +1, as K_hat's
    projectors[2, 2:, 2:] = np.eye(n - 2)
    # W P W^-1 for each part, computed once.
    mapped = np.stack([np.linalg.solve(w.T, (w @ p).T).T for p in projectors])
    parts = np.empty((len(radii), 3, n, n))
    excluded = np.zeros(len(radii), dtype=int)
    for i, r in enumerate(radii):
        samples = 1 if r == 0 else int(n_phase)
        total, kept = np.zeros((n, n)), 0
        for j in range(samples):
            phi = 2.0 * np.pi * j / n_phase
            sigma = basis.sigma0.values + r * (np.cos(phi) * w[:, 0] + np.sin(phi) * w[:, 1])
            problem = filament.geometry_problem(sigma)
            if problem is None:
                total = total + filament.shape_resistance(sigma, clamped)
                kept += 1
            else:
                warnings.warn(f"r = {r:g}, phase {phi:.3f}: {problem}; phase sample "
                              "left out of the average", GeometryWarning, stacklevel=2)
        excluded[i] = (samples - kept) * (int(n_phase) // samples)
        parts[i] = (np.nan if _too_sparse(r, kept, samples, min_phase_fraction)
                    else (total / kept) @ mapped)
    return parts, excluded
