"""3-D free swimming (oddehd.filament.swimming3d) and the ellipsoidal head
(oddehd.filament.head): closed forms, the planar model, symmetries, convergence."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from oddehd.filament.head import Ellipsoid, ellipsoid_drag
from oddehd.filament.hydrodynamics import Filament
from oddehd.filament.kinematics import centreline, link_angles
from oddehd.filament.stokeslets import spheroid_drag
from oddehd.filament.swimming import CircleGait, swim
from oddehd.filament.swimming3d import (PhaseGait, body_resistance, rigid_velocity_3d,
                                        swim_3d)


def test_the_ellipsoid_has_the_sphere_and_spheroid_drags():
    """Stokes: 6 pi mu a, 8 pi mu a^3; a prolate spheroid: Chwang & Wu's closed forms."""
    force, torque = ellipsoid_drag([0.7, 0.7, 0.7], viscosity=2.0)
    np.testing.assert_allclose(force, 6 * np.pi * 2.0 * 0.7, rtol=1e-13)
    np.testing.assert_allclose(torque, 8 * np.pi * 2.0 * 0.7**3, rtol=1e-13)
    par, perp, rot = spheroid_drag(4.0, 0.5, viscosity=1.5)
    force, torque = ellipsoid_drag([2.0, 0.5, 0.5], viscosity=1.5)
    np.testing.assert_allclose(force, [par, perp, perp], rtol=1e-12)
    np.testing.assert_allclose(torque[1:], rot, rtol=1e-12)
    with pytest.raises(ValueError, match="three positive semi-axes"):
        ellipsoid_drag([1.0, 0.0, 1.0])


def planar_state(n_links, seed):
    """A planar shape and its rate as 3-D nodes and node rates (base at the origin,
    first link along x: the planar model's body frame)."""
    rng = np.random.default_rng(seed)
    sigma, sigma_dot = 0.3 * rng.standard_normal(n_links - 1), rng.standard_normal(n_links - 1)
    return sigma, sigma_dot, planar_nodes(sigma), planar_rates(sigma, sigma_dot)


PLANAR_MODELS = {"rft": {}, "rft_head": {"head_radius": 0.05},
                 "stokeslets": {"hydrodynamics": "stokeslets", "filament_radius": 0.02,
                                "points_per_link": 3},
                 "stokeslets_head": {"hydrodynamics": "stokeslets", "filament_radius": 0.02,
                                     "points_per_link": 3, "head_radius": 0.05,
                                     "head_points": 100}}


@pytest.mark.parametrize("model", PLANAR_MODELS)
def test_a_planar_shape_swims_as_the_planar_filament(model):
    """The 3-D velocities of a planar shape are the planar N-link filament's
    (x1dot, y1dot, theta1dot), to 1e-10, and have no component out of the plane: RFT
    with and without the spherical head, and Stokeslets (the same points, blobs and head
    surface; the planar model drops the z components by symmetry)."""
    filament = Filament(20, 3.0, 0.5, **PLANAR_MODELS[model])
    for seed in range(2):
        sigma, sigma_dot, nodes, rates = planar_state(20, seed)
        planar = filament.rigid_velocity(sigma, sigma_dot)
        twist = rigid_velocity_3d(filament, nodes, rates)
        np.testing.assert_allclose(twist[[0, 1, 5]], planar, rtol=1e-10,
                                   atol=1e-10 * np.abs(planar).max())
        assert np.all(np.abs(twist[[2, 3, 4]]) < 1e-12 * np.abs(planar).max())


def test_a_planar_gait_swims_the_planar_path():
    """One beat of a circle gait: the 3-D path and angle are the planar swim's (both
    RK4 with 200 steps; their schemes differ, by 1e-10 of the displacement here)."""
    filament = Filament(16, 2.5, 0.5)
    rng = np.random.default_rng(3)
    w2 = np.linalg.qr(rng.standard_normal((15, 2)))[0]
    gait = CircleGait(np.full(15, 0.05), w2, 0.8, 2 * np.pi)

    def nodes(t):
        return planar_nodes(gait.shape(t))

    def rates(t):
        return planar_rates(gait.shape(t), gait.rate(t))

    planar = swim(filament, gait, gait.period, 200)
    spatial = swim_3d(filament, nodes, rates, 0.0, gait.period, 200)
    end = spatial.isel(time=-1)
    # The planar swim's base moves; the 3-D body origin is that base.
    scale = np.hypot(float(planar.x[-1]), float(planar.y[-1]))
    np.testing.assert_allclose(end.position.values[:2],
                               [float(planar.x[-1]), float(planar.y[-1])], atol=1e-9 * scale)
    angle = np.arctan2(end.rotation.values[1, 0], end.rotation.values[0, 0])
    assert angle == pytest.approx(float(planar.theta[-1]), abs=1e-9)


