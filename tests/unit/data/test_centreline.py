"""Centreline processing: arcs, smoothing, projection plane, the Dresdner-Katz waveform."""

import numpy as np
import pytest

from oddehd.data.centreline import (
    best_projection_angle,
    dresdner_katz,
    link_angles_from_tangent,
    project_to_plane,
    relative_angles,
    tangent_angle,
)
from oddehd.data.shape_basis import basis_dataset
from oddehd.data.centreline import data_waveform, dresdner_katz_waveform
from oddehd.filament.shape_basis import ShapeBasis
from oddehd.data.waveforms import travelling_wave


def arc(kappa, n_points=400):
    s = np.linspace(0, 1, n_points)
    return np.sin(kappa * s)[None] / kappa, (1 - np.cos(kappa * s))[None] / kappa


def test_circular_arc_has_uniform_relative_angles():
    x, y = arc(3.0)
    sigma = relative_angles(x, y, 20, [0.0])
    np.testing.assert_allclose(sigma.values, 3.0 / 20, rtol=1e-4)
    assert sigma.theta1.item() == pytest.approx(3.0 / 40, rel=1e-3)


def test_smoothing_removes_noise_but_keeps_a_low_order_shape():
    rng = np.random.default_rng(1)
    x, y = arc(2.0, n_points=100)
    psi, s = tangent_angle(x, y)
    noisy = psi + 0.05 * rng.normal(size=psi.shape)
    raw = np.diff(link_angles_from_tangent(noisy, s, 40), axis=1)
    smooth = np.diff(link_angles_from_tangent(noisy, s, 40, degree=3), axis=1)
    assert np.abs(smooth - 2.0 / 40).max() < 0.2 * np.abs(raw - 2.0 / 40).max()
    np.testing.assert_allclose(smooth, 2.0 / 40, atol=5e-3)
    with pytest.raises(ValueError, match="more than"):
        link_angles_from_tangent(noisy[:, :5], s[:, :5], 40, degree=6)


def test_projection_recovers_a_planar_beat_rotated_into_3d():
    """A planar travelling wave tilted into the plane at 70 degrees is found there."""
    n_frames, n_points = 40, 120
    t = 2 * np.pi * np.arange(n_frames) / n_frames
    s = np.linspace(0, 1, n_points)
    psi = 0.6 * np.sin(2 * np.pi * s[None] - t[:, None])
    ds = np.diff(s)[0]
    x = np.concatenate([np.zeros((n_frames, 1)), np.cumsum(np.cos(psi[:, :-1]) * ds, 1)], 1)
    h = np.concatenate([np.zeros((n_frames, 1)), np.cumsum(np.sin(psi[:, :-1]) * ds, 1)], 1)
    angle = np.radians(70.0)
    y, z = np.cos(angle) * h, np.sin(angle) * h
    z = z + 0.002 * np.cos(3 * t)[:, None] * s  # a little out-of-plane wobble
    found, variance = best_projection_angle(x, y, z, 30)
    assert np.degrees(found) == pytest.approx(70.0, abs=2.0)
    assert variance > 0.99
    xp, yp = project_to_plane(x, y, z, found)
    np.testing.assert_allclose(yp, h, atol=0.01)


def test_tangent_angle_input_matches_centreline_input():
    import xarray as xr

    # Arcs sampled uniformly in arclength: the same s grid in every frame.
    x, y = map(np.concatenate, zip(*(arc(2.0 + 0.1 * k, n_points=300) for k in range(10))))
    t = np.arange(10.0)
    centre = xr.Dataset({"x": (("time", "point"), x), "y": (("time", "point"), y)},
                        coords={"time": t})
    psi, s = tangent_angle(x, y)
    angle = xr.Dataset({"tangent_angle": (("time", "s"), psi)}, coords={"time": t, "s": s[0]})
    a = data_waveform(centre, 16).sigma
    b = data_waveform(angle, 16).sigma
    np.testing.assert_allclose(a, b, atol=1e-12)
    np.testing.assert_allclose(a.isel(time=3), (2.0 + 0.3) / 16, rtol=1e-4)


def test_dresdner_katz_base_fixed_and_amplitude_grows():
    x, y, t = dresdner_katz(n_frames=16)
    np.testing.assert_allclose(y[:, 0], 0.0, atol=1e-15)
    assert np.ptp(y[:, -1]) > np.ptp(y[:, len(x[0]) // 4])
    sigma = dresdner_katz_waveform(40, 0.1087, 0.0543, 2 * np.pi, 16, 2001).sigma
    assert sigma.dims == ("time", "s") and sigma.shape == (16, 39)


def test_phase_frequency_and_direction():
    wave = travelling_wave(30, 3 * np.pi, 0.5, n_frames=40)  # one period in time 2 pi
    basis = basis_dataset(wave.to_dataset())
    # the orbit is slightly elliptic on the discrete grid, so the phase is not exactly uniform
    assert basis.attrs["phase_frequency"] == pytest.approx(1 / (2 * np.pi), rel=1e-2)
    assert basis.attrs["variance_two_modes"] == pytest.approx(1.0)


def test_scaling_to_the_data_orbit():
    wave = travelling_wave(30, 3 * np.pi, 0.5, n_frames=40).to_dataset()
    plain = basis_dataset(wave)
    scaled = basis_dataset(wave, scale_to_data_orbit=True)
    q = scaled.q
    np.testing.assert_allclose(np.hypot(q.sel(mode=1), q.sel(mode=2)).mean(), 1.0)
    assert scaled.attrs["mean_orbit_radius"] == pytest.approx(plain.attrs["mean_orbit_radius"])
    q3 = ShapeBasis.from_dataset(scaled).project(wave.sigma).sel(mode=3)
    np.testing.assert_allclose(q3, 0, atol=1e-12)


def test_two_mode_variance_is_the_pca_share():
    """The plane search's score is pca_basis's explained variance of two modes, also
    with fewer frames than links (where the basis is completed)."""
    from oddehd.data.centreline import two_mode_variance
    from oddehd.data.shape_basis import pca_basis

    rng = np.random.default_rng(4)
    for n_links, n_frames in ((20, 64), (40, 12)):
        sigma = travelling_wave(n_links, 3 * np.pi, 1.0, n_frames=n_frames)
        sigma = sigma + 0.05 * rng.standard_normal(sigma.shape)
        basis = pca_basis(sigma)
        assert basis.W.shape == (n_links - 1, n_links - 1)
        np.testing.assert_allclose(basis.W.values.T @ basis.W.values, np.eye(n_links - 1),
                                   atol=1e-12)
        assert two_mode_variance(sigma) == pytest.approx(
            float(basis.explained_variance[:2].sum()), rel=1e-12)
