"""The stochastic normal form inferred with SFI, validated on our own simulator.

Trajectories of known parameters come from :func:`oddehd.stochastic.sde.trajectories` (the
engine checked against the closed forms in test_sde.py).  Fine sampling: 128
samples per period, 100 periods: the linear diffusion estimates carry a bias of
relative order (2 pi / samples per period)^2 (1 % at 64), which must stay below
their standard error for the coverage check to be honest (docs/noise_inference.md).
"""

import functools

import numpy as np
import pytest
import xarray as xr
from helpers.workflow import ROOT

from oddehd.stochastic.fit_statistics import areal_velocity
from oddehd.stochastic.inference import ELASTIC, fit_normal_form
from oddehd.stochastic.sfi import NORMAL_FORM_TERMS
from oddehd.stochastic.noise import NoisyLimitCycle
from oddehd.stochastic.noise_models import NOISE_MODEL_REGISTRY
from oddehd.stochastic.sde import trajectories
from oddehd.stochastic.normal_form import NormalForm

#: The tests of a module-scoped fixture run on one worker (it is computed once).
pytestmark = pytest.mark.xdist_group("test_inference")

TRUTH = {"ke": -1.0, "ko": 1.0, "kn": 1.0, "kno": 0.5}
NOISE = {"additive": {"D": 0.2}, "multiplicative": {"D_r": 0.1, "D_theta": 0.2}}
PERIOD = 2 * np.pi / (TRUTH["ko"] + TRUTH["kno"] * 1.0)
SAMPLES_PER_PERIOD, N_PERIODS, N_SEEDS = 128, 100, 20


def simulated(model, n_traj=1, seed=0, samples_per_period=SAMPLES_PER_PERIOD,
              n_periods=N_PERIODS, noise=None):
    d = noise or NOISE[model]
    d_r, d_t = (d["D"], d["D"]) if model == "additive" else (d["D_r"], d["D_theta"])
    return trajectories(NoisyLimitCycle(NormalForm(*TRUTH.values()), model, d_r, d_t),
                        n_samples=int(samples_per_period * n_periods),
                        sample_interval=PERIOD / samples_per_period, n_traj=n_traj, seed=seed)


def z_scores(fit, model, estimator="linear"):
    """(estimate - truth) / standard error of every parameter of one fit."""
    out = {}
    for name, value in (TRUTH | NOISE[model]).items():
        sel = dict(noise=model, estimator=estimator) if name in ELASTIC else dict(
            estimator=estimator)
        out[name] = float((fit[name].sel(**sel) - value) / fit[f"{name}_stderr"].sel(**sel))
    return out


def _fits(model, n_traj):
    """Linear fits of the first ``n_traj`` fine-sampled trajectories of seed 11 (trajectory
    i is the same in every call: one random stream per trajectory)."""
    q = simulated(model, n_traj=n_traj, seed=11)
    return [fit_normal_form(q.isel(trajectory=i), noise=model, estimator="linear",
                            select_model=False).to_dataset() for i in range(n_traj)]


@pytest.fixture(scope="module", params=["additive", "multiplicative"])
def one_seed(request):
    """The fit of one trajectory of each noise model (the quick tier's seed)."""
    return request.param, _fits(request.param, 1)[0]


@pytest.fixture(scope="module", params=["additive", "multiplicative"])
def seeds(request):
    """The fits of N_SEEDS independent fine-sampled trajectories of one noise model."""
    return request.param, _fits(request.param, N_SEEDS)


def test_every_parameter_within_three_standard_errors(one_seed):
    model, fit = one_seed
    z = z_scores(fit, model)
    assert max(abs(v) for v in z.values()) < 3, z
    assert fit.attrs["recommended_estimator"] == "linear"
    # The phase speed ko + kno r^2 is a little above 1.5 (<r^2> > 1 with noise).
    assert fit.attrs["samples_per_period"] == pytest.approx(SAMPLES_PER_PERIOD, rel=0.1)


