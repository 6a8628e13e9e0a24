"""The one peak finder: the odd and even peaks of a model's modulus against the
solvable chain's closed forms (paper Eqs. F22a-F22b), off the grid's samples."""

import numpy as np
import pytest
import xarray as xr

from oddehd.analysis.peaks import EVEN_FLOOR, modulus_extremum, modulus_peaks
from oddehd.filament.elasticity import odd_elastic_modulus
from oddehd.filament.solvable import chain_elasticity, periodic_grid

N, NU, OMEGA, M, GAMMA = 40, 2 * np.pi * 3, 1.3, 2.0, 0.5
S = periodic_grid(N)
# nu / 2 pi = 3 falls between two samples, 0.3 of a step from the nearest one.
STEP = 0.05
NU_HAT = 2 * np.pi * np.arange(-6 + 0.3 * STEP, 6, STEP)


def _dataset(kernels):
    moduli = np.array([odd_elastic_modulus(k, S, NU_HAT, 1 / N) for k in kernels])
    return xr.Dataset({"modulus_real": (("r", "nu_hat"), moduli.real),
                       "modulus_imag": (("r", "nu_hat"), moduli.imag)},
                      coords={"r": np.arange(len(kernels)), "nu_hat": NU_HAT})


def test_peaks_between_samples_at_the_closed_forms():
    odd = chain_elasticity(S, NU, OMEGA, gamma=GAMMA)
    even = chain_elasticity(S, NU, OMEGA, m=M)
    peaks = modulus_peaks(_dataset([odd, even]))
    # Refined: within a tenth of a step of nu / 2 pi, where the grid's maximum is 0.3
    # of a step away; the heights within 1 % of the closed forms at nu itself.
    assert abs(float(peaks.odd_position[0]) - 3) < 0.1 * STEP
    assert abs(float(peaks.even_position[1]) - 3) < 0.1 * STEP
    assert float(peaks.odd_height[0]) == pytest.approx(GAMMA * OMEGA, rel=0.01)
    assert float(peaks.even_height[1]) == pytest.approx(M * OMEGA**2, rel=0.01)
    # The odd kernel's real part is rounding: no even position, below the floor.
    assert np.isnan(float(peaks.even_position[0]))
    assert abs(float(peaks.even_height[0])) < EVEN_FLOOR * float(peaks.odd_height[0])


def test_the_model_and_the_record_peaks_are_one_finder():
    ds = _dataset([chain_elasticity(S, NU, OMEGA, gamma=GAMMA)])
    peaks = modulus_peaks(ds)
    height, position = modulus_extremum(NU_HAT, ds.modulus_imag.values)
    assert float(peaks.odd_height[0]) == height[0]
    assert float(peaks.odd_position[0]) == position[0]


def test_a_wave_the_other_way_turns_the_odd_peak_over():
    # K -> K^T is the wave travelling the other way: Im kappa changes sign.
    k = chain_elasticity(S, NU, OMEGA, gamma=GAMMA)
    peaks = modulus_peaks(_dataset([k, k.T]))
    assert float(peaks.odd_height[1]) == pytest.approx(-float(peaks.odd_height[0]), rel=1e-9)
    assert float(peaks.odd_position[1]) == pytest.approx(float(peaks.odd_position[0]),
                                                        abs=1e-9)


def test_a_circle_without_modulus_has_no_peaks():
    ds = _dataset([chain_elasticity(S, NU, OMEGA, gamma=GAMMA)] * 2)
    ds["modulus_imag"][1] = np.nan
    ds["modulus_real"][1] = np.nan
    peaks = modulus_peaks(ds)
    assert all(np.isnan(float(peaks[v][1])) for v in peaks.data_vars)
    assert np.isfinite(float(peaks.odd_position[0]))
