"""Tracking noise read off a record's points, its image in (q1, q2), the record's length
(oddehd.data.tracking), on synthetic microscopy whose noise and shapes are known."""

import numpy as np
import pytest

from oddehd.data.centreline import data_waveform, relative_angles
from oddehd.data.shape_basis import basis_dataset
from oddehd.filament.shape_basis import ShapeBasis
from oddehd.data.synthetic import TrackerErrors, microscopy_record, public_record_twin, true_basis
from oddehd.data.tracking import (centreline_length_um, length_scale_um, measurement_noise,
                                  record_noise, shapes_as_centrelines, tracking_noise)
from oddehd.data.record import prepare_record
from oddehd.data.record import checked_basis


def record(noise_um, **kwargs):
    return microscopy_record(tracking_noise_um=noise_um, seed=3, **kwargs).drop_vars("q_true")


@pytest.mark.parametrize("noise_um", [0.05, 0.2, 0.5])
def test_the_tracking_noise_is_read_off_the_points(noise_um):
    """279 frames x 41 points x 2 coordinates: the estimate's relative standard error is
    about 1 / sqrt(2 n) = 0.3 %; the shape's own fourth differences are 1e-3 um."""
    assert tracking_noise(record(noise_um)) == pytest.approx(noise_um, rel=0.02)


def test_a_smooth_record_reads_as_nearly_noise_free_in_any_length_unit():
    clean = record(0.0)
    assert tracking_noise(clean) < 2e-3  # um: the curvature floor of this shape
    metres = clean.copy()
    for k in ("x", "y"):
        metres[k] = clean[k] * 1e-6
        metres[k].attrs["units"] = "m"
    noisy, noisy_m = record(0.2), None
    noisy_m = noisy.copy()
    for k in ("x", "y"):
        noisy_m[k] = noisy[k] * 1e-6
        noisy_m[k].attrs["units"] = "m"
    assert tracking_noise(noisy_m) == pytest.approx(tracking_noise(noisy), rel=1e-12)
    assert centreline_length_um(metres) == pytest.approx(centreline_length_um(clean), rel=1e-12)


def test_units_that_are_not_lengths_and_records_without_length_are_refused():
    bad = record(0.1)
    bad.x.attrs["units"] = "furlong"
    with pytest.raises(ValueError, match="'furlong' is not a length unit"):
        tracking_noise(bad, "cell.nc")
    angles = data_waveform(record(0.1), 20).rename(sigma="tangent_angle")
    with pytest.raises(ValueError, match="no length unit.*--flagellum-length"):
        length_scale_um(angles, "angles.nc")
    assert length_scale_um(record(0.0)) == 1.0


def test_the_length_is_corrected_for_the_tracking_noise():
    """0.5 um of noise on 41 points of a 46 um flagellum lengthens the polyline by
    about 14 %; corrected, the length is the smooth curve's (its 41-point polyline)."""
    clean, noisy = centreline_length_um(record(0.0)), record(0.5)
    raw = centreline_length_um(noisy)
    corrected = centreline_length_um(noisy, tracking_noise(noisy))
    assert clean == pytest.approx(46.0, rel=2e-3)
    assert raw > 1.05 * clean
    assert corrected == pytest.approx(clean, rel=5e-3)


def test_the_noise_image_in_q_is_that_of_noise_on_the_clean_shapes():
    """Lambda from the noisy record alone (its smoothed shapes plus simulated noise)
    against the change that the noise really made: the same trajectory recorded with
    and without tracking noise, projected on one basis.  The noisy record itself plus
    more noise would overestimate it several times (the map is not linear there)."""
    clean, noisy = record(0.0), record(0.2)
    basis = ShapeBasis.from_dataset(basis_dataset(data_waveform(clean, 40, 5),
                                                  scale_to_data_orbit=True))
    sigma = data_waveform(noisy, 40, 5).sigma
    actual = basis.project(sigma) - basis.project(data_waveform(clean, 40, 5).sigma)
    actual = np.cov(actual.isel(mode=[0, 1]).values.T)

    def pipeline(points):
        angles = relative_angles(points.x.values, points.y.values, 40, points.time.values, 5)
        return basis.project(angles).isel(mode=[0, 1]).values

    base = shapes_as_centrelines(sigma, noisy.sizes["point"])
    estimate = measurement_noise(base, pipeline, np.full(41, (0.2 / 46.0) ** 2), n_draws=8)
    assert np.trace(estimate) == pytest.approx(np.trace(actual), rel=0.15)
    assert np.allclose(estimate, estimate.T) and np.all(np.linalg.eigvalsh(estimate) > 0)
    assert np.all(measurement_noise(base, pipeline, np.zeros(41)) == 0)