@pytest.mark.validation
def test_standard_errors_are_honest(seeds):
    """About 95 % of the 2-sigma intervals contain the truth, and the z-scores have unit
    spread, over N_SEEDS seeds and every parameter (pooled)."""
    model, fits = seeds
    z = np.array([list(z_scores(fit, model).values()) for fit in fits])
    coverage = np.mean(np.abs(z) < 2)
    assert coverage > 0.88, (coverage, z.round(2))
    assert 0.8 < z.std() < 1.2, z.std()
    # No elastic constant is biased (3 standard errors of the mean z); the noise
    # strengths carry the linear estimator's known (2 pi / samples per period)^2 bias.
    mean = dict(zip(TRUTH | NOISE[model], z.mean(axis=0)))
    assert all(abs(mean[k]) < 3 / np.sqrt(N_SEEDS) for k in TRUTH), mean
    assert all(abs(mean[k]) < 1.0 for k in NOISE[model]), mean


def test_the_fit_result_reads_the_same_numbers_as_its_dataset():
    q = simulated("multiplicative", seed=4).isel(trajectory=0)
    fit = fit_normal_form(q, estimator=("linear", "parametric"), select_model=False)
    ds = fit.to_dataset()
    for noise in fit.noise:
        for est in fit.estimator:
            at = dict(noise=noise, estimator=est)
            np.testing.assert_array_equal(fit.values(noise, est),
                                          [float(ds[k].sel(**at)) for k in ELASTIC])
            np.testing.assert_array_equal(fit.covariance(noise, est),
                                          ds.elastic_cov.sel(**at).values)
            names = NOISE_MODEL_REGISTRY[noise].strengths
            np.testing.assert_array_equal(fit.noise_strengths(noise, est),
                                          [float(ds[n].sel(estimator=est)) for n in names])
            form = fit.normal_form(noise, est, kd=0.5)
            assert (form.ke, form.ko, form.kn, form.kno, form.kd) == (
                *fit.values(noise, est), 0.5)
    # The defaults are the first fitted; a model not fitted is named.
    np.testing.assert_array_equal(fit.values(), fit.values(fit.noise[0], "linear"))
    assert "pastis_kept" not in ds and ds.attrs["n_samples"] == q.sizes["time"]
    with pytest.raises(ValueError, match="estimator 'quadratic' was not fitted"):
        fit.values(estimator="quadratic")


def test_the_ito_shift_of_multiplicative_noise_is_applied():
    """With D_r != D_theta the Ito drift's linear coefficient is -(ke - D_r + D_theta):
    the same data read as additive noise (no shift) give ke higher by D_theta - D_r."""
    noise = {"D_r": 0.05, "D_theta": 0.45}
    q = simulated("multiplicative", seed=3, noise=noise).isel(trajectory=0)
    fit = fit_normal_form(q, estimator="linear", select_model=False).to_dataset()
    ke, err = fit.ke.sel(estimator="linear"), fit.ke_stderr.sel(estimator="linear")
    assert abs(float(ke.sel(noise="multiplicative")) - TRUTH["ke"]) < 3 * float(
        err.sel(noise="multiplicative"))
    shift = float(fit.D_theta.sel(estimator="linear") - fit.D_r.sel(estimator="linear"))
    assert shift == pytest.approx(noise["D_theta"] - noise["D_r"], rel=0.1)
    assert float(ke.sel(noise="additive") - ke.sel(noise="multiplicative")) == pytest.approx(
        shift, rel=1e-9)
    assert float(ke.sel(noise="additive")) - TRUTH["ke"] > 3 * float(
        err.sel(noise="multiplicative"))


@pytest.mark.parametrize("model", ["additive", "multiplicative"])
def test_a_pure_normal_form_gains_no_cubic_terms(model):
    """PASTIS on a general cubic drift keeps the normal form's four terms, nothing else."""
    fit = fit_normal_form(simulated(model, seed=5).isel(trajectory=0), noise=model,
                          estimator="linear").to_dataset()
    kept = fit.pastis_kept.to_series()
    assert int(fit.n_terms_beyond_normal_form) == 0, kept[kept > 0]
    assert kept[list(NORMAL_FORM_TERMS)].all()


def realized(x, model):
    """The entropy production that SFI's estimator targets on one record: the projected
    velocity f_theta J q contracted with the constant mean diffusion, at the true
    parameters on the record's own samples (so the record's fluctuation cancels)."""
    r2 = (x**2).sum(axis=1)
    r2_f2 = np.mean(r2 * (TRUTH["ko"] + TRUTH["kno"] * r2) ** 2)
    d = NOISE[model]
    mean_d = d["D"] if model == "additive" else (d["D_r"] + d["D_theta"]) * np.mean(r2) / 2
    return r2_f2 / mean_d


