"""Regularized Stokeslets: the method against exact drags, and the filament built on it."""

import dataclasses

import numpy as np
import pytest

from oddehd.filament.hydrodynamics import Filament, viscosity
from oddehd.filament.stokeslets import (
    LINE_BLOB_PER_RADIUS,
    cylinder_drag,
    regularized_stokeslet,
    rigid_resistance,
    sphere_surface,
    spheroid_drag,
)


@pytest.mark.parametrize("n_points", [200, 400])
def test_sphere_drag(n_points):
    """A few hundred surface Stokeslets: 6 pi mu a within 2 %, 8 pi mu a^3 within 3 %."""
    a, mu = 0.7, 1.3
    x, eps = sphere_surface(n_points, a)
    r = rigid_resistance(x, eps, mu)
    assert r[0, 0] == pytest.approx(6 * np.pi * mu * a, rel=0.02)
    assert r[1, 1] == pytest.approx(6 * np.pi * mu * a, rel=0.02)
    assert r[2, 2] == pytest.approx(8 * np.pi * mu * a**3, rel=0.03)
    assert np.abs(r[:2, 2]).max() < 1e-3 * r[0, 0]  # centred: translation and rotation decouple


def test_sphere_drag_converges():
    errors = [abs(rigid_resistance(*sphere_surface(n, 1.0), 1.0)[2, 2] / (8 * np.pi) - 1)
              for n in (100, 200, 400, 800)]
    assert np.all(np.diff(errors) < 0), errors


def test_spheroid_formulas_reduce_to_the_sphere():
    """Chwang & Wu's closed forms at vanishing eccentricity: 6 pi mu a and 8 pi mu a^3."""
    par, perp, rot = spheroid_drag(2.0, 1.0 - 1e-6)
    assert par == pytest.approx(6 * np.pi, rel=1e-5) and perp == pytest.approx(6 * np.pi, rel=1e-5)
    assert rot == pytest.approx(8 * np.pi, rel=1e-5)
    # Slender limit: perpendicular drag twice the parallel one, up to 1/log corrections.
    par, perp, _ = spheroid_drag(1.0, 1e-6)
    assert perp / par == pytest.approx(2.0, rel=0.1)


def rod(length, radius, points_per_blob=3):
    """Drags of a straight line of blobs (eps = a) along x: along, across, rotation."""
    eps = LINE_BLOB_PER_RADIUS * radius
    n = int(np.ceil(points_per_blob * length / eps))
    s = ((np.arange(n) + 0.5) / n - 0.5) * length
    x = np.column_stack([s, np.zeros(n), np.zeros(n)])
    r = rigid_resistance(x, np.full(n, eps), 1.0)
    return r[0, 0], r[1, 1], r[2, 2]


@pytest.mark.parametrize("aspect", [20, 50, 100, 200])
def test_rod_has_the_drag_of_a_prolate_spheroid(aspect):
    """eps = a: translation within 3 % of the exact spheroid for aspect ratios
    (length / diameter) 20-200, rotation within 10 % from 100 on."""
    length, radius = 1.0, 0.5 / aspect
    par, perp, rot = rod(length, radius)
    exact = spheroid_drag(length, radius)
    assert par == pytest.approx(exact[0], rel=0.03)
    assert perp == pytest.approx(exact[1], rel=0.03)
    if aspect >= 100:
        assert rot == pytest.approx(exact[2], rel=0.10)
    # The cylinder of the same radius is 10-15 % draggier (eps = sqrt(e) a matches it).
    assert cylinder_drag(length, radius)[1] > 1.05 * exact[1]


def test_rod_drag_is_insensitive_to_the_point_density():
    """2 to 8 points per blob: the drag moves by less than 1 % (denser, the mobility
    becomes numerically singular: Cholesky fails near 16 per blob)."""
    drags = np.array([rod(1.0, 0.01, k)[1] for k in (2, 4, 8)])
    assert np.ptp(drags) / drags.mean() < 0.01, drags


def test_mobility_is_symmetric_positive_definite_and_reduced_by_symmetry():
    """Points in the plane z = 0 lose their z row; the rest of the matrix is the full one."""
    x, eps = sphere_surface(60, 0.2, centre=(0.5, 0.0, 0.0))
    line = np.column_stack([np.linspace(0, 0.3, 20), np.zeros(20), np.zeros(20)])
    pts = np.concatenate([line, x])
    e = np.concatenate([np.full(20, 0.01), eps])
    planar = np.arange(len(pts)) < 20
    full = regularized_stokeslet(pts, e, 1.0)
    reduced = regularized_stokeslet(pts, e, 1.0, planar=planar)
    keep = np.ones((len(pts), 3), bool)
    keep[planar, 2] = False
    np.testing.assert_allclose(reduced, full[np.ix_(keep.ravel(), keep.ravel())])
    np.testing.assert_allclose(full, full.T)
    assert np.linalg.eigvalsh(reduced).min() > 0