def test_the_noise_image_of_a_denoised_record_is_that_of_its_error():
    """The public record's twin (correlated error, 100 points): Lambda from the record
    alone (its denoised shapes, the error model fitted to it, the denoiser replayed)
    against the change that the error really made after denoising, within 40 % (the
    model holds the error's spectrum flat below its shortest identified mode)."""
    errors = TrackerErrors(correlated_um=0.15, correlation_um=1.24, tip_factor=1.3)
    noisy = public_record_twin(6, errors=errors).drop_vars("q_true")
    clean = public_record_twin(6, errors=TrackerErrors(), tracking_noise_um=0.0)
    prepared = prepare_record(noisy)
    waveform, basis = checked_basis(prepared.record, "twin", 40, 5, None)
    shape_basis = ShapeBasis.from_dataset(basis)
    truth = shape_basis.project(data_waveform(clean.drop_vars("q_true"), 40, 5).sigma)
    change = (shape_basis.project(waveform.sigma) - truth).isel(mode=[0, 1]).values
    actual = np.cov(change.T)
    estimate = record_noise(noisy, prepared.denoised, waveform.sigma, basis, 5)
    assert np.trace(estimate["measurement_noise"]) == pytest.approx(np.trace(actual), rel=0.4)
    assert estimate["flagellum_length_um"] == pytest.approx(46.0, rel=0.01)


def test_the_true_basis_spans_the_shapes_of_the_record():
    """The pipeline's relative angles of a noise-free record lie in sigma0 + span(W1, W2)
    of the exact basis, to the smoothing's accuracy (degree 5 of a one-wave curve)."""
    rec = microscopy_record(tracking_noise_um=0.0, n_frames=64, seed=1)
    basis = true_basis(rec, 40)
    exact = data_waveform(rec.drop_vars("q_true"), 40, None).sigma.values
    model = basis.sigma0.values + rec.q_true.values @ basis.W.values[:, :2].T
    assert np.abs(exact - model).max() < 2e-3 * np.abs(model).max()
    w = basis.W.values
    assert np.allclose(w[:, 2:].T @ w[:, 2:], np.eye(w.shape[1] - 2), atol=1e-12)
    assert np.abs(w[:, :2].T @ w[:, 2:]).max() < 1e-12


def test_a_twin_with_a_cells_own_shape_has_that_shape_as_its_true_basis():
    """TangentShape.of_basis: the twin's link angles interpolate the basis's at the links'
    midpoints, so its exact basis is the one it was made from."""
    from oddehd.data.synthetic import TangentShape

    source = basis_dataset(data_waveform(record(0.0), 40, 5), scale_to_data_orbit=True)
    rec = microscopy_record(tracking_noise_um=0.0, n_frames=32, seed=2,
                            shape=TangentShape.of_basis(source))
    basis = true_basis(rec, 40)
    assert np.allclose(basis.sigma0, source.sigma0, rtol=0, atol=1e-12)
    assert np.allclose(basis.W.values[:, :2], source.W.values[:, :2], rtol=0, atol=1e-12)
    # The record's own relative angles are those shapes, to the accuracy of 41 points
    # and the degree-5 smoothing (2.5e-3 here): the centrelines are integrated from the
    # interpolated angle.
    sigma = data_waveform(rec.drop_vars(["q_true", "shape_mean", "shape_modes"]), 40, 5)
    model = basis.sigma0.values + rec.q_true.values @ basis.W.values[:, :2].T
    assert np.abs(sigma.sigma.values - model).max() < 5e-3 * np.abs(model).max()