@functools.cache
def long_record(model, samples):
    """The samples and the fit of a 1000-period record of one noise model."""
    q = simulated(model, seed=21, samples_per_period=samples, n_periods=1000).isel(trajectory=0)
    fit = fit_normal_form(q, noise=model, estimator="linear", select_model=False)
    return q.values, fit.to_dataset()


#: The long records of the convergence study: additive at 64 and 128 samples per period,
#: and multiplicative at 128.
LONG_RECORDS = (("additive", 64), ("additive", 128), ("multiplicative", 128))


@pytest.mark.parametrize("record", [
    LONG_RECORDS[1],
    pytest.param(LONG_RECORDS[0], marks=pytest.mark.validation),
    pytest.param(LONG_RECORDS[2], marks=pytest.mark.validation),
], ids=lambda r: f"{r[0]}-{r[1]}")
def test_entropy_production_of_the_normal_form(record):
    """The closed form at the inferred parameters agrees with the truth within its
    (delta-method) standard error, for both noise models (one record in the quick tier)."""
    model, samples = record
    _, fit = long_record(model, samples)
    d = NOISE[model]
    truth = NoisyLimitCycle(NormalForm(*TRUTH.values()), model, d.get("D", d.get("D_r")),
                            D_theta=d.get("D", d.get("D_theta"))).entropy_production
    sel = dict(noise=model, estimator="linear")
    value = float(fit.entropy_production_normal_form.sel(**sel))
    err = float(fit.entropy_production_normal_form_stderr.sel(**sel))
    assert abs(value - truth) < 3 * err, (model, samples, value, err, truth)
    assert err < 0.05 * truth


@pytest.mark.validation
def test_sfi_entropy_production_converges_at_first_order():
    """SFI's estimate (Stratonovich velocity moments projected on the normal-form basis,
    contracted with the mean diffusion) is biased low, and the bias falls at least as
    fast as the sampling interval (to 3 % at 128 samples per period).  For multiplicative
    noise it is the constant-diffusion quantity <r^2 f_theta^2> / D_mean, not the closed form
    <f_theta^2> / D_theta."""
    long_records = {key: long_record(*key) for key in LONG_RECORDS}
    bias = {}
    for key, (x, fit) in long_records.items():
        bias[key] = float(fit.entropy_production_sfi) / realized(x, key[0]) - 1
    assert -0.12 < bias["additive", 64] < -0.04, bias
    assert 1.4 < bias["additive", 64] / bias["additive", 128] < 4.5, bias
    assert -0.1 < bias["multiplicative", 128] < 0, bias
    d = NOISE["multiplicative"]
    closed = NoisyLimitCycle.multiplicative(NormalForm(*TRUTH.values()), d["D_r"], d["D_theta"])
    x, fit = long_records["multiplicative", 128]
    assert abs(float(fit.entropy_production_sfi) / closed.entropy_production - 1) > 0.15


@pytest.mark.parametrize("n_periods", [
    100, pytest.param(400, marks=pytest.mark.validation)])
def test_coarse_sampling_parametric_beats_linear(n_periods):
    """At the human sperm record's sampling (8.8 frames per beat) the linear estimator's
    Euler secant underestimates the phase speed; the parametric one (RK4 flow) does not
    (a record of 100 beats in the quick tier, 400 in the validation tier)."""
    q = simulated("multiplicative", seed=4, samples_per_period=8.8, n_periods=n_periods)
    fit = fit_normal_form(q.isel(trajectory=0), noise="multiplicative",
                          select_model=False).to_dataset()
    assert fit.attrs["recommended_estimator"] == "parametric"
    omega = (fit.ko + fit.kno * np.sqrt(np.abs(fit.ke / fit.kn)) ** 2).sel(
        noise="multiplicative")
    true_omega = TRUTH["ko"] + TRUTH["kno"]
    err = np.abs(omega - true_omega)
    assert float(err.sel(estimator="parametric")) < 0.5 * float(err.sel(estimator="linear"))
    assert float(err.sel(estimator="parametric")) < 0.05 * true_omega


