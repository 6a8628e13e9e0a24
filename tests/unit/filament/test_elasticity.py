"""Intrinsic elasticity and the odd-elastic modulus."""

import numpy as np
import pytest

from oddehd.filament.elasticity import (
    intrinsic_elasticity,
    modulus_on_circles,
    odd_elastic_modulus,
    passive_bending_modulus,
)
from oddehd.filament.hydrodynamics import Filament
from oddehd.filament.shape_basis import ShapeBasis
from oddehd.filament.kinematics import joint_positions
from oddehd.stochastic.normal_form import NormalForm
from oddehd.data.shape_basis import pca_basis
from oddehd.filament.swimming import CircleGait
from oddehd.data.waveforms import travelling_wave

#: The tests of a module-scoped fixture run on one worker (it is computed once).
pytestmark = pytest.mark.xdist_group("test_elasticity")

NU_HAT = 2 * np.pi * np.linspace(-4, 4, 161)


def test_parity_and_decomposition(rng):
    n = 30
    s = joint_positions(n + 1)
    k = rng.normal(size=(n, n))
    kappa = odd_elastic_modulus(k, s, NU_HAT, 0.1)
    # NU_HAT is symmetric about 0: real part even, imaginary part odd.
    np.testing.assert_allclose(kappa.real, kappa.real[::-1], atol=1e-12)
    np.testing.assert_allclose(kappa.imag, -kappa.imag[::-1], atol=1e-12)
    sym = odd_elastic_modulus((k + k.T) / 2, s, NU_HAT, 0.1)
    anti = odd_elastic_modulus((k - k.T) / 2, s, NU_HAT, 0.1)
    np.testing.assert_allclose(sym.imag, 0, atol=1e-12)
    np.testing.assert_allclose(anti.real, 0, atol=1e-12)
    np.testing.assert_allclose(kappa.real, sym.real, atol=1e-12)
    np.testing.assert_allclose(kappa.imag, anti.imag, atol=1e-12)


def test_direct_double_sum(rng):
    n, dl = 6, 0.2
    s = dl * np.arange(1, n + 1)
    k = rng.normal(size=(n, n))
    nu = 2.3
    direct = sum(k[a, b] / dl * np.exp(-1j * nu * (s[a] - s[b])) * dl**2
                 for a in range(n) for b in range(n))
    assert odd_elastic_modulus(k, s, [nu], dl)[0] == pytest.approx(direct)


def test_local_elasticity_gives_flat_real_modulus():
    n, k0 = 25, 3.0
    s = joint_positions(n + 1)
    kappa = odd_elastic_modulus(k0 * np.eye(n), s, NU_HAT, 1 / (n + 1))
    np.testing.assert_allclose(kappa.real, k0 * n / (n + 1))
    np.testing.assert_allclose(kappa.imag, 0, atol=1e-12)


#: The clamped-free Euler-Bernoulli beam's eigenvalues (beta L)^4 of its first modes.
BEAM_CLAMPED_FREE = np.array([1.8751040687, 4.6940911330]) ** 4


def test_joint_springs_b_over_dl_are_a_beam_of_rigidity_b_whose_modulus_is_n_minus_1_b():
    """A passive filament of bending rigidity B has the joint springs K = (B / dl) I: the
    relaxation rates of the clamped filament, sigma_dot = -Q K sigma, converge (at first
    order) to the Euler-Bernoulli beam's B (beta L)^4 / xi_perp (xi_perp = Sp^4, L = 1).
    Their modulus is (n_links - 1) B at every nu_hat: it grows with the number of links
    (passive_bending_modulus; docs/errata.md)."""
    rigidity, sperm_number = 2.5, 1.3
    beam = rigidity * BEAM_CLAMPED_FREE / sperm_number**4
    errors = []
    for n in (20, 40, 80):
        f = Filament(n, sperm_number, 0.5)
        k = rigidity / f.link_length * np.eye(n - 1)
        rates = np.sort(np.linalg.eigvals(
            np.linalg.solve(f.shape_resistance(np.zeros(n - 1), True), k)).real)
        errors.append(np.abs(rates[:2] / beam - 1))
        kappa = odd_elastic_modulus(k, joint_positions(n), NU_HAT, f.link_length)
        np.testing.assert_allclose(kappa.real, passive_bending_modulus(rigidity, n), rtol=1e-12)
        np.testing.assert_allclose(kappa.imag, 0, atol=1e-9 * rigidity * n)
        assert passive_bending_modulus(rigidity, n) == (n - 1) * rigidity
    assert np.all(errors[-1] < 0.05)
    assert np.all(errors[0] / errors[1] > 1.7) and np.all(errors[1] / errors[2] > 1.7)
    with pytest.raises(ValueError, match="at least 2 links"):
        passive_bending_modulus(rigidity, 1)