def planar_nodes(sigma):
    return np.hstack([centreline(sigma), np.zeros((sigma.size + 2, 1))])


def planar_rates(sigma, sigma_dot):
    n = sigma.size + 1
    theta = link_angles(sigma)
    theta_dot = np.concatenate(([0.0], np.cumsum(sigma_dot)))
    steps = theta_dot[:, None] * np.column_stack([-np.sin(theta), np.cos(theta)]) / n
    return np.hstack([np.vstack([[0.0, 0.0], np.cumsum(steps, axis=0)]), np.zeros((n + 1, 1))])


def helix(n_nodes, turns=3.0, radius=0.05, pitch=0.3):
    """A right-handed helix along z; pitch = axial advance per turn."""
    phi = np.linspace(0.0, 2 * np.pi * turns, n_nodes)
    b = pitch / (2 * np.pi)
    return np.column_stack([radius * np.cos(phi), radius * np.sin(phi), b * phi])


def test_a_helix_has_the_rft_resistance_of_its_closed_form():
    """Axial translation A, rotation D and their coupling B of a helix of whole turns
    (Lighthill 1976; Purcell 1997): with pitch angle theta (tangent to axis) and arclength
    L, A = L (xi_par cos^2 + xi_perp sin^2), D = L R^2 (xi_par sin^2 + xi_perp cos^2),
    B = L R (xi_par - xi_perp) sin cos.  The polyline's chords converge to the helix as
    the square of the node spacing."""
    filament = Filament(10, 2.0, 0.6)
    xp, xn = filament.xi_par, filament.xi_perp
    radius, pitch, turns = 0.05, 0.3, 3.0
    b = pitch / (2 * np.pi)
    c = np.hypot(radius, b)
    sin, cos, length = radius / c, b / c, 2 * np.pi * turns * c
    exact = {(2, 2): length * (xp * cos**2 + xn * sin**2),
             (5, 5): length * radius**2 * (xp * sin**2 + xn * cos**2),
             (2, 5): length * radius * (xp - xn) * sin * cos}
    errors = []
    for n in (150, 300, 600):
        resistance = body_resistance(filament, helix(n, turns, radius, pitch))[0]
        errors.append(max(abs(resistance[k] / v - 1) for k, v in exact.items()))
    assert errors[-1] < 2e-4
    assert 3.5 < errors[0] / errors[1] < 4.5 and 3.5 < errors[1] / errors[2] < 4.5


def random_swimmer(seed):
    rng = np.random.default_rng(seed)
    nodes = np.cumsum(np.vstack([[0, 0, 0], 0.05 * rng.standard_normal((20, 3))
                                 + [0.05, 0, 0]]), axis=0)
    rates = rng.standard_normal(nodes.shape)
    axes = Rotation.random(random_state=seed).as_matrix()
    head = Ellipsoid((0.04, 0.025, 0.01), (-0.04, 0.01, 0.0),
                     tuple(map(tuple, axes)))
    return nodes, rates, head


def test_rotating_translating_and_mirroring_the_body_frame_moves_the_twist_with_it():
    filament = Filament(10, 3.0, 0.5)
    nodes, rates, head = random_swimmer(1)
    u, w = np.split(rigid_velocity_3d(filament, nodes, rates, head), 2)
    q = Rotation.random(random_state=7).as_matrix()
    turned = Ellipsoid(head.semi_axes, tuple(q @ head.centre),
                       tuple(map(tuple, np.asarray(head.axes) @ q.T)))
    u2, w2 = np.split(rigid_velocity_3d(filament, nodes @ q.T, rates @ q.T, turned), 2)
    np.testing.assert_allclose(u2, q @ u, atol=1e-12 * np.abs(u).max())
    np.testing.assert_allclose(w2, q @ w, atol=1e-12 * np.abs(w).max())
    d = np.array([0.3, -0.2, 0.1])
    moved = Ellipsoid(head.semi_axes, tuple(np.asarray(head.centre) + d), head.axes)
    u3, w3 = np.split(rigid_velocity_3d(filament, nodes + d, rates, moved), 2)
    np.testing.assert_allclose(w3, w, atol=1e-12 * np.abs(w).max())
    np.testing.assert_allclose(u3, u - np.cross(w, d), atol=1e-12 * np.abs(u).max())
    p = np.diag([1.0, 1.0, -1.0])  # a mirror image: Omega is a pseudovector
    mirrored = Ellipsoid(head.semi_axes, tuple(p @ head.centre),
                         tuple(map(tuple, np.asarray(head.axes) @ p)))
    u4, w4 = np.split(rigid_velocity_3d(filament, nodes @ p, rates @ p, mirrored), 2)
    np.testing.assert_allclose(u4, p @ u, atol=1e-12 * np.abs(u).max())
    np.testing.assert_allclose(w4, -p @ w, atol=1e-12 * np.abs(w).max())
    np.testing.assert_allclose(rigid_velocity_3d(filament, nodes, -rates, head),
                               -np.concatenate([u, w]), rtol=1e-13)  # time reversal


