"""Solvable models (paper Sec. IV): the numerically solved inverse problem against the
paper's closed forms, and the dynamics it generates."""

import numpy as np
import pytest

from oddehd.filament.elasticity import odd_elastic_modulus
from oddehd.filament.solvable import (
    chain_elasticity,
    filament_kernel,
    fourth_derivative_matrix,
    integrate_chain,
    periodic_grid,
    travelling_wave_samples,
)

N, NU, OMEGA, M, GAMMA = 40, 2 * np.pi * 3, 1.3, 2.0, 0.5
S = periodic_grid(N)
U = S[:, None] - S[None, :]
W_ORTHO = np.column_stack([np.sin(NU * S), np.cos(NU * S)]) / np.sqrt(N / 2)


def wave(t, direction=+1):
    return np.sin(NU * S - direction * OMEGA * t)


def test_frictionless_closed_form_needs_orthonormal_w():
    k = chain_elasticity(S, NU, OMEGA, m=M)
    np.testing.assert_allclose(k, k.T, atol=1e-12)
    # Correct: m w^2 W diag(1, 1, 0) W^T with W orthonormal, i.e. (2/N) m w^2 cos(nu u).
    np.testing.assert_allclose(k, M * OMEGA**2 * W_ORTHO @ W_ORTHO.T, atol=1e-12)
    np.testing.assert_allclose(k, 2 / N * M * OMEGA**2 * np.cos(NU * U), atol=1e-12)
    # Eq. I13a as printed (m w^2 cos) is N/2 times too large: not a solution.
    zeta, _, ddot = travelling_wave_samples(S, NU, OMEGA)
    paper = M * OMEGA**2 * np.cos(NU * U)
    residual = np.abs(M * ddot + paper @ zeta).max() / np.abs(M * ddot).max()
    assert residual == pytest.approx(N / 2 - 1, rel=1e-9)


def test_overdamped_sign_of_eq_i15():
    k = chain_elasticity(S, NU, OMEGA, gamma=GAMMA)
    np.testing.assert_allclose(k, -k.T, atol=1e-12)  # purely odd
    eps = np.array([[0.0, 1.0], [-1.0, 0.0]])
    np.testing.assert_allclose(k, GAMMA * OMEGA * W_ORTHO @ eps.T @ W_ORTHO.T, atol=1e-12)
    np.testing.assert_allclose(k, -2 / N * GAMMA * OMEGA * np.sin(NU * U), atol=1e-12)
    # The paper's sign (Eqs. I15a, I15c) makes the wave travel the other way.
    paper = GAMMA * OMEGA * W_ORTHO @ eps @ W_ORTHO.T
    t = np.linspace(0, 3, 7)
    ours = integrate_chain(k, 0.0, GAMMA, wave(0), None, t)
    theirs = integrate_chain(paper, 0.0, GAMMA, wave(0), None, t)
    np.testing.assert_allclose(ours, [wave(ti) for ti in t], atol=1e-10)
    np.testing.assert_allclose(theirs, [wave(ti, -1) for ti in t], atol=1e-10)


def test_underdamped_is_the_sum():
    k = chain_elasticity(S, NU, OMEGA, m=M, gamma=GAMMA)
    np.testing.assert_allclose(k, chain_elasticity(S, NU, OMEGA, m=M)
                               + chain_elasticity(S, NU, OMEGA, gamma=GAMMA), atol=1e-12)
    t = np.linspace(0, 4, 9)
    zeta = integrate_chain(k, M, GAMMA, wave(0), -OMEGA * np.cos(NU * S), t)
    np.testing.assert_allclose(zeta, [wave(ti) for ti in t], atol=1e-9)


@pytest.mark.parametrize("m, gamma", [(M, 0.0), (0.0, GAMMA), (M, GAMMA)])
def test_only_the_wavenumber_nu_propagates(m, gamma):
    """Eq. I13a0: modes other than +-nu are frozen; the nu mode moves at omega."""
    rng = np.random.default_rng(4)
    k = chain_elasticity(S, NU, OMEGA, m=m, gamma=gamma)
    z0 = wave(0) + 0.3 * rng.normal(size=N)
    v0 = -OMEGA * np.cos(NU * S)  # the wave's velocity, no velocity in other modes
    t = np.linspace(0, 5, 11)
    zeta = integrate_chain(k, m, gamma, z0, v0, t)
    modes = np.fft.rfft(zeta, axis=1)
    nu_index = 3
    frozen = np.delete(modes, nu_index, axis=1)
    np.testing.assert_allclose(frozen, np.broadcast_to(frozen[0], frozen.shape), atol=1e-9)
    assert np.ptp(modes[:, nu_index].real) > 1.0  # the wave mode does move
    # The nu mode of sin(nu s - omega t) turns as exp(-i omega t): forward travel.
    phase = np.unwrap(np.angle(modes[:, nu_index]))
    np.testing.assert_allclose(np.diff(phase), -OMEGA * np.diff(t), rtol=0.1)


def test_frictionless_also_sustains_the_backward_wave():
    """With m > 0 and no drag the same K carries sin(nu s + omega t): Eq. I13a0 omits it."""
    k = chain_elasticity(S, NU, OMEGA, m=M)
    t = np.linspace(0, 3, 7)
    back = integrate_chain(k, M, 0.0, wave(0, -1), OMEGA * np.cos(NU * S), t)
    np.testing.assert_allclose(back, [wave(ti, -1) for ti in t], atol=1e-9)


def test_modulus_peaks_real_even_and_imaginary_odd():
    nu_hat = 2 * np.pi * np.linspace(-6, 6, 241)
    even = odd_elastic_modulus(chain_elasticity(S, NU, OMEGA, m=M), S, nu_hat, 1 / N)
    odd = odd_elastic_modulus(chain_elasticity(S, NU, OMEGA, gamma=GAMMA), S, nu_hat, 1 / N)
    np.testing.assert_allclose(even.imag, 0, atol=1e-10)
    np.testing.assert_allclose(odd.real, 0, atol=1e-10)
    assert set(np.round(np.abs(nu_hat[np.argsort(even.real)[-2:]]), 8)) == {round(NU, 8)}
    # F22b: for the kernel that really sustains the forward wave, Im > 0 at +nu.
    assert nu_hat[np.argmax(odd.imag)] == pytest.approx(NU)
    assert odd.imag.max() == pytest.approx(GAMMA * OMEGA, rel=1e-9)  # (2/N) g w * N / 2
    assert even.real.max() == pytest.approx(M * OMEGA**2 / 2 * 2, rel=1e-9)


def test_small_amplitude_filament_kernel():
    """Eq. I19: the kernel is -(2/ell) xi w / nu^4 sin[nu (s - s')] (sign and 2/ell)."""
    xi = 3.0
    k = filament_kernel(S, NU, OMEGA, xi)
    expected = -2 * xi * OMEGA / NU**4 * np.sin(NU * U)
    np.testing.assert_allclose(k, expected, atol=1e-9 * np.abs(expected).max())
    # Integrating xi h_t = -K D4 h ds from the wave reproduces the forward wave.
    gen = -k @ fourth_derivative_matrix(N) / N / xi
    t = np.linspace(0, 2, 5)
    from scipy.linalg import expm
    h = np.array([expm(gen * ti) @ wave(0) for ti in t])
    np.testing.assert_allclose(h, [wave(ti) for ti in t], atol=1e-8)