def test_areal_velocity_of_sampled_circles_is_exact():
    """J = omega r^2 / 2 on a circle at any sampling (the polygon would lose
    sin(dtheta) / dtheta)."""
    for samples in (8.8, 64):
        t = np.arange(500) / samples
        x = 1.3 * np.stack([np.cos(2 * np.pi * t), np.sin(2 * np.pi * t)], axis=1)
        j, err = areal_velocity(x, 1 / samples)
        assert j == pytest.approx(np.pi * 1.3**2, rel=1e-12) and err < 1e-12


@pytest.mark.parametrize("change, message", [
    (lambda q: q.isel(time=slice(0, 10)), "at least 16"),
    (lambda q: q.assign_coords(time=q.time ** 1.1), "uniform"),
    (lambda q: q.isel(mode=[0]), "two modes"),
    (lambda q: q.where((q.time != q.time[5]) | (q.mode != 1)), "NaN"),
    (lambda q: q.where(q.time > q.time[9]), "10 of 40 frames are NaN"),
    (lambda q: q.rename(mode="m"), "dims"),
    (lambda q: q * 0 + 0.3, "does not change in time"),
])
def test_bad_trajectories_are_refused(change, message):
    """(A frame NaN in every mode is a frame dropped as failed, a gap for the fit; one NaN
    coordinate, or a fifth of the frames dropped, is not.)"""
    q = xr.DataArray(np.ones((40, 3)), dims=("time", "mode"),
                     coords={"time": np.arange(40) * 0.1, "mode": [1, 2, 3]})
    with pytest.raises(ValueError, match=message):
        fit_normal_form(change(q))
    with pytest.raises(ValueError, match="noise must be among"):
        fit_normal_form(q, noise="pink")


def test_the_recommended_estimator_follows_the_sampling_and_the_measurement_noise():
    from oddehd.stochastic.measurement_noise import MAX_LINEAR_RATIO, recommended_estimator

    assert recommended_estimator(64, 0.0) == "linear"
    assert recommended_estimator(8.8, 0.0) == "parametric"
    assert recommended_estimator(64, 0.99 * MAX_LINEAR_RATIO) == "linear"
    assert recommended_estimator(64, 1.01 * MAX_LINEAR_RATIO) == "parametric"


def test_frames_dropped_from_a_trajectory_are_gaps():
    """A trajectory with 5 of its 800 frames NaN (a tracker's failed frames) fits as the
    whole one does, within a fifth of a standard error: the increments that touch them
    are left out, nothing else."""
    q = trajectories(NoisyLimitCycle(NormalForm(-1.0, 1.0, 1.0, 0.5), "multiplicative", 0.1,
                                     0.1), n_samples=800, sample_interval=2 * np.pi / 1.5 / 64,
                     seed=4).isel(trajectory=0)
    q = q.assign_coords(time=q.time.assign_attrs(units="s"))
    gaps = q.copy()
    gaps[[100, 101, 350, 600, 799]] = np.nan
    whole, holed = (fit_normal_form(x, "multiplicative", "linear", select_model=False).to_dataset()
                    for x in (q, gaps))
    for name in ("ke", "ko", "kn", "kno", "D_r", "D_theta"):
        a, b = float(whole[name].squeeze()), float(holed[name].squeeze())
        assert abs(a - b) < 0.2 * float(whole[f"{name}_stderr"].squeeze()), name


def _sfi_class():
    from oddehd.stochastic.sfi import import_sfi

    return import_sfi().OverdampedLangevinInference


def test_an_entropy_production_sfi_cannot_form_is_nan_with_a_warning(monkeypatch):
    """SFI's error bar is sqrt(2 DeltaS + (2 N_b)^2), complex when an ill-conditioned
    Gram matrix makes DeltaS very negative (seen with strong tracking noise): float()
    then raises TypeError inside SFI.  The estimate becomes NaN, the fit goes on."""
    from oddehd.errors import InferenceWarning

    def negative_delta_s(self, *args, **kwargs):
        return float((2.0 * -50.0 + (2.0 * 4) ** 2) ** 0.5)  # what SFI computes

    monkeypatch.setattr(_sfi_class(), "compute_entropy_production", negative_delta_s)
    q = simulated("additive", n_periods=20).isel(trajectory=0)
    with pytest.warns(InferenceWarning, match="entropy production cannot be formed"):
        fit = fit_normal_form(q, noise="additive", estimator="linear",
                              select_model=False).to_dataset()
    assert np.isnan(float(fit.entropy_production_sfi))
    assert np.isfinite(float(fit.ke.squeeze()))