STRAIGHT = np.zeros(39)


def stokeslet_filament(**kw):
    return Filament(40, 3.0, **({"hydrodynamics": "stokeslets"} | kw))


def test_straight_filament_has_the_rft_drag_across_it():
    """viscosity(): the Stokeslet filament's drag across it is xi_perp (within the 2 %
    discretisation error of the rod); along it, it is not tied to RFT's drag ratio."""
    f = stokeslet_filament()
    m = f.resistance(STRAIGHT)
    assert m[1, 1] == pytest.approx(f.xi_perp, rel=0.03)
    assert 0.55 < m[0, 0] / m[1, 1] < 0.7  # slender-body value at aspect ratio 50
    assert f.viscosity == pytest.approx(viscosity(f.xi_perp, 0.01))


def test_stokeslet_resistance_symmetric_positive_definite():
    sigma = np.random.default_rng(1).normal(0, 0.1, 39)
    for kw in ({}, {"head_radius": 0.05}):
        m = stokeslet_filament(**kw).resistance(sigma, origin=(0.2, -0.1), angle=0.3)
        np.testing.assert_allclose(m, m.T, atol=1e-12 * np.abs(m).max())
        assert np.linalg.eigvalsh(m).min() > 0


def test_a_shape_with_nan_is_refused_not_factorized():
    """LAPACK's Cholesky factorizes a NaN matrix without complaint: the points are checked."""
    sigma = STRAIGHT.copy()
    sigma[7] = np.nan
    for kw in ({}, {"head_radius": 0.05}):
        with pytest.raises(ValueError, match="NaN or infinite"):
            stokeslet_filament(**kw).resistance(sigma)


def test_placement_invariance():
    """The shape mobility does not depend on where the filament is or how it is turned."""
    sigma = np.random.default_rng(2).normal(0, 0.1, 39)
    f = stokeslet_filament(head_radius=0.05)
    a = f.resistance(sigma)
    b = f.resistance(sigma, origin=(1.0, 2.0), angle=1.1)
    qa, qb = (m[3:, 3:] - m[3:, :3] @ np.linalg.solve(m[:3, :3], m[:3, 3:]) for m in (a, b))
    np.testing.assert_allclose(qa, qb, rtol=1e-9, atol=1e-11 * np.abs(qa).max())


def test_shape_resistance_converges_in_points_per_link():
    """Q^-1 (what the modulus uses) changes by less than 2 % per doubling of the points,
    less at each doubling."""
    sigma = np.random.default_rng(3).normal(0, 0.1, 39)
    q = [Filament(40, 3.0, hydrodynamics="stokeslets", points_per_link=k).shape_resistance(
        sigma) for k in (3, 6, 12)]
    change = [np.abs(q[i + 1] - q[i]).max() / np.abs(q[-1]).max() for i in range(2)]
    assert change[1] < change[0] < 0.02, change


def test_no_head_is_plain_rft_exactly():
    sigma = np.random.default_rng(4).normal(0, 0.1, 39)
    a = Filament(40, 3.0).resistance(sigma, (0.1, 0.2), 0.3)
    b = Filament(40, 3.0, head_radius=0.0, filament_radius=0.03).resistance(sigma, (0.1, 0.2), 0.3)
    np.testing.assert_array_equal(a, b)


def test_rft_head_adds_stokes_drag_of_a_sphere():
    """RFT + head: the rigid block gains 6 pi mu a and 8 pi mu a^3 about the head's
    centre (no interaction), the shape block is unchanged."""
    f, g = Filament(40, 3.0), Filament(40, 3.0, head_radius=0.05)
    a, b = f.resistance(STRAIGHT), g.resistance(STRAIGHT)
    mu, r = g.viscosity, 0.05
    assert b[0, 0] - a[0, 0] == pytest.approx(6 * np.pi * mu * r, rel=1e-12)
    # Rotation about the base: the centre, r behind it, moves at omega r.
    assert b[2, 2] - a[2, 2] == pytest.approx(8 * np.pi * mu * r**3 + 6 * np.pi * mu * r**3,
                                              rel=1e-12)
    np.testing.assert_array_equal(a[3:, 3:], b[3:, 3:])


