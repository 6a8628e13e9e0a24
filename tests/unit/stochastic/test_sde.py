"""The Stratonovich SDE engine against the closed forms; the literal A02 tensor is off."""

import numba
import numpy as np
import pytest

from oddehd.stochastic.noise import NoisyLimitCycle
from oddehd.stochastic import sde_kernels
from oddehd.stochastic.sde import simulate, trajectories
from oddehd.stochastic.normal_form import NormalForm

#: The tests of a module-scoped fixture run on one worker (it is computed once).
pytestmark = pytest.mark.xdist_group("test_sde")

P = dict(ke=-2.0, ko=1.0, kn=1.25, kno=0.8)  # kn != |ke|, so that paper typos would show
RUN = dict(n_traj=2048, t_burn=5.0, t_run=50.0, dt=1e-3, seed=11)


def within(sim, name, value, n_sigma=4.0):
    mean, err = float(sim[name]), float(sim[f"{name}_stderr"])
    assert abs(mean - value) < n_sigma * err, f"{name}: {mean} +- {err} vs {value}"


@pytest.fixture(scope="module")
def multiplicative():
    return simulate(NoisyLimitCycle(NormalForm(**P), "multiplicative", 0.3, 0.5), **RUN)


@pytest.fixture(scope="module")
def additive():
    return simulate(NoisyLimitCycle(NormalForm(**P), "additive", 0.3, 0.3), **RUN)


def test_ziggurat_layers_have_equal_area():
    """Every layer of the ziggurat is a rectangle of area v under exp(-x^2/2); the base
    strip holds the rectangle [0, r] x [0, f(r)] plus the tail beyond r."""
    from scipy.special import erfc

    f = lambda x: np.exp(-0.5 * x * x)  # noqa: E731
    r = sde_kernels._ZIG_R
    v = r * f(r) + np.sqrt(np.pi / 2) * erfc(r / np.sqrt(2))
    x = sde_kernels._ZIG_W * 2.0**52
    np.testing.assert_allclose(x[0] * f(r), v, rtol=1e-12)
    np.testing.assert_allclose(x[1:] * (sde_kernels._ZIG_FHI[1:] - sde_kernels._ZIG_FLO[1:]), v,
                               rtol=1e-9)
    np.testing.assert_allclose(sde_kernels._ZIG_FLO[1:], f(x[1:]), rtol=1e-15)
    assert sde_kernels._ZIG_FHI[-1] == 1.0 and x[1] == r and np.all(np.diff(x[1:]) < 0)


def test_normal_generator_is_standard_normal():
    """The simulations' normals: Kolmogorov-Smirnov, moments, both tails (the rare
    tail branch beyond r = 3.65 and the wedges), no correlation within or between
    trajectory streams."""
    from scipy import stats

    n = 2_000_000
    z = sde_kernels.normal_draws(7, 3, n)
    assert stats.kstest(z, "norm").pvalue > 1e-3
    assert abs(z.mean()) < 5 / np.sqrt(n) and abs(z.var() - 1) < 5 * np.sqrt(2 / n)
    assert abs(stats.kurtosis(z)) < 5 * np.sqrt(24 / n) and abs(stats.skew(z)) < 5 * np.sqrt(6 / n)
    for x in (sde_kernels._ZIG_R, 4.5):  # two-sided tail counts: Poisson within 5 sigma
        expected = 2 * n * stats.norm.sf(x)
        assert abs(np.sum(np.abs(z) > x) - expected) < 5 * np.sqrt(expected), x
    r = sde_kernels._ZIG_R
    assert abs(np.sum(z > r) - np.sum(z < -r)) < 5 * np.sqrt(2 * n * stats.norm.sf(r))
    tail = np.abs(z[np.abs(z) > r])  # the shape of the tail, given |z| > r
    assert stats.kstest(tail, lambda x: 1 - stats.norm.sf(x) / stats.norm.sf(r)).pvalue > 1e-3
    other = sde_kernels.normal_draws(7, 4, n)
    for a, b in ((z[1:], z[:-1]), (z, other), (z, sde_kernels.normal_draws(8, 3, n))):
        assert abs(np.corrcoef(a, b)[0, 1]) < 5 / np.sqrt(n)