@pytest.mark.parametrize("method, step", [
    ("infer_force_linear", "SFI's linear drift fit failed (RuntimeError: XLA ran out"),
    ("infer_diffusion_linear", "SFI's linear diffusion fit (additive noise) failed "
                               "(RuntimeError: XLA ran out"),
])
def test_whatever_sfi_raises_is_one_line_naming_the_step(monkeypatch, method, step):
    from oddehd.errors import InferenceError

    def fail(self, *args, **kwargs):
        raise RuntimeError("XLA ran out of memory\n  (a multi-line message)")

    monkeypatch.setattr(_sfi_class(), method, fail)
    q = simulated("additive", n_periods=20).isel(trajectory=0)
    with pytest.raises(InferenceError) as err:
        fit_normal_form(q, noise="additive", estimator="linear", select_model=False)
    assert str(err.value).startswith(step) and "\n" not in str(err.value)


def test_a_record_with_strong_tracking_noise_gives_no_traceback(tmp_path):
    """The synthetic microscopy record (90 fps, 279 frames, 46 um) with 1 um of tracking
    noise, seed 1, where SFI's entropy production cannot be formed on the development
    machine: `oddehd noise` ends with status 0 and one warning line instead of
    SFI's TypeError (elsewhere the estimate may form: then it is finite)."""
    import contextlib
    import io

    from oddehd.cli import main
    from oddehd.data.synthetic import microscopy_record

    source = tmp_path / "record.nc"
    microscopy_record(tracking_noise_um=1.0, seed=1).drop_vars("q_true").to_netcdf(source)
    err = io.StringIO()
    with contextlib.redirect_stderr(err):
        status = main(["noise", str(source), "-o", str(tmp_path / "fit.nc"), "--noise",
                       "additive", "--estimator", "linear", "--no-model-selection"])
    assert status == 0, err.getvalue()
    assert "Traceback" not in err.getvalue()
    ep = float(xr.load_dataset(tmp_path / "fit.nc").entropy_production_sfi)
    warned = "oddehd: warning: SFI's entropy production cannot be formed" in err.getvalue()
    assert warned == np.isnan(ep), err.getvalue()


def test_the_command_names_the_input_and_the_step_of_an_sfi_failure(monkeypatch, tmp_path):
    from helpers.cli import oddehd_cli, trajectory_file

    def fail(self, *args, **kwargs):
        raise RuntimeError("XLA ran out of memory")

    monkeypatch.setattr(_sfi_class(), "infer_force_linear", fail)
    source = trajectory_file(tmp_path / "q.nc", n=200)
    proc = oddehd_cli("noise", source, "-o", tmp_path / "o.nc", "--estimator", "linear")
    assert proc.returncode == 2
    assert proc.stderr.strip().splitlines() == [
        f"oddehd: error: {source}: SFI's linear drift fit failed (RuntimeError: XLA ran out "
        "of memory)"]
    assert not (tmp_path / "o.nc").exists()


def test_without_the_inference_extra_the_command_names_it(monkeypatch, tmp_path):
    """`pip install oddehd` has no SFI nor JAX: `oddehd noise` says in one line which
    extra to install (the core install was also checked by hand in a clean venv)."""
    import sys

    from helpers.cli import oddehd_cli, trajectory_file

    monkeypatch.setitem(sys.modules, "SFI", None)  # import SFI raises ImportError
    source = trajectory_file(tmp_path / "q.nc", n=200)
    proc = oddehd_cli("noise", source, "-o", tmp_path / "o.nc")
    assert proc.returncode == 2
    line, = proc.stderr.strip().splitlines()
    assert line.startswith("oddehd: error: ") and "pip install 'oddehd[inference]'" in line
    assert not (tmp_path / "o.nc").exists()


def test_the_core_dependencies_leave_out_sfi_and_jax():
    import tomllib

    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    core = " ".join(project["dependencies"]).lower()
    assert "jax" not in core and "stochasticforceinference" not in core
    assert any(d.startswith("StochasticForceInference") for d in
               project["optional-dependencies"]["inference"])