def helical_wave(amplitude=0.1, wavenumber=2 * np.pi * 1.5, omega=2 * np.pi, n=60):
    """A helical travelling wave along x (body frame) with a growing envelope."""
    s = np.linspace(0.0, 1.0, n)
    env = np.minimum(1.0, 4 * s)

    def nodes(t):
        phase = wavenumber * s - omega * t
        return np.column_stack([s, amplitude * env * np.cos(phase),
                                amplitude * env * np.sin(phase)])

    def rates(t):
        phase = wavenumber * s - omega * t
        return np.column_stack([np.zeros(n), amplitude * env * omega * np.sin(phase),
                                -amplitude * env * omega * np.cos(phase)])

    return nodes, rates


def test_the_path_converges_as_the_fourth_power_of_the_step():
    filament = Filament(10, 3.0, 0.5)
    head = Ellipsoid((0.05, 0.03, 0.012), (-0.05, 0.0, 0.0))
    nodes, rates = helical_wave()
    ends = {n: swim_3d(filament, nodes, rates, 0.0, 1.0, n, head).isel(time=-1)
            for n in (10, 20, 40, 320)}
    ref = ends[320]
    err = [np.abs(ends[n].position - ref.position).max() + np.abs(
        ends[n].rotation - ref.rotation).max() for n in (10, 20, 40)]
    assert float(np.abs(ref.position).max()) > 1e-3  # it swims
    assert 12 < float(err[0] / err[1]) < 20 and 12 < float(err[1] / err[2]) < 20
    r = ref.rotation.values
    np.testing.assert_allclose(r @ r.T, np.eye(3), atol=1e-14)


def test_the_mean_beat_and_its_rate_are_recovered_from_irregular_frames():
    """A beat of three harmonics, 272 frames at 90 fps (8.8 a beat, the public cell's)
    whose phase wanders about its mean rate: fitted at each frame's own phase, the series
    and the rate 2 pi f dX/dphase are exact to rounding; too few beats are refused."""
    rng = np.random.default_rng(2)
    coefficients = rng.standard_normal((7, 5, 3))
    truth = PhaseGait(coefficients, 10.26, 0.4)
    t = np.arange(272) / 90.0
    phase = truth.phase(t) + 0.3 * np.sin(2 * np.pi * 0.7 * t)  # a wandering beat
    nodes = np.array([truth.shape((p - truth.phase0) / (2 * np.pi * truth.frequency))
                      for p in phase])
    fitted = PhaseGait.fit(t, nodes, phase, 3)
    assert fitted.frequency == pytest.approx(10.26, rel=3e-3)  # the straight line
    for s in (0.013, 0.5, 1.7):  # at equal phases, shape and rate agree
        at = (fitted.phase(s) - truth.phase0) / (2 * np.pi * truth.frequency)
        np.testing.assert_allclose(fitted.shape(s), truth.shape(at), atol=1e-10)
        np.testing.assert_allclose(fitted.rate(s) / fitted.frequency,
                                   truth.rate(at) / truth.frequency, atol=1e-9)
    h = 1e-6
    np.testing.assert_allclose(truth.rate(0.3), (truth.shape(0.3 + h) - truth.shape(0.3 - h))
                               / (2 * h), rtol=1e-6)
    with pytest.raises(ValueError, match="too few"):
        PhaseGait.fit(t[:8], nodes[:8], phase[:8], 3)


def test_the_stokeslet_head_has_the_ellipsoids_exact_drag():
    """Surface Stokeslets on the human head's ellipsoid (aspect 4) against its exact
    resistance: within 3 % at 300 points, 1.5 % at 1200."""
    from oddehd.filament.head import HUMAN_HEAD_UM
    from oddehd.filament.polyline import twist_maps
    from oddehd.filament.stokeslets import regularized_stokeslet

    head = Ellipsoid(tuple(np.array(HUMAN_HEAD_UM) / 2))
    exact = np.concatenate(ellipsoid_drag(head.semi_axes))
    for n, tol in ((300, 0.03), (1200, 0.015)):
        points, eps = head.surface(n)
        g = twist_maps(points).reshape(-1, 6)
        resistance = g.T @ np.linalg.solve(regularized_stokeslet(points, eps, 1.0), g)
        assert np.abs(np.diag(resistance) / exact - 1).max() < tol, n