def test_a_far_head_stops_interacting():
    """Stokeslets: with the head far from the filament the resistance tends to the sum of
    the filament's and the head's own, the difference falling like 1 / distance."""
    f = stokeslet_filament(head_radius=0.05, head_points=100)
    alone = stokeslet_filament().resistance(STRAIGHT)
    errors = []
    for d in (2.0, 4.0, 8.0, 16.0):
        centre = np.array([-d, 0.0])
        pts, eps = sphere_surface(100, 0.05, centre=(*centre, 0.0))
        head = rigid_resistance(pts, eps, f.viscosity)
        separate = alone.copy()
        separate[:3, :3] += head  # the head moves with (x1, y1, theta1); base at the origin
        together = f.resistance_model.resistance(f, STRAIGHT, (0.0, 0.0), 0.0, head_centre=centre)
        # The translational drags (the shape block's error falls faster still).
        errors.append(np.abs(np.diag(together - separate)[:2] / np.diag(separate)[:2]).max())
    ratios = np.array(errors[:-1]) / np.array(errors[1:])
    assert np.all((ratios > 1.6) & (ratios < 2.3)), (errors, ratios)


def loop_shape(n=40, turn=2.2 * np.pi):
    sigma = np.zeros(n - 1)
    sigma[n // 4: 3 * n // 4] = turn / (n // 2)
    return sigma


def test_geometry_guard():
    assert Filament(40, 3.0).geometry_problem(loop_shape()) == "the filament crosses itself"
    assert Filament(40, 3.0).geometry_problem(loop_shape(turn=0.5 * np.pi)) is None
    # A filament bent back onto its head.
    hook = np.zeros(39)
    hook[1:4] = np.pi / 3
    assert Filament(40, 3.0, head_radius=0.05).geometry_problem(hook) == \
        "the filament enters the head"
    assert Filament(40, 3.0).geometry_problem(hook) is None
    # Stokeslets: two parts closer than two radii overlap even if they do not cross.
    u_turn = np.zeros(39)
    u_turn[19] = np.pi * 0.999
    assert stokeslet_filament().geometry_problem(u_turn) == "two parts of the filament overlap"
    assert Filament(40, 3.0).geometry_problem(u_turn) is None


def test_the_circle_of_radius_zero_is_the_mean_shape():
    """r = 0 is one shape at every phase (computed once): its K is the intrinsic
    elasticity at q = 0, computed directly, and its excluded samples count every phase."""
    from oddehd.filament.elasticity import intrinsic_elasticity, modulus_on_circles
    from oddehd.errors import GeometryWarning, SparseCircleWarning
    from oddehd.stochastic.normal_form import NormalForm
    from oddehd.data.shape_basis import pca_basis
    from oddehd.data.waveforms import travelling_wave

    basis = pca_basis(travelling_wave(40, 3 * np.pi, 1.0))
    nf, f = NormalForm(), stokeslet_filament()
    calls = []
    ds = modulus_on_circles(f, basis, nf, radii=[0.0, 0.5], n_phase=6,
                            nu_hat=np.linspace(-20, 20, 11),
                            progress=lambda done, total: calls.append((done, total)))
    direct = intrinsic_elasticity(f, basis, nf, np.zeros(39))
    np.testing.assert_array_equal(ds.K.sel(r=0.0), direct)
    assert calls[-1] == (12, 12) and [d for d, _ in calls] == sorted(d for d, _ in calls)
    # A mean shape the model cannot describe: all six phase samples are left out.
    looped = dataclasses.replace(basis, sigma0=basis.sigma0 + 2 * np.pi / 39 * 1.1)
    with pytest.warns(GeometryWarning, match="crosses itself"), pytest.warns(
            SparseCircleWarning, match="0 of 1 phase samples"):
        bad = modulus_on_circles(Filament(40, 3.0), looped, nf, radii=[0.0], n_phase=6,
                                 nu_hat=np.linspace(-20, 20, 11))
    assert bad.n_excluded_phase_samples.values.tolist() == [6] and np.isnan(bad.K).all()


def test_excluded_phase_samples_are_counted_not_averaged():
    """modulus_on_circles leaves shapes outside the model out of the average, counts them
    and warns."""
    from oddehd.filament.elasticity import modulus_on_circles
    from oddehd.errors import GeometryWarning, SparseCircleWarning
    from oddehd.stochastic.normal_form import NormalForm
    from oddehd.data.shape_basis import pca_basis
    from oddehd.data.waveforms import travelling_wave

    basis = pca_basis(travelling_wave(40, 3 * np.pi, 1.0))
    f, nf = Filament(40, 3.0), NormalForm()
    with pytest.warns(GeometryWarning, match="crosses itself"), pytest.warns(
            SparseCircleWarning, match="min_phase_fraction"):
        big = modulus_on_circles(f, basis, nf, radii=[1.0, 12.0], n_phase=8,
                                 nu_hat=np.linspace(-20, 20, 11))
    excluded = big.n_excluded_phase_samples.values
    assert excluded[0] == 0 and 0 < excluded[1] <= 8
    assert np.all(np.isfinite(big.modulus_real.sel(r=1.0)))