def test_the_areal_velocity_of_the_shortest_record_has_an_error_bar():
    """MIN_SAMPLES samples give 15 steps: blocks of one step each, none empty (16 blocks
    of 15 steps gave a NaN error bar and numpy's empty-slice warning)."""
    import warnings

    t = np.arange(16) / 8.0
    x = np.stack([np.cos(2 * np.pi * t), np.sin(2 * np.pi * t)], axis=1) * (1 + 0.1 * t)[:, None]
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        j, err = areal_velocity(x, 1 / 8.0)
    assert np.isfinite(j) and np.isfinite(err) and err > 0


def test_the_measurement_bias_of_each_diffusion_basis_in_closed_form():
    """A constant bias B of the local diffusion estimates, fitted on a circle of radius
    r sampled uniformly in phase: additive D gains tr(B) / 2; multiplicative D_r and
    D_theta each gain tr(B) / (2 r^2) (q q^T and Jq Jq^T average to r^2 I / 2)."""
    from oddehd.stochastic.measurement_noise import measurement_bias

    phi = 2 * np.pi * np.arange(400) / 400
    r = 0.7
    x = r * np.stack([np.cos(phi), np.sin(phi)], axis=1)
    bias = np.array([[0.3, 0.05], [0.05, 0.1]])
    np.testing.assert_allclose(measurement_bias("additive", x, bias), [0.2], rtol=1e-12)
    np.testing.assert_allclose(measurement_bias("multiplicative", x, bias),
                               [0.2 / r**2] * 2, rtol=1e-12)
    with_join = np.insert(x, 200, np.nan, axis=0)  # a join between blocks is ignored
    np.testing.assert_allclose(measurement_bias("additive", with_join, bias), [0.2])


@pytest.fixture(scope="module")
def noisy_positions():
    """An additive-noise trajectory observed with white measurement noise of
    covariance Lambda = diag(1.2, 0.8) D dt (the ratio tr Lambda / (tr(D) dt) = 1,
    where the noise-robust estimators take over)."""
    q = simulated("additive", seed=23).isel(trajectory=0)
    dt = float(q.time[1] - q.time[0])
    lam = np.diag([1.2, 0.8]) * NOISE["additive"]["D"] * dt
    rng = np.random.default_rng(5)
    observed = q + rng.multivariate_normal(np.zeros(2), lam, size=q.shape[0])
    return observed, lam


def test_white_measurement_noise_is_corrected_for(noisy_positions):
    """Uncorrected, the linear fit reads the noise as diffusion (D about 0.5 for 0.2)
    and as a restoring force; given Lambda, D, ke and ko are within 4 standard errors
    of the truth, and the fit records the ratio and its choice of estimator."""
    observed, lam = noisy_positions
    raw = fit_normal_form(observed, noise="additive", estimator="linear",
                          select_model=False).to_dataset()
    assert z_scores(raw, "additive")["D"] > 10
    fit = fit_normal_form(observed, noise="additive", estimator="linear", select_model=False,
                          measurement_noise=lam).to_dataset()
    z = z_scores(fit, "additive")
    assert all(abs(z[k]) < 4 for k in ("D", "ke", "ko")), z
    assert fit.attrs["measurement_noise_ratio"] == pytest.approx(1.0, rel=0.15)
    assert fit.attrs["measurement_noise_variance"] == pytest.approx(np.trace(lam) / 2)
    assert int(fit.noise_robust_drift.sel(estimator="linear")) == 1
    cov = fit.elastic_cov.sel(noise="additive", estimator="linear").values
    np.testing.assert_allclose(np.sqrt(np.diag(cov)),
                               [float(fit[f"{k}_stderr"].squeeze()) for k in ELASTIC])
    assert np.allclose(cov, cov.T) and np.all(np.linalg.eigvalsh(cov) > 0)


def test_a_bad_measurement_noise_is_refused(noisy_positions):
    observed, _ = noisy_positions
    for bad in (np.eye(3), -np.eye(2), [[np.nan, 0], [0, 1]]):
        with pytest.raises(ValueError, match="measurement_noise must be"):
            fit_normal_form(observed, measurement_noise=bad)


