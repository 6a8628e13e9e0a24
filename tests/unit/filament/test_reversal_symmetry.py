"""Why the real part of the modulus vanishes on the free limit cycle (docs/hydrodynamics.md).

Reversing the joint order (base <-> tip) maps sigma to -R sigma (R the reversal
permutation); a free, headless filament dissipates the same either way, so
Q^-1(-R sigma) = R Q^-1(sigma) R, and with the mirror symmetry Q^-1(-sigma) =
Q^-1(sigma) also Q^-1(R sigma) = R Q^-1(sigma) R.  Each consequence is tested, and so
is each broken hypothesis.
"""

import numpy as np
import pytest

from oddehd.filament.elasticity import modulus_on_circles
from oddehd.filament.hydrodynamics import Filament
from oddehd.stochastic.normal_form import NormalForm
from oddehd.data.shape_basis import pca_basis
from oddehd.data.waveforms import travelling_wave

N = 20
NU_HAT = 2 * np.pi * np.linspace(-4, 4, 41)
MODELS = {"rft": {}, "stokeslets": {"hydrodynamics": "stokeslets"}}


def reverse(matrix_or_vector):
    m = np.asarray(matrix_or_vector)
    return m[::-1] if m.ndim == 1 else m[::-1, ::-1]


@pytest.mark.parametrize("model", MODELS)
def test_reversal_identity_of_the_free_headless_filament(model):
    sigma = np.random.default_rng(5).normal(0, 0.2, N - 1)
    f = Filament(N, 3.0, **MODELS[model])
    q_inv = f.shape_resistance(sigma)
    scale = np.abs(q_inv).max()
    np.testing.assert_allclose(f.shape_resistance(-reverse(sigma)), reverse(q_inv),
                               atol=1e-10 * scale)
    np.testing.assert_allclose(f.shape_resistance(-sigma), q_inv, atol=1e-10 * scale)


@pytest.mark.parametrize("kw, clamped", [
    ({"head_radius": 0.05}, False),
    ({"head_radius": 0.05, "hydrodynamics": "stokeslets"}, False),
    ({}, True),
])
def test_a_head_or_a_clamp_breaks_the_reversal_identity(kw, clamped):
    sigma = np.random.default_rng(5).normal(0, 0.2, N - 1)
    f = Filament(N, 3.0, **kw)
    q_inv = f.shape_resistance(sigma, clamped)
    error = np.abs(f.shape_resistance(-reverse(sigma), clamped) - reverse(q_inv)).max()
    assert error > 1e-3 * np.abs(q_inv).max()


def real_over_imaginary(filament, amplitude=1.0, mean=0.0, clamped=False, kd=0.0):
    """max |Re| / max |Im| of the modulus on the limit cycle (orthonormal W, r = 1)."""
    basis = pca_basis(travelling_wave(N, 3 * np.pi, amplitude, mean=mean))
    ds = modulus_on_circles(filament, basis, NormalForm(kd=kd), radii=[1.0], n_phase=16,
                            nu_hat=NU_HAT, clamped=clamped)
    return float(np.abs(ds.modulus_real).max() / np.abs(ds.modulus_imag).max())


@pytest.mark.parametrize("model", MODELS)
@pytest.mark.parametrize("mean", [0.0, -0.025])
def test_real_part_vanishes_on_the_free_limit_cycle(model, mean):
    """A travelling sinusoid of constant amplitude, any mean curvature, free, no head."""
    assert real_over_imaginary(Filament(N, 3.0, **MODELS[model]), mean=mean) < 1e-10


@pytest.mark.parametrize("case", ["head", "head_stokeslets", "clamped", "growing_amplitude",
                                  "damped_modes"])
def test_real_part_survives_when_a_hypothesis_fails(case):
    s = np.arange(1, N) / N
    f = {"head": Filament(N, 3.0, head_radius=0.05),
         "head_stokeslets": Filament(N, 3.0, hydrodynamics="stokeslets", head_radius=0.05)
         }.get(case, Filament(N, 3.0))
    ratio = real_over_imaginary(
        f, amplitude=(0.4 + s) if case == "growing_amplitude" else 1.0,
        clamped=case == "clamped", kd=0.5 if case == "damped_modes" else 0.0)
    assert ratio > 1e-3, (case, ratio)
