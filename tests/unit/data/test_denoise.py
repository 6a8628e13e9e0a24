"""Denoising a tracker's centrelines (oddehd.data.denoise), on records whose truth is known."""

import numpy as np
import pytest
import scipy.sparse
import scipy.sparse.linalg
from scipy.fft import dct

from oddehd.data.denoise import denoise_centrelines
from oddehd.data.noise_model import noise_spectrum, tracking_noise_model
from oddehd.data.smoother import MAX_ANGLE_ERROR, WhittakerSmoother
from oddehd.errors import WaveformError
from oddehd.data.synthetic import TrackerErrors, microscopy_record, public_record_twin
from oddehd.data.tracking import centreline_length_um, simulated_error, tracking_noise


def points(ds):
    return np.stack([ds[k].values for k in ("x", "y", "z") if k in ds], axis=-1)


def test_the_smoother_is_whittakers_and_passes_quadratics():
    """Against an independent sparse solve of (I + lam D3^T D3) f = y; quadratics (arcs of
    constant curvature) pass unchanged; tr S counts the degrees of freedom."""
    n, lam = 60, 37.0
    smoother = WhittakerSmoother(n)
    y = np.random.default_rng(0).standard_normal((n, 4))
    d3 = scipy.sparse.diags([-1.0, 3.0, -3.0, 1.0], [0, 1, 2, 3], shape=(n - 3, n))
    direct = scipy.sparse.linalg.spsolve(
        (scipy.sparse.identity(n) + lam * d3.T @ d3).tocsc(), y)
    assert np.allclose(smoother.matrix(lam) @ y, direct, atol=1e-10)
    u = np.arange(n, dtype=float)
    quadratic = 3.0 - 0.2 * u + 0.01 * u**2
    assert np.allclose(smoother.matrix(1e4) @ quadratic, quadratic, atol=1e-8)
    assert smoother.dof(lam) == pytest.approx(np.trace(smoother.matrix(lam)), rel=1e-12)
    assert smoother.dof(1e12) == pytest.approx(3.0, abs=0.01)  # three modes pass


def test_a_point_of_weight_zero_has_no_influence():
    n, lam = 40, 20.0
    smoother = WhittakerSmoother(n)
    y = np.sin(np.linspace(0, 3, n))
    weights = np.ones(n)
    weights[17] = 0.0
    moved = y.copy()
    moved[17] += 50.0
    assert np.allclose(smoother.weighted(y, weights, lam), smoother.weighted(moved, weights, lam))
    assert np.allclose(smoother.weighted(y, np.ones(n), lam), smoother.matrix(lam) @ y)


def test_the_noise_spectrum_is_the_temporally_white_part():
    """White noise of 0.3 per coordinate reads 0.09 on every mode (the median's scatter
    over 500 frames is a few %); a beat on a few modes, narrow in time, does not raise it
    (a median, not a mean)."""
    rng = np.random.default_rng(1)
    noise = 0.3 * rng.standard_normal((500, 50, 3))
    spectrum = noise_spectrum(noise)
    assert np.median(spectrum) == pytest.approx(0.09, rel=0.03)
    t = np.arange(500)[:, None, None] / 90.0
    s = np.linspace(0, 1, 50)[None, :, None]
    beat = 5.0 * np.sin(2 * np.pi * (1.5 * s - 10.0 * t))
    assert np.median(noise_spectrum(noise + beat)) == pytest.approx(np.median(spectrum), rel=0.05)
    mean_power = np.mean(np.abs(np.fft.rfft(noise + beat, axis=0)) ** 2) / 500
    assert mean_power > 10 * np.median(spectrum)  # what a mean would have read


def test_the_error_model_recovers_white_points_and_white_steps():
    """Error made as white points (a) plus a random walk of steps (b) along 100 points:
    both read back from the modes shorter than 2.5 um (0.46 um spacing)."""
    rng = np.random.default_rng(2)
    shape = (400, 100, 3)
    walk = np.cumsum(rng.standard_normal(shape), axis=1)
    error = 0.05 * rng.standard_normal(shape) + 0.1 * (walk - walk.mean(axis=1, keepdims=True))
    model = tracking_noise_model(error, 0.46)
    assert model["white"] == pytest.approx(0.05**2, rel=0.2)
    assert model["step"] == pytest.approx(0.1**2, rel=0.1)
    assert model["n_modes"] > 60 and model["first_mode"] == 19


def test_simulated_error_has_the_spectrum_asked_for():
    spectrum = 0.01 + 0.2 / (1 + np.arange(80.0))
    error = simulated_error((3000, 80, 2), spectrum, np.random.default_rng(3))
    modes = dct(error, type=2, norm="ortho", axis=1)
    assert np.allclose(np.mean(modes**2, axis=(0, 2)), spectrum, rtol=0.1)
    assert np.abs(np.mean(modes[..., 0] * modes[..., 1])) < 0.05 * spectrum.mean()