def test_the_resample_fit_matches_the_full_fit_and_skips_the_joins(noisy_positions):
    """fit_constants (the bootstrap's) on the whole record gives the full fit's
    constants; a NaN row between two halves drops one increment (a change far below a
    standard error), whereas joining the halves' ends would add a jump."""
    from oddehd.stochastic.inference import fit_constants

    observed, lam = noisy_positions
    fit = fit_normal_form(observed, noise="additive", estimator="linear", select_model=False,
                          measurement_noise=lam).to_dataset()
    x, dt = observed.values, float(observed.time[1] - observed.time[0])
    strengths = [float(fit.D.squeeze())]
    whole = fit_constants(x, dt, "additive", "linear", strengths, lam)
    np.testing.assert_allclose(whole, [float(fit[k].squeeze()) for k in ELASTIC], rtol=1e-9)
    half = x.shape[0] // 2
    joined = fit_constants(np.insert(x, half, np.nan, axis=0), dt, "additive", "linear",
                           strengths, lam)
    err = np.array([float(fit[f"{k}_stderr"].squeeze()) for k in ELASTIC])
    assert np.all(np.abs(joined - whole) < 0.05 * err)
    # the halves swapped and glued: a jump between the end of one and the start of the other
    glued = fit_constants(np.concatenate([x[half:], x[:half]]), dt, "additive", "linear",
                          strengths, lam)
    swapped = fit_constants(np.concatenate([x[half:], [[np.nan, np.nan]], x[:half]]), dt,
                            "additive", "linear", strengths, lam)
    assert np.all(np.abs(swapped - whole) < 0.05 * err)
    assert np.abs(glued - whole).max() > np.abs(swapped - whole).max()


@pytest.mark.parametrize("ratio", [0.0, 0.25, 0.5],
                         ids=["exact", "measurement noise", "noise-robust instrument"])
def test_the_parametric_refit_of_the_record_is_the_full_fit(ratio):
    """The bootstrap's parametric refit holds the full fit's own (D, Lambda) fixed and
    starts from its coefficients, so that on the record itself it is the full fit's
    drift, to 1e-3 of a standard error: multiplicative noise at 9 frames a beat, as the
    public cell's; with white measurement noise (a ratio of 0.28, as the public raw
    records' 0.07-0.21); and with SFI's noise-robust instrument (0.55).  This needs the
    full fit converged: stopped at SFI's default of 5 iterations it was 0.03-0.06
    standard errors short, and a refit from zero 0.16 away with the instrument.
    Holding the mean of the fitted diffusion instead moved the constants by up to one
    standard error here, and ke by 12 % and the beat frequency by 4 % on the public
    cell's record."""
    from oddehd.stochastic.inference import fit_constants

    q = simulated("multiplicative", seed=31, samples_per_period=9, n_periods=200
                  ).isel(trajectory=0)
    dt = float(q.time[1] - q.time[0])
    lam = None
    if ratio:
        lam = ratio * np.eye(2) * sum(NOISE["multiplicative"].values()) * dt
        q = q + np.random.default_rng(8).multivariate_normal(np.zeros(2), lam, size=q.shape[0])
    fit = fit_normal_form(q, noise="multiplicative", estimator="parametric",
                          select_model=False, measurement_noise=lam)
    held, start = fit.drift_noise_matrices(), fit.drift_start()
    assert held.shape == (2, 2, 2) and np.all(np.isfinite(held))
    assert start.shape == (4,) and np.all(np.isfinite(start))
    assert fit.noise_robust_drift[0] == (ratio > 0.3)
    refit = fit_constants(q.values, dt, "multiplicative", "parametric",
                          fit.noise_strengths(), lam, held, start)
    err = np.sqrt(np.diag(fit.covariance()))
    assert np.all(np.abs(refit - fit.values()) < 1e-3 * err), (refit, fit.values(), err)