def test_streams_of_neighbouring_seeds_and_trajectories_do_not_overlap():
    """No stream of a neighbouring seed or trajectory index is another one shifted by a
    few draws (a correlation at lag 0 does not see that): none of the first 1000
    normals of (seed, index) = (7 + k, 3) or (7, 3 + k) appears among the first
    200 000 of (7, 3).  With a start linear in the seed, seed 8's stream was seed 7's
    shifted by one draw and every value appeared; the simulated trajectories of
    seeds 0 and 2 had a correlation of 0.9999."""
    reference = set(sde_kernels.normal_draws(7, 3, 200_000).tolist())
    for seed, index in ((8, 3), (9, 3), (11, 3), (7, 4), (7, 5), (6, 3), (5, 3)):
        head = sde_kernels.normal_draws(seed, index, 1000)
        assert not reference.intersection(head.tolist()), (seed, index)


def test_multiplicative_moments_and_fluxes(multiplicative):
    th = NoisyLimitCycle.multiplicative(NormalForm(**P), D_r=0.3, D_theta=0.5)
    within(multiplicative, "r2", th.moment(2))
    within(multiplicative, "r4", th.moment(4))
    within(multiplicative, "J", th.areal_velocity)  # time-averaged (q1 dq2 - q2 dq1) / 2
    within(multiplicative, "J_from_r", th.areal_velocity)  # <(ko r^2 + kno r^4) / 2>
    within(multiplicative, "f_theta2", th.entropy_production * 0.5)
    within(multiplicative, "work_rate", th.work_rate)
    # Eq. E06 as printed (<f_theta^2>) is not the work rate: many standard errors off.
    w, err = float(multiplicative.work_rate), float(multiplicative.work_rate_stderr)
    assert abs(w - th.entropy_production * 0.5) > 20 * err


def test_additive_moments_and_fluxes(additive):
    th = NoisyLimitCycle.additive(NormalForm(**P), D=0.3)
    for name, value in (("r2", th.moment(2)), ("r4", th.moment(4)), ("J", th.areal_velocity),
                        ("J_from_r", th.areal_velocity), ("work_rate", th.work_rate),
                        ("r2_f_theta2", th.entropy_production * 0.3)):
        within(additive, name, value)


def test_histograms_and_current_match_theory(multiplicative):
    th = NoisyLimitCycle.multiplicative(NormalForm(**P), D_r=0.3, D_theta=0.5)
    r = multiplicative.r.values
    sim = multiplicative.radial_density.values
    # Bin averages of the theory density (bins of width dr).
    dr = r[1] - r[0]
    edges = np.linspace(0, r[-1] + dr / 2, 4 * r.size + 1)
    fine = th.radial_density(np.clip((edges[:-1] + edges[1:]) / 2, 1e-12, None))
    expected = fine.reshape(r.size, 4).mean(1)
    assert np.abs(sim - expected).max() < 0.02 * expected.max()
    q1, q2 = np.meshgrid(multiplicative.q1, multiplicative.q2, indexing="ij")
    j1, j2 = th.current(q1, q2)
    err = np.hypot(multiplicative.j1 - j1, multiplicative.j2 - j2)
    # Binned increments are noisy (noise ~ sqrt(dt) per step against a drift ~ dt).
    assert float(np.sqrt((err**2).sum() / (j1**2 + j2**2).sum())) < 0.2
    # The circulation (azimuthal current summed over the plane) within 3 %.
    rq = np.hypot(q1, q2)
    circ = lambda a, b: float(((-q2 * a + q1 * b) / rq).sum())
    assert circ(multiplicative.j1, multiplicative.j2) == pytest.approx(circ(j1, j2), rel=0.03)


def test_literal_tensor_is_not_the_parametric_noise():
    """Eq. A02's tensor applied literally adds sqrt(D_r D_theta) r to the radial drift."""
    lit = simulate(NoisyLimitCycle(NormalForm(**P), "literal", 0.3, 0.5), **RUN)
    parametric = NoisyLimitCycle.multiplicative(NormalForm(**P), D_r=0.3, D_theta=0.5)
    shifted = NoisyLimitCycle.multiplicative(
        NormalForm(P["ke"] - np.sqrt(0.15), P["ko"], P["kn"], P["kno"]), 0.3, 0.5)
    assert abs(float(lit.r2) - parametric.moment(2)) > 20 * float(lit.r2_stderr)
    within(lit, "r2", shifted.moment(2))
    within(lit, "r4", shifted.moment(4))


