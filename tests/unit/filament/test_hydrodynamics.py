"""N-link RFT filament: closed forms, symmetries, convergence, an independent quadrature."""

import numpy as np
import pytest
from numpy.polynomial.legendre import leggauss

from oddehd.filament.hydrodynamics import Filament, spd_inverse
from oddehd.filament.kinematics import centreline, joint_positions, link_angles



def brute_force_resistance(filament, sigma, origin=(0.0, 0.0), angle=0.0):
    """M from first principles: Gauss quadrature of the power-conjugate RFT forces.

    Each column of M is the generalised force of a unit rate of one coordinate;
    the point velocities come from finite differences of the centreline, not
    from the kinematics used in the library.
    """
    h = filament.link_length
    xg, wg = leggauss(3)  # exact for the quadratic integrands on a link
    xi = (xg + 1) * h / 2

    def points(z):
        theta = link_angles(z[3:], z[2])
        nodes = centreline(z[3:], z[:2], z[2])
        t = np.stack([np.cos(theta), np.sin(theta)], -1)
        return nodes[:-1, None, :] + xi[None, :, None] * t[:, None, :], t

    z0 = np.concatenate([origin, [angle], sigma])
    x0, t = points(z0)
    nrm = np.stack([-t[:, 1], t[:, 0]], -1)
    eps = 1e-6
    vel = []
    for c in range(z0.size):
        dz = np.zeros_like(z0)
        dz[c] = eps
        vel.append((points(z0 + dz)[0] - points(z0 - dz)[0]) / (2 * eps))
    vel = np.array(vel)  # (column, link, gauss point, 2)
    ut = np.einsum("clgx,lx->clg", vel, t)
    un = np.einsum("clgx,lx->clg", vel, nrm)
    w = wg * h / 2
    return np.einsum("alg,blg,g->ab", ut, ut, w) * filament.xi_par + np.einsum(
        "alg,blg,g->ab", un, un, w
    ) * filament.xi_perp


def test_resistance_matches_first_principles_quadrature(rng):
    f = Filament(7, 2.0, drag_ratio=0.7)
    sigma = 0.6 * rng.normal(size=6)
    m = f.resistance(sigma, origin=(0.3, -0.2), angle=0.4)
    np.testing.assert_allclose(m, brute_force_resistance(f, sigma, (0.3, -0.2), 0.4),
                               rtol=1e-7, atol=1e-7 * np.abs(m).max())


@pytest.mark.parametrize("n_links", [3, 10, 41])
def test_resistance_symmetric_positive_definite(n_links, rng):
    f = Filament(n_links, 3.0)
    m = f.resistance(0.4 * rng.normal(size=n_links - 1))
    np.testing.assert_allclose(m, m.T, rtol=0, atol=1e-13 * np.abs(m).max())
    assert np.linalg.eigvalsh(m).min() > 0


def test_straight_filament_closed_forms():
    f = Filament(16, 2.5, drag_ratio=0.5)
    m = f.resistance(np.zeros(15))
    xp, xn = f.xi_par, f.xi_perp
    assert m[0, 0] == pytest.approx(xp)  # lengthwise force, xi_par * ell
    assert m[1, 1] == pytest.approx(xn)  # sideways force, xi_perp * ell
    assert m[2, 2] == pytest.approx(xn / 3)  # torque about the end, xi_perp ell^3 / 3
    assert m[1, 2] == pytest.approx(xn / 2)  # force-torque coupling, xi_perp ell^2 / 2
    assert m[0, 1] == pytest.approx(0.0, abs=1e-12)
    # Joint k rotates the distal part [s_k, 1] about s_k: torque xi_perp (1 - s_k)^3 / 3.
    s = joint_positions(16)
    np.testing.assert_allclose(np.diag(m)[3:], xn * (1 - s) ** 3 / 3)


def test_sperm_number_sets_drag():
    f = Filament(10, 3.0)
    assert f.xi_perp == pytest.approx(81.0) and f.xi_par == pytest.approx(40.5)