def test_a_parametric_refit_is_the_root_wherever_it_starts():
    """SFI's estimator is the root of its quasi-score; its solve judges each step by the
    banded likelihood instead and stops where that rejects it, short of the root.  The
    bootstrap's refit is the root itself: on a block resample with white measurement
    noise (ratio 0.25, as the public raw records'), started from the full fit's drift
    or from one a standard error away in every coefficient, it lands within REFIT_TOL
    standard errors (the Gram's metric) of one root, the root taken to ROOT_TOL from
    either start (twice REFIT_TOL allowed: the distance left is estimated); SFI's own
    solve from those two starts stops short of it by far more."""
    from oddehd.analysis.bands import block_resample
    from oddehd.stochastic.sfi import (N_SUBSTEPS, REFIT_MAX_OUTER, REFIT_TOL, collection,
                                       drift_refit, quasi_score, quasi_score_root,
                                       reusing_programs, sfi_bases)

    q = simulated("multiplicative", seed=31, samples_per_period=9, n_periods=200
                  ).isel(trajectory=0)
    dt = float(q.time[1] - q.time[0])
    lam = 0.25 * np.eye(2) * sum(NOISE["multiplicative"].values()) * dt
    q = q + np.random.default_rng(8).multivariate_normal(np.zeros(2), lam, size=q.shape[0])
    fit = fit_normal_form(q, noise="multiplicative", estimator="parametric",
                          select_model=False, measurement_noise=lam)
    (d, held_lambda), start = fit.drift_noise_matrices(), fit.drift_start()
    frames, n_blocks = block_resample(q.shape[0], 18, np.random.default_rng(2))
    x = np.insert(q.values[frames], np.arange(1, n_blocks) * 18, np.nan, axis=0)
    err = np.sqrt(np.diag(fit.covariance()))
    away = start + np.array([-1.0, 1.0, -1.0, 1.0]) * err  # c = (-ke, ko, -kn, kno)
    basis = sfi_bases()[0]
    root = [reusing_programs(quasi_score_root)(x, dt, basis, s, d, held_lambda)
            for s in (start, away)]
    np.testing.assert_allclose(root[0], root[1], rtol=1e-9)
    assert np.all(np.abs(root[0] - start) > 0.05 * err)  # the resample's own root
    g = reusing_programs(quasi_score)(x, dt, basis, d, held_lambda)(root[0])[0]

    def distance(theta: np.ndarray) -> float:
        """From the root, in standard errors (the Gram's metric)."""
        return float(np.sqrt((theta - root[0]) @ g @ (theta - root[0])))

    refits = [reusing_programs(drift_refit)(x, dt, basis, d, held_lambda, False, s)
              for s in (start, away)]
    assert max(map(distance, refits)) < 2 * REFIT_TOL, list(map(distance, refits))
    sfi_refits = []
    for s in (start, away):
        inf = collection(x, dt)
        inf.infer_force(basis, s, eiv=False, n_substeps=N_SUBSTEPS, D=d, Lambda=held_lambda,
                        max_outer=REFIT_MAX_OUTER)
        sfi_refits.append(np.asarray(inf.force_coefficients))
    assert max(map(distance, sfi_refits)) > 100 * REFIT_TOL


def test_the_parametric_fit_is_a_root_of_sfis_own_score():
    """The full fit's drift, taken from SFI's solve to the root, is where the quasi-score
    (from SFI's exact core, as its solve builds it) vanishes, to 1e-6 of a standard
    error; and its Gram there is the one SFI reports for the fit (its own Gram, at the
    same drift and noise), so the root is of SFI's estimator and not of another."""
    from oddehd.stochastic.sfi import drift_fit, quasi_score, reusing_programs, sfi_bases

    q = simulated("multiplicative", seed=31, samples_per_period=9, n_periods=200
                  ).isel(trajectory=0)
    x, dt = q.values, float(q.time[1] - q.time[0])
    inf = reusing_programs(drift_fit)(x, dt, "parametric", sfi_bases()[0])
    theta = np.asarray(inf.force_coefficients)
    g, f = reusing_programs(quasi_score)(x, dt, sfi_bases()[0], inf.diffusion_average,
                                         inf.Lambda)(theta)
    step = np.linalg.solve(g, f)
    assert step @ g @ step < 1e-12
    np.testing.assert_allclose(g, np.asarray(inf.force_G), rtol=1e-9)


def test_every_fitted_noise_models_numpy_basis_is_sfis():
    """The registry's diffusion fields (the fit's corrections use them) and SFI's basis
    (the fit itself) are one tensor at any point: two writings, held equal."""
    from oddehd.stochastic.noise_models import NOISE_MODEL_REGISTRY
    from oddehd.stochastic.sfi import import_sfi, sfi_bases

    import_sfi()
    x = np.random.default_rng(0).normal(size=(50, 2))
    sfi = sfi_bases()[2]
    fitted = [name for name, model in NOISE_MODEL_REGISTRY.items() if model.fitted]
    assert sorted(fitted) == sorted(sfi) == ["additive", "multiplicative"]
    for name in fitted:
        np.testing.assert_array_equal(np.asarray(sfi[name](x)),
                                      NOISE_MODEL_REGISTRY[name].fields(x))