def test_stokeslets_tend_to_rft_with_the_slender_body_log_correction():
    """A non-planar travelling wave: Stokeslets against RFT with the same (spheroid)
    calibration differ by O(1 / ln(L / a)) (Lighthill 1976): the relative difference of
    the twist falls as the radius shrinks, and times ln(1 / a) it stays near 0.23."""
    s = np.linspace(0.0, 1.0, 61)
    phase = 2 * np.pi * 1.2 * s - 0.2 * np.pi
    nodes = np.column_stack([s, 0.08 * np.sin(phase), 0.04 * np.sin(phase + 1.0)])
    rates = np.column_stack([0 * s, -0.08 * 2 * np.pi * np.cos(phase),
                             -0.04 * 2 * np.pi * np.cos(phase + 1.0)])
    segment = np.linalg.norm(np.diff(nodes, axis=0), axis=1).max()
    scaled = []
    for a in (1e-2, 3e-3, 1e-3):
        par, perp, _ = spheroid_drag(1.0, a)
        rft = rigid_velocity_3d(Filament(60, 3.0, par / perp, filament_radius=a), nodes, rates)
        stokes = rigid_velocity_3d(
            Filament(60, 3.0, hydrodynamics="stokeslets", filament_radius=a,
                     points_per_link=int(np.ceil(segment / a))), nodes, rates)
        scaled.append(np.linalg.norm(stokes - rft) / np.linalg.norm(rft) * np.log(1 / a))
    assert scaled[0] / np.log(1e2) > scaled[1] / np.log(1 / 3e-3) > scaled[2] / np.log(1e3)
    assert 0.15 < min(scaled) and max(scaled) < 0.35 and max(scaled) / min(scaled) < 1.1


def test_sparse_stokeslets_are_refused_in_one_line():
    """The filament's own check passes (200 links); the centreline's long segments not."""
    filament = Filament(200, 3.0, hydrodynamics="stokeslets", filament_radius=0.01,
                        points_per_link=2)
    with pytest.raises(ValueError, match="0.0[0-9]+ apart are too sparse .* points_per_link"):
        rigid_velocity_3d(filament, helix(20), np.zeros((20, 3)))


def test_a_helix_turning_against_a_head_swims_as_the_propulsion_matrix_says():
    """A helical wave: a rigid helix rotating at omega about its axis in the frame of a
    spherical head on that axis (a bacterium's propulsion; Purcell 1997, Lighthill 1976).
    The axial closed form, ``(A + A_h) U + B Omega_h = 0`` and
    ``B U + D Omega_h + D_h Omega = 0`` with ``Omega_h = Omega + omega``, leaves out the
    transverse couplings of a finite helix, which fall like 1 / turns: the full 3-D solve
    agrees within 1e-3 at 16 turns, the difference falling as the helix lengthens."""
    filament = Filament(10, 2.0, 0.6)
    xp, xn, mu = filament.xi_par, filament.xi_perp, filament.viscosity
    radius, pitch, omega, a = 0.05, 0.3, 2 * np.pi, 0.2
    head = Ellipsoid.sphere(a, (0.0, 0.0, -a - 0.02))
    b = pitch / (2 * np.pi)
    c = np.hypot(radius, b)
    sin, cos = radius / c, b / c
    differences = []
    for turns in (4, 8, 16):
        nodes = helix(200 * turns + 1, turns, radius, pitch)
        rates = omega * np.column_stack([-nodes[:, 1], nodes[:, 0], np.zeros(len(nodes))])
        twist = rigid_velocity_3d(filament, nodes, rates, head)
        length = 2 * np.pi * turns * c
        big_a = length * (xp * cos**2 + xn * sin**2) + 6 * np.pi * mu * a
        big_b = length * radius * (xp - xn) * sin * cos
        big_d = length * radius**2 * (xp * sin**2 + xn * cos**2)
        u, spin = np.linalg.solve([[big_a, big_b], [big_b, big_d + 8 * np.pi * mu * a**3]],
                                  [-big_b * omega, -big_d * omega])
        differences.append(max(abs(twist[2] / u - 1), abs(twist[5] / spin - 1)))
    assert differences[-1] < 1e-3
    assert differences[0] > differences[1] > differences[2]
