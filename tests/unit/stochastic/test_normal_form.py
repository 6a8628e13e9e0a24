"""Normal form as nonlinear odd elasticity against its closed forms."""

import numpy as np
import pytest

from oddehd.stochastic.normal_form import EPSILON, NormalForm, integrate_normal_form


@pytest.mark.parametrize("ke, ko, kn, kno, r0", [
    (-1.0, 1.0, 1.0, 0.0, 0.05),
    (-0.5, 2.0, 0.3, 0.7, 2.0),  # starts outside the limit cycle
    (0.4, 1.0, 1.0, -0.5, 1.2),  # stable origin: decays
    (0.0, 1.0, 2.0, 1.0, 0.8),  # degenerate ke = 0
])
def test_trajectory_matches_closed_form(ke, ko, kn, kno, r0):
    nf = NormalForm(ke, ko, kn, kno)
    t = np.linspace(0, 25, 501)
    q = integrate_normal_form(nf, [r0, 0.0], t)
    r = np.hypot(q.sel(mode=1), q.sel(mode=2))
    np.testing.assert_allclose(r, nf.radius(t, r0), rtol=1e-8, atol=1e-10)
    theta = np.unwrap(np.arctan2(q.sel(mode=2), q.sel(mode=1)))
    np.testing.assert_allclose(theta, nf.phase(t, r0), atol=1e-7)


def test_limit_cycle_radius_and_period():
    nf = NormalForm(ke=-2.0, ko=1.5, kn=0.5, kno=0.25)
    assert nf.limit_cycle_radius == pytest.approx(2.0)
    omega = 1.5 + 0.25 * 4.0
    assert nf.limit_cycle_period == pytest.approx(2 * np.pi / omega)
    # Started on the cycle the orbit stays on it and closes after one period.
    q = integrate_normal_form(nf, [2.0, 0.0], np.linspace(0, nf.limit_cycle_period, 201))
    np.testing.assert_allclose(np.hypot(q[:, 0], q[:, 1]), 2.0, rtol=1e-9)
    np.testing.assert_allclose(q[-1], [2.0, 0.0], atol=1e-8)
    # Counter-clockwise for ko > 0: q2 grows first.
    assert q[1, 1] > 0


def test_spiral_reaches_limit_cycle_from_near_origin():
    nf = NormalForm()
    t = np.linspace(0, 40, 2001)
    q = integrate_normal_form(nf, [0.05, 0.0], t)
    assert np.hypot(*q[-1, :2].values) == pytest.approx(1.0, abs=1e-9)


def test_apparent_elasticity_blocks():
    nf = NormalForm(ke=-1.0, ko=1.0, kn=2.0, kno=0.5, kd=0.3)
    q = np.array([0.6, 0.8, 0.1, -0.2])
    k = nf.apparent_elasticity(q)
    np.testing.assert_allclose(k[:2, :2], (-1 + 2.0) * np.eye(2) + (1 + 0.5) * EPSILON)
    np.testing.assert_allclose(k[2:, 2:], 0.3 * np.eye(2))
    np.testing.assert_allclose(k[:2, 2:], 0)
    np.testing.assert_allclose(k[2:, :2], 0)
    # Damped modes relax at rate kd.
    np.testing.assert_allclose(nf.rate(q)[2:], -0.3 * q[2:])


def test_no_limit_cycle_is_an_error():
    with pytest.raises(ValueError, match="ke < 0 < kn"):
        _ = NormalForm(ke=1.0).limit_cycle_radius
    with pytest.raises(ValueError, match="kd"):
        NormalForm(kd=-1.0)
    with pytest.raises(ValueError, match="length >= 2"):
        NormalForm().apparent_elasticity([1.0])


def test_the_sde_kernels_drift_is_the_normal_forms():
    """The numba kernel's copy of the drift (kept for speed) equals the one written form,
    NormalForm.planar_drift, on a grid and for odd and even constants of both signs."""
    from oddehd.stochastic.sde_kernels import _drift

    g = np.linspace(-2.0, 2.0, 9)
    for ke, ko, kn, kno in [(-1.0, 1.0, 1.0, 0.0), (0.3, -2.0, 0.5, 1.5), (-30, 80, 30, -15)]:
        nf = NormalForm(ke=ke, ko=ko, kn=kn, kno=kno)
        for q1 in g:
            for q2 in g:
                assert np.allclose(_drift(q1, q2, ke, ko, kn, kno), nf.planar_drift(q1, q2),
                                   rtol=1e-14, atol=1e-14)
