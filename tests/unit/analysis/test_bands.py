"""The steps of the modulus from data, each alone (oddehd.analysis.bands)."""

import numpy as np

from oddehd.analysis.bands import BAND_LEVEL, band_variables, block_resample
from oddehd.analysis.peaks import modulus_extremum


def test_a_block_resample_is_whole_blocks_of_the_record():
    rng = np.random.default_rng(3)
    frames, n_blocks = block_resample(103, 10, rng)
    assert n_blocks == 10 and frames.size == 100
    blocks = frames.reshape(n_blocks, 10)
    assert np.all(np.diff(blocks, axis=1) == 1)  # consecutive frames within a block
    assert blocks.min() >= 0 and blocks.max() <= 102


def test_the_band_is_the_envelope_of_its_sources_and_the_smoothing_band_is_symmetric():
    nu_hat = 2 * np.pi * np.linspace(-2, 2, 81)
    central = (1 + 0.1j) * np.exp(-((nu_hat / (2 * np.pi) - 0.75) ** 2) * 8) * (1 + 1j)
    rng = np.random.default_rng(0)
    bands = {"covariance": central * (1 + 0.05 * rng.standard_normal((400, 1))),
             "bootstrap": central * (1 + 0.2 * rng.standard_normal((100, 1)))}
    height, position = modulus_extremum(nu_hat, central.imag)
    shifted = 1.1 * central
    alt = modulus_extremum(nu_hat, shifted.imag, 1)
    data, widths = band_variables(nu_hat, central, bands, height, position, 1,
                                  (shifted, *alt))
    tail = 100 * (1 - BAND_LEVEL) / 2
    for source, samples in bands.items():
        low, high = np.nanpercentile(samples.imag, [tail, 100 - tail], axis=0)
        np.testing.assert_array_equal(data[f"modulus_imag_{source}_low"][1], low)
        np.testing.assert_array_equal(data[f"modulus_imag_{source}_high"][1], high)
    change = np.abs(shifted.imag - central.imag)
    np.testing.assert_allclose(data["modulus_imag_smoothing_high"][1], central.imag + change)
    np.testing.assert_allclose(data["modulus_imag_smoothing_low"][1], central.imag - change)
    lows = [data[f"modulus_imag_{s}_low"][1] for s in ("covariance", "bootstrap", "smoothing")]
    np.testing.assert_array_equal(data["modulus_imag_low"][1], np.min(lows, axis=0))
    assert max(widths, key=widths.get) == "bootstrap"  # the widest source
    assert data["odd_peak_height_low"][1] <= height[0] <= data["odd_peak_height_high"][1]


def test_a_replicate_without_a_fit_is_nan_in_both_parts():
    """A bootstrap refit without a root (NaN constants) gives a replicate that is NaN in
    its real and its imaginary part, so the band's percentiles leave it out: a complex
    NaN made as ``nan + 0j`` has an imaginary part of 0, which would enter the band of
    Im as a modulus of zero."""
    from oddehd.analysis.bands import bootstrap_band
    from oddehd.data.shape_basis import basis_dataset
    from oddehd.data.waveforms import travelling_wave

    wave = travelling_wave(40, nu=3 * np.pi, amplitude=0.7, mean=0.1, n_frames=60)
    waveform = wave.assign_coords(time=("time", np.arange(60) * 0.01, {"units": "s"})
                                  ).to_dataset(name="sigma")
    basis = basis_dataset(waveform, scale_to_data_orbit=True)

    def no_parts(*args):
        raise AssertionError("the parts of a replicate without constants were computed")

    nu_hat = np.linspace(0.1, 6.0, 7)
    replicates, constants = bootstrap_band(
        waveform, basis, block=10, fit_step=lambda x, dt, carry: np.full(4, np.nan),
        parts_at=no_parts, unit=1.0, kd=0.1, s=waveform.s.values, nu_hat=nu_hat, dl=0.025,
        rng=np.random.default_rng(0), n_bootstrap=3)
    assert np.isnan(constants).all()
    assert np.isnan(replicates.real).all() and np.isnan(replicates.imag).all()
