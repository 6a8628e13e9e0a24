"""PCA shape basis: orthonormality, sign convention, reconstruction."""

import numpy as np
import pytest
import xarray as xr

from oddehd.data.shape_basis import pca_basis
from oddehd.filament.shape_basis import ShapeBasis
from oddehd.data.waveforms import shape_dataarray, travelling_wave


@pytest.fixture
def wave():
    return travelling_wave(40, nu=3 * np.pi, amplitude=0.7, mean=0.1, n_frames=50)


def test_basis_orthonormal_and_variance(wave):
    b = pca_basis(wave)
    w = b.W.values
    np.testing.assert_allclose(w.T @ w, np.eye(w.shape[0]), atol=1e-12)
    assert b.explained_variance.sum() == pytest.approx(1.0)
    assert b.explained_variance[:2].sum() == pytest.approx(1.0)  # a pure travelling wave
    np.testing.assert_allclose(b.sigma0, 0.1, atol=1e-12)


def test_projection_inverts_reconstruction(wave):
    b = pca_basis(wave)
    q = b.project(wave)
    back = b.sigma0.values + q.values @ b.W.values.T
    np.testing.assert_allclose(back, wave.values, atol=1e-12)


def test_data_turns_counter_clockwise(wave):
    b = pca_basis(wave)
    q = b.project(wave).values
    area = np.sum(q[:-1, 0] * q[1:, 1] - q[:-1, 1] * q[1:, 0])
    assert area > 0
    # Reversing time flips the rotation in the data, not in the basis convention.
    b_rev = pca_basis(wave.isel(time=slice(None, None, -1)).assign_coords(time=wave.time))
    q_rev = b_rev.project(wave.isel(time=slice(None, None, -1))).values
    assert np.sum(q_rev[:-1, 0] * q_rev[1:, 1] - q_rev[:-1, 1] * q_rev[1:, 0]) > 0


@pytest.mark.parametrize("direction", [+1, -1])
def test_reconstructed_limit_cycle_travels_like_the_input(direction):
    """Counter-clockwise phase in (q1, q2) moves the wave the same way as the data."""
    nu = 3 * np.pi
    wave = travelling_wave(60, nu=direction * nu, amplitude=0.5, n_frames=64)
    b = pca_basis(wave)
    s = b.s.values
    phi = np.linspace(0, 2 * np.pi, 65)[:-1]
    shapes = b.circle_shapes(1.0, phi)
    # Spatial phase of each shape against exp(i nu s): dphase/dphi = -direction for
    # sigma ~ sin(direction nu s - phi), i.e. crests move toward +s for direction = +1.
    spatial = np.unwrap(np.angle(shapes @ np.exp(-1j * direction * nu * s)))
    assert np.sign(np.mean(np.diff(spatial))) == -1
    # Amplitude fixed by r = 1 with W orthonormal: C1 = sqrt(2 / n_joints).
    assert np.abs(shapes).max() == pytest.approx(np.sqrt(2 / 59), rel=0.05)


def test_non_orthonormal_basis_uses_inverse(wave):
    b = pca_basis(wave)
    b2 = ShapeBasis(b.sigma0, b.W * 3.0 + 0.1 * np.eye(b.s.size), b.explained_variance)
    q = b2.project(wave)
    back = b2.sigma0.values + q.values @ b2.W.values.T
    np.testing.assert_allclose(back, wave.values, atol=1e-10)


def test_bad_waveforms():
    good = travelling_wave(10, 2 * np.pi, 1.0, n_frames=5)
    with pytest.raises(ValueError, match="at least 3 frames"):
        pca_basis(good.isel(time=slice(0, 2)))
    bad = good.copy()
    bad[1, 2] = np.nan
    with pytest.raises(ValueError, match="NaN"):
        pca_basis(bad)
    with pytest.raises(ValueError, match="dims"):
        pca_basis(xr.DataArray(np.zeros((4, 9)), dims=("frame", "s")))
    with pytest.raises(ValueError, match="n_frames"):
        travelling_wave(10, 1.0, 1.0, n_frames=2)


def test_shape_dataarray_labels():
    da = shape_dataarray(np.zeros((3, 4)), [0, 1, 2], 5)
    np.testing.assert_allclose(da.s, [0.2, 0.4, 0.6, 0.8])
    assert da.attrs["units"] == "rad"


def test_a_basis_file_reads_back_as_the_same_basis(wave, tmp_path):
    from oddehd.data.shape_basis import basis_dataset

    ds = basis_dataset(wave.to_dataset(name="sigma"), scale_to_data_orbit=True)
    ds.to_netcdf(tmp_path / "basis.nc")
    back = ShapeBasis.from_dataset(xr.open_dataset(tmp_path / "basis.nc"))
    np.testing.assert_array_equal(back.project(wave).values, ds.q.values)
    assert ShapeBasis.from_dataset(back) is back
    with pytest.raises(ValueError, match="needs the variable 'W'"):
        ShapeBasis.from_dataset(ds.drop_vars("W"))
    with pytest.raises(ValueError, match=r"W must be on \('s', 'mode'\)"):
        ShapeBasis.from_dataset(ds.assign(W=ds.W.T))


def test_scaling_to_the_mean_orbit_makes_it_the_unit_circle(wave):
    b = pca_basis(wave)
    scaled, radius = b.scaled_to_mean_orbit(b.project(wave))
    q = scaled.project(wave)
    np.testing.assert_allclose(np.hypot(q.sel(mode=1), q.sel(mode=2)).mean(), 1.0, rtol=1e-12)
    np.testing.assert_array_equal(scaled.W.values[:, 2:], b.W.values[:, 2:])
    assert radius == pytest.approx(float(np.hypot(b.project(wave).sel(mode=1),
                                                  b.project(wave).sel(mode=2)).mean()))