def test_the_config_adapter_puts_the_sperm_number_in_the_normal_forms_units():
    """xi_perp = Sp**4 |ke| / |ko| (the paper's units: force |ke|, time 1/|ko|)."""
    from oddehd.analysis.config import build_filament

    f = build_filament({"n_links": 10, "sperm_number": 3.0, "drag_ratio": 0.5},
                       {"ke": -2.0, "ko": 0.5})
    assert f.xi_perp == pytest.approx(81.0 * 4.0, rel=1e-14)
    assert build_filament({"n_links": 10, "sperm_number": 3.0, "drag_ratio": 0.5},
                          {"ke": -1.0, "ko": 1.0}) == Filament(10, 3.0)


def inverse_rounding_floor(m):
    """What rounding alone leaves in a computed inverse of ``m``: cond(m) eps ||m^-1||
    (first-order perturbation of an inverse by a backward error of eps ||m||).  M of a
    20-link filament has cond ~ 1e6, so its small entries carry no 1e-7 relative digits."""
    return np.linalg.cond(m) * np.finfo(float).eps * np.linalg.norm(np.linalg.inv(m), 2)


@pytest.mark.parametrize("clamped", [False, True])
def test_shape_mobility_independent_of_rigid_placement(clamped, rng):
    f = Filament(12, 3.0)
    sigma = 0.3 * rng.normal(size=11)
    q = f.shape_mobility(sigma, clamped)
    m = f.resistance(sigma, origin=(2.0, -1.0), angle=1.3)
    block = m[3:, 3:] if clamped else m
    q_lab = np.linalg.inv(block) if clamped else np.linalg.inv(block)[3:, 3:]
    np.testing.assert_allclose(q_lab, q, rtol=0, atol=inverse_rounding_floor(block))


def test_free_mobility_is_shape_block_of_inverse(rng):
    f = Filament(20, 3.0)
    sigma = 0.2 * rng.normal(size=19)
    m = f.resistance(sigma)
    np.testing.assert_allclose(f.shape_mobility(sigma), np.linalg.inv(m)[3:, 3:],
                               rtol=0, atol=inverse_rounding_floor(m))


@pytest.mark.parametrize("clamped", [False, True])
def test_mirror_symmetry(clamped, rng):
    f = Filament(15, 2.0)
    sigma = 0.5 * rng.normal(size=14)
    np.testing.assert_allclose(
        f.shape_mobility(sigma, clamped), f.shape_mobility(-sigma, clamped), rtol=1e-10
    )


def test_free_swimmer_is_symmetric_under_reversal(rng):
    # Relabelling base <-> tip maps sigma -> -reverse(sigma) and torques likewise.
    f = Filament(9, 2.0)
    sigma = 0.5 * rng.normal(size=8)
    q = f.shape_mobility(sigma)
    np.testing.assert_allclose(f.shape_mobility(-sigma[::-1]), q[::-1, ::-1], rtol=0,
                               atol=inverse_rounding_floor(f.resistance(sigma)))


def test_shape_mobility_converges_with_n_links():
    """kappa_dot(s) = (Q m)(s) / h for a smooth moment m(s) on a smooth shape."""
    probe = np.array([0.25, 0.5, 0.75])
    values = []
    for n in (20, 40, 80, 160):
        f = Filament(n, 2.0)
        s = joint_positions(n)
        sigma = 4.0 * np.sin(2 * np.pi * s) / n  # curvature 4 sin(2 pi s)
        kdot = f.shape_mobility(sigma) @ np.cos(np.pi * s) ** 2 / f.link_length
        values.append(np.interp(probe, s, kdot))
    diffs = [np.abs(b - a).max() for a, b in zip(values, values[1:])]
    assert diffs[-1] < 0.02 * np.abs(values[-1]).max()
    assert diffs[0] / diffs[1] > 1.7 and diffs[1] / diffs[2] > 1.7  # at least first order