def test_a_smooth_record_passes_unchanged():
    """A spline's output (noise-free synthetic microscopy) is kept point for point."""
    clean = microscopy_record(tracking_noise_um=0.0, n_points=100, seed=1).drop_vars("q_true")
    out = denoise_centrelines(clean)
    assert np.array_equal(points(out), points(clean))
    assert out.attrs["denoise_method"].startswith("none needed")
    assert out.attrs["denoise_n_outliers"] == 0 and out.attrs["denoise_n_failed_frames"] == 0
    assert denoise_centrelines(clean, "none").attrs["denoise_method"] == "none"


@pytest.fixture(scope="module")
def twin():
    """The public record's synthetic twin with tracker-like errors, and its truth (the same
    record without any)."""
    errors = TrackerErrors(correlated_um=0.15, correlation_um=1.24, tip_factor=1.3,
                           outlier_fraction=2e-3, outlier_um=1.5, failed_frames=4)
    noisy = public_record_twin(5, errors=errors)
    clean = public_record_twin(5, errors=TrackerErrors(failed_frames=4), tracking_noise_um=0.0)
    return noisy, clean


def test_the_twin_is_denoised_towards_its_truth(twin):
    noisy, clean = twin
    out = denoise_centrelines(noisy.drop_vars("q_true"))
    ok = ~np.isin(np.arange(noisy.sizes["time"]), noisy.attrs["failed_frames"])
    # The points move along the curve (resampled at equal arclength): compare shapes by
    # their lengths and their tangents' mismatch with the truth's.
    assert centreline_length_um(noisy) > 1.08 * 46.0
    assert centreline_length_um(out) == pytest.approx(46.0, rel=0.01)
    assert out.attrs["denoise_angle_error_rad"] <= MAX_ANGLE_ERROR + 1e-9
    assert tracking_noise(noisy) == pytest.approx(out.attrs["tracking_noise_um"])
    truth = clean.isel(time=ok)
    t_true = np.diff(points(truth), axis=1)
    t_out = np.diff(points(out.isel(time=ok)), axis=1)
    t_raw = np.diff(points(noisy.isel(time=ok)), axis=1)

    def angle(a, b):
        cos = np.sum(a * b, axis=2) / np.linalg.norm(a, axis=2) / np.linalg.norm(b, axis=2)
        return np.sqrt(np.mean(np.arccos(np.clip(cos, -1, 1)) ** 2))

    assert angle(t_out, t_true) < 0.25 * angle(t_raw, t_true)


def test_failed_frames_and_outliers_are_found_and_counted(twin):
    noisy, _ = twin
    with pytest.warns(UserWarning, match="outlier points and dropped 4 failed frames"):
        out = denoise_centrelines(noisy.drop_vars("q_true"), path="twin.nc")
    assert list(out.attrs["denoise_failed_frames"]) == list(noisy.attrs["failed_frames"])
    assert np.all(np.isnan(out.x.values[noisy.attrs["failed_frames"]]))
    assert np.isfinite(np.delete(out.x.values, noisy.attrs["failed_frames"], axis=0)).all()
    # 2e-3 of 27 200 points are outliers of 1.5-3 um: about 54; the test finds most and
    # few others.
    assert 0.7 * 54 < out.attrs["denoise_n_outliers"] < 1.5 * 54


def test_denoising_commutes_with_rotations_translations_and_units():
    """One smoothing for every coordinate, an error model of their sum, outliers by each
    point's covariance, jumps by distances: a rotated, shifted record in metres comes
    out rotated, shifted and in metres."""
    rec = public_record_twin(2).drop_vars("q_true")
    rec = rec.assign(z=0.3 * rec.x + 0.1 * rec.y)  # three-dimensional
    angle = 0.7
    c, s = np.cos(angle), np.sin(angle)
    rotation = np.array([[c, -s, 0.0], [s * 0.6, c * 0.6, 0.8], [-s * 0.8, -c * 0.8, 0.6]])
    moved = rec.copy()
    p = points(rec) @ rotation.T + np.array([5.0, -3.0, 1.0])
    for k, name in enumerate(("x", "y", "z")):
        moved[name] = (("time", "point"), 1e-6 * p[..., k], {"units": "m"})
    a, b = denoise_centrelines(rec), denoise_centrelines(moved)
    assert a.attrs["denoise_lambda"] == pytest.approx(b.attrs["denoise_lambda"], rel=1e-9)
    expected = 1e-6 * (points(a) @ rotation.T + np.array([5.0, -3.0, 1.0]))
    assert np.allclose(points(b), expected, atol=1e-6 * 1e-9 * 50)


def test_too_few_points_and_too_many_failed_frames_are_refused():
    rec = microscopy_record(n_points=4, n_frames=40, seed=0).drop_vars("q_true")
    with pytest.raises(WaveformError, match="at least 5 points.*--denoise none"):
        denoise_centrelines(rec, path="short.nc")
    bad = public_record_twin(0, errors=TrackerErrors(failed_frames=80)).drop_vars("q_true")
    with pytest.raises(WaveformError, match="80 of 272 frames failed"):
        denoise_centrelines(bad, path="bad.nc")
