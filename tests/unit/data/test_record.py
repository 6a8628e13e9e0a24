"""A record's relative angles and basis read from the workflow's files are those made
from the record (the modulus_from_data rule reads them instead of making them again)."""

import numpy as np
import pytest
import xarray as xr

from oddehd.data.centreline import data_waveform
from oddehd.data.record import basis_of_files, checked_basis, prepare_record, tracked_record
from oddehd.data.shape_basis import basis_dataset
from oddehd.data.synthetic import microscopy_record
from oddehd.errors import WaveformError
from oddehd.io import read_netcdf, write_netcdf

N_LINKS, DEGREE = 30, 5


@pytest.fixture(scope="module")
def prepared():
    return prepare_record(microscopy_record(tracking_noise_um=0.05, seed=4).drop_vars("q_true"))


def _files(prepared, tmp_path, scaled, n_links=N_LINKS, degree=DEGREE):
    """The waveform and basis files as the workflow's rules write them (NetCDF)."""
    waveform = data_waveform(prepared.record, n_links, degree)
    write_netcdf(waveform, tmp_path / "waveform.nc")
    write_netcdf(basis_dataset(read_netcdf(tmp_path / "waveform.nc"), scaled),
                 tmp_path / "basis.nc")
    return read_netcdf(tmp_path / "waveform.nc"), read_netcdf(tmp_path / "basis.nc")


@pytest.mark.parametrize("scaled", [True, False])
def test_the_files_give_the_basis_made_from_the_record(prepared, tmp_path, scaled):
    """A basis file with W orthonormal is scaled here as the record's own basis is; the
    numbers, and the diagnostics the checks add, are those of the record's own."""
    sigma, basis = checked_basis(prepared.record, "rec", N_LINKS, DEGREE, None)
    sigma_f, basis_f = basis_of_files(*_files(prepared, tmp_path, scaled), "rec", N_LINKS,
                                      DEGREE)
    xr.testing.assert_allclose(sigma_f.sigma, sigma.sigma, rtol=0, atol=0)
    for name in ("W", "sigma0", "q", "explained_variance"):
        np.testing.assert_allclose(basis_f[name].values, basis[name].values, rtol=1e-13,
                                   atol=1e-15, err_msg=name)
    for name in ("cycles_in_record", "variance_two_modes", "beat_frequency",
                 "mean_orbit_radius", "scaled_to_data_orbit"):
        assert basis_f.attrs[name] == pytest.approx(basis.attrs[name], rel=1e-12), name


def test_the_tracking_noise_is_the_same_from_the_files(prepared, tmp_path):
    files = _files(prepared, tmp_path, True)
    made = tracked_record("rec", prepared, N_LINKS, DEGREE, None, 0)[2]
    read = tracked_record("rec", prepared, N_LINKS, DEGREE, None, 0, files)[2]
    np.testing.assert_array_equal(read["measurement_noise"], made["measurement_noise"])
    assert read["flagellum_length_um"] == made["flagellum_length_um"]


def test_files_of_other_settings_or_of_another_record_are_named(prepared, tmp_path):
    waveform, basis = _files(prepared, tmp_path, True)
    with pytest.raises(WaveformError, match=r"rec: .*links 30 \(expected 40\)"):
        basis_of_files(waveform, basis, "rec", 40, DEGREE)
    with pytest.raises(WaveformError, match=r"smoothing degree 5 \(expected 7\)"):
        basis_of_files(waveform, basis, "rec", N_LINKS, 7)
    with pytest.raises(WaveformError, match="another s or time"):
        basis_of_files(waveform, basis.isel(time=slice(1, None)), "rec", N_LINKS, DEGREE)
    with pytest.raises(WaveformError, match="needs 'sigma'"):
        basis_of_files(waveform.rename(sigma="angles"), basis, "rec", N_LINKS, DEGREE)