def continuum_rigid_velocity(kappa, kappa_dot, xi_par, xi_perp, n_quad=4000):
    """Independent fine RFT quadrature for a continuous filament (base frame).

    Tangent angle psi(s) = int_0^s kappa, body frame: base at the origin,
    psi(0) = 0.  Solves zero total force and torque for (U, Omega).
    """
    xg, wg = leggauss(8)
    edges = np.linspace(0, 1, n_quad // 8 + 1)
    s = ((xg[None, :] + 1) / 2 * np.diff(edges)[:, None] + edges[:-1, None]).ravel()
    w = (wg[None, :] / 2 * np.diff(edges)[:, None]).ravel()
    fine = np.linspace(0, 1, 40001)
    cum = lambda g: np.concatenate([[0], np.cumsum((g[1:] + g[:-1]) / 2 * np.diff(fine))])
    psi_f = cum(kappa(fine))
    psid_f = cum(kappa_dot(fine))
    t_f = np.stack([np.cos(psi_f), np.sin(psi_f)], -1)
    n_f = np.stack([-t_f[:, 1], t_f[:, 0]], -1)
    x_f = np.stack([cum(t_f[:, 0]), cum(t_f[:, 1])], -1)
    udef_f = np.stack([cum(psid_f * n_f[:, 0]), cum(psid_f * n_f[:, 1])], -1)
    interp = lambda a: np.stack([np.interp(s, fine, a[:, k]) for k in range(2)], -1)
    psi = np.interp(s, fine, psi_f)
    t = np.stack([np.cos(psi), np.sin(psi)], -1)
    nrm = np.stack([-t[:, 1], t[:, 0]], -1)
    x, udef = interp(x_f), interp(udef_f)
    # u = U + Omega e_z x X + u_def; columns for U_x, U_y, Omega, then u_def.
    cols = [np.tile([1.0, 0.0], (s.size, 1)), np.tile([0.0, 1.0], (s.size, 1)),
            np.stack([-x[:, 1], x[:, 0]], -1), udef]

    def force(u):
        f = -(xi_par * np.sum(u * t, -1)[:, None] * t
              + xi_perp * np.sum(u * nrm, -1)[:, None] * nrm)
        return np.array([w @ f[:, 0], w @ f[:, 1], w @ (x[:, 0] * f[:, 1] - x[:, 1] * f[:, 0])])

    a = np.stack([force(c) for c in cols[:3]], -1)
    return np.linalg.solve(a, -force(cols[3]))


def test_swimming_velocity_converges_to_continuum_quadrature():
    kappa0, nu, omega, t = 5.0, 3 * np.pi, 1.0, 0.7
    kappa = lambda s: kappa0 * np.sin(nu * s - omega * t)
    kappa_dot = lambda s: -kappa0 * omega * np.cos(nu * s - omega * t)
    ref = continuum_rigid_velocity(kappa, kappa_dot, 40.5, 81.0)
    velocities, errors = [], []
    for n in (20, 40, 80, 160):
        f = Filament(n, 3.0)
        s = joint_positions(n)
        velocities.append(f.rigid_velocity(kappa(s) / n, kappa_dot(s) / n))
        errors.append(np.abs(velocities[-1] - ref).max() / np.abs(ref).max())
    assert errors[-1] < 0.04
    assert all(1.8 < a / b < 2.2 for a, b in zip(errors, errors[1:]))  # first order in 1/N
    # Richardson extrapolation of the first-order error lands on the continuum.
    extrapolated = 2 * velocities[-1] - velocities[-2]
    assert np.abs(extrapolated - ref).max() / np.abs(ref).max() < 2e-3


def test_rigid_velocity_is_force_free(rng):
    f = Filament(11, 3.0)
    sigma, sigma_dot = 0.3 * rng.normal(size=10), rng.normal(size=10)
    m = f.resistance(sigma)
    z_dot = np.concatenate([f.rigid_velocity(sigma, sigma_dot), sigma_dot])
    np.testing.assert_allclose((m @ z_dot)[:3], 0.0, atol=1e-10 * np.abs(m).max())


def test_spd_inverse(rng):
    a = rng.normal(size=(6, 6))
    a = a @ a.T + np.eye(6)
    np.testing.assert_allclose(spd_inverse(a), np.linalg.inv(a), rtol=1e-10)
    with pytest.raises(np.linalg.LinAlgError, match="positive definite"):
        spd_inverse(-a)


@pytest.mark.parametrize("kwargs, match", [
    ({"n_links": 2, "sperm_number": 1.0}, "n_links"),
    ({"n_links": 5.5, "sperm_number": 1.0}, "n_links"),
    ({"n_links": 5, "sperm_number": 0.0}, "sperm_number"),
    ({"n_links": 5, "sperm_number": 1.0, "drag_ratio": -1}, "drag_ratio"),
])
def test_bad_filament_parameters(kwargs, match):
    with pytest.raises(ValueError, match=match):
        Filament(**kwargs)


def test_wrong_sigma_length():
    with pytest.raises(ValueError, match=r"shape \(4,\)"):
        Filament(5, 1.0).resistance(np.zeros(3))
