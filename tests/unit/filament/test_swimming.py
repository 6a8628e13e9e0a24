"""Free swimming: scallop theorem, time-step convergence, direction, covariance."""

import numpy as np
import pytest

from oddehd.filament.hydrodynamics import Filament
from oddehd.stochastic.normal_form import NormalForm
from oddehd.data.shape_basis import pca_basis
from oddehd.filament.swimming import CircleGait, LineGait, swim
from oddehd.data.waveforms import travelling_wave

#: The tests of a module-scoped fixture run on one worker (it is computed once).
pytestmark = pytest.mark.xdist_group("test_swimming")


@pytest.fixture(scope="module")
def setup():
    n = 30
    basis = pca_basis(travelling_wave(n, 3 * np.pi, 1.0))
    return Filament(n, 3.0), basis, CircleGait.limit_cycle(basis, NormalForm())


def displacement(ds):
    return np.array([ds.x[-1] - ds.x[0], ds.y[-1] - ds.y[0], ds.theta[-1] - ds.theta[0]])


def test_reciprocal_stroke_gives_no_net_motion(setup):
    filament, basis, gait = setup
    line = LineGait(basis.sigma0.values, basis.W.values[:, 0], 1.0, 1.0)
    back_and_forth = displacement(swim(filament, line, line.period, 200))
    cycle = displacement(swim(filament, gait, gait.period, 200))
    assert np.abs(back_and_forth[:2]).max() < 1e-6 * np.abs(cycle[:2]).max()
    assert abs(back_and_forth[2]) < 1e-10


def test_displacement_converges_fourth_order_in_time_step(setup):
    filament, _, gait = setup
    d = [displacement(swim(filament, gait, gait.period, n))[:2] for n in (20, 40, 80, 160)]
    errs = [np.linalg.norm(a - d[-1]) for a in d[:-1]]
    assert errs[-1] < 1e-6 * np.linalg.norm(d[-1])
    assert errs[0] / errs[1] > 10  # RK4: 16 asymptotically


def test_swims_against_wave_travel(setup):
    filament, _, gait = setup
    ds = swim(filament, gait, gait.period, 100, n_snapshots=20)
    chord = np.array([(ds.x_node[:, -1] - ds.x_node[:, 0]).mean(),
                      (ds.y_node[:, -1] - ds.y_node[:, 0]).mean()])
    d = displacement(ds)[:2]
    assert d @ chord < -0.9 * np.linalg.norm(d) * np.linalg.norm(chord)


def test_rotation_and_translation_covariance(setup):
    filament, _, gait = setup
    a = swim(filament, gait, gait.period, 40)
    b = swim(filament, gait, gait.period, 40, origin=(1.0, 2.0), angle=0.8)
    c, s = np.cos(0.8), np.sin(0.8)
    np.testing.assert_allclose(b.x, 1.0 + c * a.x - s * a.y, atol=1e-12)
    np.testing.assert_allclose(b.y, 2.0 + s * a.x + c * a.y, atol=1e-12)
    np.testing.assert_allclose(b.theta, a.theta + 0.8, atol=1e-12)


def test_rotate_equals_starting_rotated(setup):
    from oddehd.filament.swimming import rotate

    filament, _, gait = setup
    a = rotate(swim(filament, gait, gait.period, 40, n_snapshots=4), 0.8)
    b = swim(filament, gait, gait.period, 40, n_snapshots=4, angle=0.8)
    for name in ("x", "y", "theta", "x_node", "y_node"):
        np.testing.assert_allclose(a[name], b[name], atol=1e-12)


def test_snapshots_are_the_centreline(setup):
    filament, _, gait = setup
    ds = swim(filament, gait, gait.period, 40, n_snapshots=8)
    assert ds.sizes["snapshot_time"] == 8 and ds.sizes["node"] == 31
    seg = np.hypot(np.diff(ds.x_node, axis=1), np.diff(ds.y_node, axis=1))
    np.testing.assert_allclose(seg, 1 / 30)
    np.testing.assert_allclose(ds.x_node[:, 0], ds.x.sel(time=ds.snapshot_time))
