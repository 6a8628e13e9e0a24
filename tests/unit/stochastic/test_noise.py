"""Closed forms of Appendices A and B, each against quadrature or an exact limit."""

import warnings

import numpy as np
import pytest
from scipy.integrate import quad
from scipy.special import gamma

from oddehd.stochastic.noise import (
    NoisyLimitCycle,
    literal_tensor_radial_drift,
    small_noise_areal_velocity,
)
from oddehd.stochastic.normal_form import NormalForm

MULT = [(-1.0, 1.0, 1.0, 1.0, 0.3, 0.3), (-2.0, 0.5, 3.0, -0.7, 0.4, 1.1),
        (-1.0, 1.0, 0.5, 2.0, 1.5, 0.2)]  # the last has D_r > |ke|: singular at 0
ADD = [(-1.0, 1.0, 1.0, 1.0, 0.3), (0.8, 1.0, 2.0, 0.5, 0.2), (-0.5, 2.0, 0.7, -1.0, 0.05)]


def qmoment(density, n):
    return quad(lambda r: r**n * density(r), 0, np.inf, limit=200)[0]


@pytest.mark.parametrize("p", MULT)
def test_multiplicative_density_normalised_and_moments(p):
    m = NoisyLimitCycle.multiplicative(NormalForm(*p[:4]), *p[4:])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        assert qmoment(m.radial_density, 0) == pytest.approx(1.0, rel=1e-7)
        assert quad(lambda r: 2 * np.pi * r * m.areal_density(r), 0, np.inf)[0] == \
            pytest.approx(1.0, rel=1e-7)
    for n in (2, 4, 6):
        assert m.moment(n) == pytest.approx(qmoment(m.radial_density, n), rel=1e-7)
    ke, ko, kn, kno, d_r, _ = p
    # Eq. N26: <r^2> = |ke|/kn, <r^4> = |ke|/kn (|ke|/kn + 2 D_r/kn).
    assert m.moment(2) == pytest.approx(-ke / kn)
    assert m.moment(4) == pytest.approx(-ke / kn * (-ke / kn + 2 * d_r / kn))
    assert m.areal_velocity == pytest.approx(ko / 2 * m.moment(2) + kno / 2 * m.moment(4))


def test_multiplicative_density_matches_its_fokker_planck_equation():
    """Zero radial flux of A04a: (f_r + D g g') P - D d/dr (g^2 P) = 0 with g = r."""
    ke, kn, d_r = -1.3, 0.8, 0.4
    m = NoisyLimitCycle.multiplicative(NormalForm(ke, 1.0, kn, 0.0), d_r, 1.0)
    r = np.linspace(0.2, 2.5, 200)
    h = 1e-5
    p = m.radial_density
    flux = (-(ke + kn * r**2) * r + d_r * r) * p(r) - d_r * (
        (r + h) ** 2 * p(r + h) - (r - h) ** 2 * p(r - h)) / (2 * h)
    assert np.abs(flux).max() < 1e-7


def test_paper_normalisation_n25b_is_not_a_normalisation():
    m = NoisyLimitCycle.multiplicative(NormalForm(-1.0, 1.0, 1.0, 1.0), 0.3, 0.3)
    a, b = 1 / 0.3, 1 / 0.6
    ours = b ** (a / 2) / (np.pi * gamma(a / 2))  # per dr dtheta, as N24b
    assert ours == pytest.approx(m.radial_density(1.0) / (2 * np.pi) / (np.exp(-b)))
    # N25b differs from it by sqrt(2 / b) = 2 sqrt(D_r / kn): equal only when kn = 4 D_r.
    assert m.paper_normalisation_n25b() / ours == pytest.approx(np.sqrt(2 / b))
    assert abs(m.paper_normalisation_n25b() / ours - 1) > 0.05
    equal = NoisyLimitCycle.multiplicative(NormalForm(-1.0, 1.0, 1.2, 1.0), 0.3, 0.3)
    a, b = 1 / 0.3, 1.2 / 0.6
    assert equal.paper_normalisation_n25b() == pytest.approx(
        b ** (a / 2) / (np.pi * gamma(a / 2)))


