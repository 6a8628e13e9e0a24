"""The beat's frequency read twice and the wave's direction read twice (oddehd.data.beat)."""

import numpy as np
import pytest
import xarray as xr

from oddehd.data.beat import beat_diagnostics, mode_direction, spectral_frequency, wave_direction
from oddehd.errors import WaveformWarning
from oddehd.data.shape_basis import basis_dataset
from oddehd.data.synthetic import public_record_twin
from oddehd.data.record import checked_basis


def kymograph(direction=1, frequency=10.26, n_frames=272, frame_rate=90.0):
    """sigma = 0.3 cos(k s - direction 2 pi f t): a wave from base to tip for +1."""
    t = np.arange(n_frames) / frame_rate
    s = (np.arange(39) + 1) / 40
    sigma = 0.3 * np.cos(2 * np.pi * (1.2 * s[None] - direction * frequency * t[:, None]))
    return xr.DataArray(sigma, dims=("time", "s"), coords={
        "time": ("time", t, {"units": "s"}), "s": s}, name="sigma")


def test_the_spectrum_reads_the_frequency_between_its_bins():
    """272 frames at 90 fps: the periodogram's bins are 0.33 Hz apart; refined, within
    0.2 % of 10.26 Hz."""
    basis = basis_dataset(kymograph().to_dataset())
    assert spectral_frequency(basis.q) == pytest.approx(10.26, rel=2e-3)


@pytest.mark.parametrize("direction, name", [(1, "base_to_tip"), (-1, "tip_to_base")])
def test_the_direction_of_travel_from_the_kymograph_and_from_the_modes(direction, name):
    sigma = kymograph(direction)
    basis = basis_dataset(sigma.to_dataset())
    assert wave_direction(sigma, 10.26)[0] == name
    assert wave_direction(sigma, 10.26)[1] == pytest.approx(2 * np.pi * 1.2, rel=1e-3)
    assert mode_direction(basis) == name  # counter-clockwise by convention
    beat = beat_diagnostics(sigma, basis)
    assert beat["beat_consistent"] == 1 and beat["wave_direction"] == name
    assert beat["beat_frequency"] == pytest.approx(10.26, rel=1e-3)


def test_time_reversed_data_travel_the_other_way():
    record = public_record_twin(0).drop_vars("q_true")
    reversed_ = record.isel(time=slice(None, None, -1)).assign_coords(time=record.time)
    forward = checked_basis(record, "f", 40, 5, None)[1].attrs
    backward = checked_basis(reversed_, "b", 40, 5, None)[1].attrs
    assert forward["wave_direction"] == "base_to_tip"
    assert backward["wave_direction"] == "tip_to_base"
    assert backward["beat_frequency"] == pytest.approx(forward["beat_frequency"], rel=1e-9)


def test_a_phase_that_does_not_advance_is_not_silent():
    """The public raw record without denoising: the phase of (q1, q2) runs at -3.60 Hz
    (a tangent from segments of 0.6 um under 0.125 um of error unwraps wrong); the
    spectrum does not agree: one warning naming both."""
    from helpers.workflow import HUMAN_SPERM_DATA
    from oddehd.data.loaders import load_waveform
    from oddehd.data.record import prepare_record

    raw = load_waveform(HUMAN_SPERM_DATA.parent / "head_fixed_frame_raw.mat", frame_rate=90.0)
    record = prepare_record(raw, denoise="none").record
    with pytest.warns(WaveformWarning, match=r"the beat frequency is uncertain: the phase of "
                      r"\(q1, q2\) advances at -3\.6.* Hz, the spectrum of q1 peaks at"):
        _, basis = checked_basis(record, "raw.mat", 80, 5, None)
    assert basis.attrs["beat_consistent"] == 0