def test_weak_convergence_in_the_time_step():
    """Moments converge at second order, the increment estimator of J at first order."""
    th = NoisyLimitCycle.multiplicative(NormalForm(**P), D_r=0.3, D_theta=0.5)
    kw = dict(n_traj=4096, t_burn=5.0, t_run=100.0, seed=3)
    bias = []
    for dt in (0.2, 0.1, 0.05):
        s = simulate(NoisyLimitCycle(NormalForm(**P), "multiplicative", 0.3, 0.5), dt=dt, **kw)
        bias.append((abs(float(s.r2) - th.moment(2)), abs(float(s.J) - th.areal_velocity)))
    (r0, j0), (r1, j1), (r2, j2) = bias
    assert r0 / r1 > 3.0 and r1 / r2 > 3.0
    assert j0 / j1 > 1.7 and j1 / j2 > 1.7


def test_deterministic_and_independent_of_threads():
    kw = dict(n_traj=256, t_burn=1.0, t_run=5.0, dt=1e-2, seed=5)
    a = simulate(NoisyLimitCycle(NormalForm(**P), "multiplicative", 0.3, 0.5), **kw)
    traj = dict(n_samples=40, sample_interval=0.1, n_traj=5, t_burn=1.0, seed=5)
    qa = trajectories(NoisyLimitCycle(NormalForm(**P), "multiplicative", 0.3, 0.5), **traj)
    threads = numba.get_num_threads()
    numba.set_num_threads(1)
    try:
        b = simulate(NoisyLimitCycle(NormalForm(**P), "multiplicative", 0.3, 0.5), **kw)
        qb = trajectories(NoisyLimitCycle(NormalForm(**P), "multiplicative", 0.3, 0.5), **traj)
    finally:
        numba.set_num_threads(threads)
    assert a.equals(b) and qa.equals(qb)
    c = simulate(NoisyLimitCycle(NormalForm(**P), "multiplicative", 0.3, 0.5), **(kw | {"seed": 6}))
    assert not a.equals(c)


def test_stable_origin_collapses():
    # ln r drifts at -ke = -0.5 with variance 2 D_r t: after t = 40 even the largest of
    # 64 trajectories (about 2.4 standard deviations up) has r^2 ~ 1e-10.
    s = simulate(NoisyLimitCycle(NormalForm(0.5, 1.0, 1.0, 1.0), "multiplicative", 0.2, 0.2),
                 n_traj=64, t_burn=40.0, t_run=5.0, dt=1e-2)
    assert float(s.r2) < 1e-6 and abs(float(s.J)) < 1e-6


def test_bad_arguments():
    with pytest.raises(ValueError, match="noise must be one of"):
        simulate(NoisyLimitCycle(NormalForm(**P), "brownian", 0.1, 0.1))
    with pytest.raises(ValueError, match="D_r must equal"):
        simulate(NoisyLimitCycle(NormalForm(**P), "additive", 0.1, 0.2))
    with pytest.raises(ValueError, match="n_traj"):
        simulate(NoisyLimitCycle(NormalForm(**P), "multiplicative", 0.1, 0.1), n_traj=10)


def test_the_lanes_exponential_is_within_a_few_ulp_of_numpys():
    """The polynomial exponential of the multiplicative steps (it vectorises, np.exp
    does not) on its whole range, to 4 ulp."""
    x = np.linspace(-sde_kernels.EXP_SMALL, sde_kernels.EXP_SMALL, 20001)
    fast = np.array([sde_kernels._exp_small(v) for v in x])
    assert np.max(np.abs(fast / np.exp(x) - 1)) <= 4 * np.finfo(float).eps


@pytest.mark.parametrize("w1, exact", [(0.01, True), (1.5, False)])
def test_a_lane_step_is_the_exact_step_or_says_it_is_not(w1, exact):
    """Within the polynomial's range the lanes' step agrees with np.exp's to rounding;
    beyond it, it says so (and the simulation repeats that step with np.exp)."""
    args = (np.log(1.2), 0.3, 1.2, -1.0, 1.0, 1.0, 1.0, 0.5, 0.5, w1, -0.02, 2e-3)
    u, th, r, ok = sde_kernels._step_polar(*args, False)
    ue, the, re, _ = sde_kernels._step_polar(*args)
    assert ok == exact
    assert (u, th) == (ue, the)
    if exact:
        assert r == pytest.approx(re, rel=4 * np.finfo(float).eps)