def test_peak_radii_and_the_singular_case():
    m = NoisyLimitCycle.multiplicative(NormalForm(-1.0, 1.0, 1.0, 1.0), 0.3, 0.3)
    r = np.linspace(1e-3, 3, 300001)
    assert r[np.argmax(m.radial_density(r))] == pytest.approx(np.sqrt(0.7), abs=1e-4)
    assert r[np.argmax(m.areal_density(r))] == pytest.approx(np.sqrt(0.4), abs=1e-4)
    s = NoisyLimitCycle.multiplicative(NormalForm(-1.0, 1.0, 1.0, 1.0), 1.5, 0.3)
    assert s.singular_at_origin
    with pytest.warns(UserWarning, match="singular at r = 0"):
        at_zero = s.radial_density(np.array([0.0, 0.5]))
    assert at_zero[0] == np.inf and np.isfinite(at_zero[1])
    with pytest.raises(ValueError, match="singular"):
        s.peak_radius()
    assert np.isfinite(s.moment(2)) and s.moment(2) == pytest.approx(1.0)


def test_ke_nonnegative_collapses_to_the_origin():
    m = NoisyLimitCycle.multiplicative(NormalForm(0.5, 1.2, 1.0, 1.0), 0.3, 0.4)
    assert m.collapses_to_origin
    assert m.areal_velocity == 0.0 and m.work_rate == 0.0
    assert m.entropy_production == pytest.approx(1.2**2 / 0.4)  # (ko)^2 / D_theta
    with pytest.raises(ValueError, match="delta at the origin"):
        m.radial_density(1.0)


@pytest.mark.parametrize("p", MULT[:2])
def test_multiplicative_entropy_production_and_work(p):
    ke, ko, kn, kno, d_r, d_t = p
    m = NoisyLimitCycle.multiplicative(NormalForm(*p[:4]), *p[4:])
    f2 = lambda r: (ko + kno * r**2) ** 2
    assert m.entropy_production == pytest.approx(qmoment(lambda r: f2(r) * m.radial_density(r),
                                                         0) / d_t, rel=1e-7)
    assert m.work_rate == pytest.approx(qmoment(lambda r: f2(r) * m.radial_density(r), 2),
                                        rel=1e-7)
    # Eq. E05 as printed has kno^2 (|ke|/kn + 2 D_r/kn) where <r^4> needs another |ke|/kn.
    paper_e05 = (ko**2 + 2 * ko * kno * -ke / kn + kno**2 * (-ke / kn + 2 * d_r / kn)) / d_t
    if kn != -ke:
        assert abs(paper_e05 - m.entropy_production) > 1e-3 * m.entropy_production
    else:
        assert paper_e05 == pytest.approx(m.entropy_production)


@pytest.mark.parametrize("p", ADD)
def test_additive_normalisation_and_moments(p):
    ke, ko, kn, kno, d = p
    a = NoisyLimitCycle.additive(NormalForm(*p[:4]), *p[4:])
    unnorm = lambda r: np.exp(-ke * r**2 / (2 * d) - kn * r**4 / (4 * d))
    z = quad(lambda r: 2 * np.pi * r * unnorm(r), 0, np.inf)[0]
    assert a.normalisation == pytest.approx(1 / z, rel=1e-9)  # Eq. N07b
    for n in (2, 4, 6):
        assert a.moment(n) == pytest.approx(qmoment(a.radial_density, n), rel=1e-8)
    n_st = a.normalisation
    assert a.J_o == pytest.approx(ko / 2 * (2 * np.pi * d / kn * n_st - ke / kn))  # N08b
    assert a.J_no == pytest.approx(kno / 2 * (2 * d / kn - ke / kn * (
        2 * np.pi * d / kn * n_st - ke / kn)))  # N15
    assert a.entropy_production == pytest.approx(a.work_rate / d)