def test_travelling_wave_kernel_peaks_at_its_wavenumber():
    """K = sin(nu (s_a - s_b)) (Eq. I15a): imaginary peaks at -+nu.

    sin(nu u) = (e^{i nu u} - e^{-i nu u}) / 2i, so Eq. I21b gives -i/2 at
    nu_hat = +nu: the opposite sign to the paper's Eq. F22b (docs/errata.md).
    """
    n, nu = 200, 3 * 2 * np.pi
    s = np.arange(n) / n
    k = np.sin(nu * (s[:, None] - s[None, :]))
    kappa = odd_elastic_modulus(k, s, NU_HAT, 1 / n)
    assert NU_HAT[np.argmin(kappa.imag)] == pytest.approx(nu)
    assert NU_HAT[np.argmax(kappa.imag)] == pytest.approx(-nu)
    # dl * sum_ab (1 - e^{-2 i nu u}) / 2i = -i n / 2 with dl = 1 / n.
    assert kappa.imag.min() == pytest.approx(-n / 2, rel=1e-9)
    np.testing.assert_allclose(kappa.real, 0, atol=1e-9)


@pytest.fixture(scope="module")
def sinusoid():
    n = 40
    basis = pca_basis(travelling_wave(n, 3 * np.pi, 1.0))
    return Filament(n, 3.0), basis


@pytest.mark.parametrize("clamped", [False, True])
def test_intrinsic_elasticity_reproduces_limit_cycle(sinusoid, clamped):
    """sigma_dot = -Q K (sigma - sigma0) along the limit cycle equals the gait's rate."""
    filament, basis = sinusoid
    nf = NormalForm(ke=-1.0, ko=1.0, kn=1.0, kno=0.3, kd=0.2)
    gait = CircleGait.limit_cycle(basis, nf)
    for t in (0.0, 1.1, 2.5):
        sigma = gait.shape(t)
        q = basis.W.values.T @ (sigma - basis.sigma0.values)
        k = intrinsic_elasticity(filament, basis, nf, q, clamped)
        rate = -filament.shape_mobility(sigma, clamped) @ k @ (sigma - basis.sigma0.values)
        np.testing.assert_allclose(rate, gait.rate(t), atol=1e-8 * np.abs(gait.rate(t)).max())


def test_phase_average_equals_average_of_modulus(sinusoid):
    filament, basis = sinusoid
    nf = NormalForm()
    ds = modulus_on_circles(filament, basis, nf, [0.7], 8, NU_HAT)
    phi = 2 * np.pi * np.arange(8) / 8
    s = basis.s.values
    single = []
    for p in phi:
        q = np.zeros(s.size)
        q[:2] = 0.7 * np.cos(p), 0.7 * np.sin(p)
        single.append(odd_elastic_modulus(intrinsic_elasticity(filament, basis, nf, q),
                                          s, NU_HAT, 1 / 40))
    np.testing.assert_allclose(ds.modulus_real[0], np.mean(single, 0).real, atol=1e-10)
    np.testing.assert_allclose(ds.modulus_imag[0], np.mean(single, 0).imag, atol=1e-10)