def test_additive_density_is_stationary():
    """div(f P) - D lap P = 0 on a grid (Cartesian Fokker-Planck, additive noise)."""
    ke, ko, kn, kno, d = -1.0, 1.3, 0.9, 0.6, 0.25
    a = NoisyLimitCycle.additive(NormalForm(ke, ko, kn, kno), d)
    x = np.linspace(-2.5, 2.5, 501)
    h = x[1] - x[0]
    q1, q2 = np.meshgrid(x, x, indexing="ij")
    r2 = q1**2 + q2**2
    p = a.areal_density(np.sqrt(r2))
    f1 = -(ke + kn * r2) * q1 - (ko + kno * r2) * q2
    f2 = -(ke + kn * r2) * q2 + (ko + kno * r2) * q1
    div = np.gradient(f1 * p, h, axis=0) + np.gradient(f2 * p, h, axis=1)
    lap = np.gradient(np.gradient(p, h, axis=0), h, axis=0) + np.gradient(
        np.gradient(p, h, axis=1), h, axis=1)
    resid = (div - d * lap)[5:-5, 5:-5]
    assert np.abs(resid).max() < 2e-3 * np.abs(div).max()
    # And the steady current is j = r f_theta P e_theta (Eq. E01).
    j1, j2 = a.current(q1, q2)
    g1 = f1 * p - d * np.gradient(p, h, axis=0)
    np.testing.assert_allclose(j1[5:-5, 5:-5], g1[5:-5, 5:-5], atol=2e-3 * np.abs(j1).max())


@pytest.mark.parametrize("ke", [0.7, -0.9])
def test_small_noise_asymptotics(ke):
    ko, kn, kno = 1.1, 1.4, 0.6
    errors = []
    for d in (1e-3, 1e-4):
        exact = NoisyLimitCycle.additive(NormalForm(ke, ko, kn, kno), d)
        j_o, j_no = small_noise_areal_velocity(ke, ko, kn, kno, d)
        x = 4 * d * kn / ke**2  # the paper's expansion variable
        errors.append([abs(exact.J_o / j_o - 1), abs(exact.J_no / j_no - 1)])
        assert max(errors[-1]) < 5 * x
    # Relative errors vanish as D -> 0 (first order in x for ke > 0; exponentially for ke < 0).
    assert np.all(np.array(errors[1]) <= np.array(errors[0]) * 0.2 + 1e-12)
    if ke > 0:
        # The paper's N16c2 (2 kno D^2 / ke^2) is off by a factor 2.
        assert exact.J_no / (2 * kno * d**2 / ke**2) == pytest.approx(2.0, rel=0.01)
    else:
        # The paper's N16c (kno |ke| / (2 ke)) is not the limit of J_o = ko <r^2> / 2.
        assert abs(exact.J_o - kno * abs(ke) / (2 * ke)) > 0.1


def test_literal_tensor_drift():
    # Ma et al.'s g_r = r, g_theta = 1: a shift ke -> ke - sqrt(D_r D_theta).
    r = np.array([0.5, 1.0, 2.0])
    np.testing.assert_allclose(literal_tensor_radial_drift(r, lambda x: x, lambda x: 1.0,
                                                           0.3, 0.12), r * np.sqrt(0.036))
    # Additive: g_r = 1, g_theta = 1/r gives D / r.
    np.testing.assert_allclose(literal_tensor_radial_drift(r, lambda x: 1.0, lambda x: 1 / x,
                                                           0.4, 0.4), 0.4 / r)


def test_bad_parameters():
    with pytest.raises(ValueError, match="noise must be one of"):
        NoisyLimitCycle(NormalForm(-1, 1, 1, 0), "pink", 0.1, 0.1)
    with pytest.raises(ValueError, match="positive"):
        NoisyLimitCycle.multiplicative(NormalForm(-1, 1, 1, 0), 0.0, 0.1)
    with pytest.raises(ValueError, match="must equal"):
        NoisyLimitCycle(NormalForm(-1, 1, 1, 0), "additive", 0.1, 0.2)
    with pytest.raises(ValueError, match="kn"):
        NoisyLimitCycle.additive(NormalForm(-1, 1, 0, 0), 0.1)


def test_the_literal_tensor_has_no_closed_forms_and_says_so():
    """The literal A02 tensor is a noise model of the simulator only: a closed form of it
    is refused, not computed silently with another model's formula."""
    lit = NoisyLimitCycle(NormalForm(-1, 1, 1, 0), "literal", 0.1, 0.2)
    for closed_form in (lambda: lit.radial_density([0.5]), lambda: lit.moment(2),
                        lambda: lit.areal_velocity, lambda: lit.entropy_production,
                        lambda: lit.current(0.5, 0.5)):
        with pytest.raises(ValueError, match="literal A02 tensor has no closed forms"):
            closed_form()