def test_free_limit_cycle_real_part_vanishes_but_not_clamped(sinusoid):
    """Observation (paper: 'almost vanishes'): zero to rounding for a free swimmer."""
    filament, basis = sinusoid
    free = modulus_on_circles(filament, basis, NormalForm(), [1.0], 16, NU_HAT)
    clamped = modulus_on_circles(filament, basis, NormalForm(), [1.0], 16, NU_HAT, clamped=True)
    scale = np.abs(free.modulus_imag).max()
    assert np.abs(free.modulus_real).max() < 1e-10 * scale
    assert np.abs(clamped.modulus_real).max() > 0.1 * scale


def test_scaled_basis_uses_inverse_not_transpose(sinusoid):
    """W' = W diag(rho, rho, 1, ...) on the unit circle with kn equals W on radius rho
    with kn / rho^2: K = Q^-1 W K_hat W^-1 is the same.  With W'^T instead of
    W'^-1 the two would differ by rho^2."""
    filament, basis = sinusoid
    rho = 0.37
    scaled = ShapeBasis(basis.sigma0, basis.W * np.where(basis.mode <= 2, rho, 1.0),
                        basis.explained_variance)
    a = modulus_on_circles(filament, scaled, NormalForm(kn=1.0), [1.0], 8, NU_HAT)
    b = modulus_on_circles(filament, basis, NormalForm(kn=1.0 / rho**2), [rho], 8, NU_HAT)
    np.testing.assert_allclose(a.modulus_imag, b.modulus_imag, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(a.modulus_real, b.modulus_real, rtol=1e-9, atol=1e-12)


def test_a_circle_mostly_outside_the_model_has_no_modulus():
    """The sinusoid of the default sweep at nu/2pi = 1.0, 40 links, r = 1.5 crosses
    itself in 46 of its 64 phase samples: below min_phase_fraction (0.9) its K and
    modulus are NaN with a warning naming the fraction, the count kept; with a lower
    threshold the average over the 18 kept samples is returned, as before; the parts
    of K follow the same rule."""
    import warnings

    from oddehd.analysis.models import travelling_wave_basis
    from oddehd.filament.elasticity import elastic_parts_on_circles, modulus_on_circles
    from oddehd.errors import SparseCircleWarning
    from oddehd.filament.hydrodynamics import Filament
    from oddehd.stochastic.normal_form import NormalForm

    basis = travelling_wave_basis({"n_links": 40, "waveform": {
        "wavenumber_over_2pi": 1.0, "amplitude": 1.0, "mean": 0.0, "n_frames": 64}})
    filament, nf = Filament(40, 3.0), NormalForm(-1.0, 1.0, 1.0, 0.0, 0.0)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        ds = modulus_on_circles(filament, basis, nf, [1.0, 1.5], 64, [0.0, 3.0])
    sparse = [w for w in caught if issubclass(w.category, SparseCircleWarning)]
    assert len(sparse) == 1 and "18 of 64" in str(sparse[0].message)
    assert "min_phase_fraction = 0.9" in str(sparse[0].message)
    assert ds.n_excluded_phase_samples.values.tolist() == [0, 46]
    assert np.all(np.isfinite(ds.modulus_imag.isel(r=0)))
    assert np.all(np.isnan(ds.modulus_imag.isel(r=1))) and np.all(np.isnan(ds.K.isel(r=1)))
    assert ds.attrs["min_phase_fraction"] == 0.9
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        lenient = modulus_on_circles(filament, basis, nf, [1.5], 64, [0.0, 3.0],
                                     min_phase_fraction=0.25)
        parts, excluded = elastic_parts_on_circles(filament, basis, [1.5], 64)
    assert np.all(np.isfinite(lenient.modulus_imag))
    assert lenient.n_excluded_phase_samples.values.tolist() == [46]
    assert np.all(np.isnan(parts)) and excluded.tolist() == [46]
