"""The odd-bending modulus from a record alone (oddehd.analysis.modulus_from_data and
``oddehd modulus --from-data``): the parts of K against the direct modulus, the
interpolation of the draws, the peak, the units' scalings, the paper's curve against an
independent path, and one seed of the synthetic twin (the coverage study over many seeds
is in the validation tier)."""

import numpy as np
import pytest
import xarray as xr
from helpers.cli import beat, oddehd_cli

from oddehd.data.synthetic import microscopy_record
from oddehd.analysis.models import travelling_wave_basis
from oddehd.analysis.peaks import modulus_extremum
from oddehd.filament.elasticity import (elastic_parts_on_circles, modulus_on_circles,
                                        odd_elastic_modulus)
from oddehd.filament.hydrodynamics import Filament
from oddehd.stochastic.normal_form import NormalForm

pytestmark = pytest.mark.xdist_group("test_modulus_from_data")

WAVE = {"n_links": 24, "waveform": {"wavenumber_over_2pi": 1.0, "amplitude": 0.1,
                                    "mean": 0.02, "n_frames": 32}}


def test_the_parts_combine_into_the_modulus_of_any_normal_form():
    """K on a circle = (ke + kn r^2) E + (ko + kno r^2) O + kd D, for constants that
    are not the ones the parts were computed for (K_hat depends on q through r only)."""
    basis = travelling_wave_basis(WAVE)
    filament = Filament(24, 1.3, 0.6)
    radii = [0.4, 1.1]
    parts, excluded = elastic_parts_on_circles(filament, basis, radii, 12)
    assert not excluded.any()
    for nf in (NormalForm(-2.0, 3.0, 1.5, 0.7, 0.4), NormalForm(-0.3, -1.0, 4.0, 2.0, 0.0)):
        direct = modulus_on_circles(filament, basis, nf, radii, 12, [0.0]).K.values
        for i, r in enumerate(radii):
            k = ((nf.ke + nf.kn * r * r) * parts[i, 0] + (nf.ko + nf.kno * r * r) * parts[i, 1]
                 + nf.kd * parts[i, 2])
            assert np.abs(k - direct[i]).max() <= 1e-12 * np.abs(direct[i]).max()


def test_the_draws_interpolate_the_parts_in_r_accurately():
    """The covariance band's draws read the parts off a cubic spline on 9 radii: at
    radii between the nodes it agrees with a direct computation to 1e-5 of the scale
    (1.3e-6 measured), far below the band's width (a few per cent)."""
    from scipy.interpolate import CubicSpline

    basis = travelling_wave_basis(WAVE)
    filament = Filament(24, 1.0, 0.6)
    nu_hat = 2 * np.pi * np.linspace(-4, 4, 81)
    grid = np.linspace(0.8, 1.2, 9)

    def moduli(radii):
        parts = elastic_parts_on_circles(filament, basis, list(radii), 16)[0]
        return np.stack([odd_elastic_modulus(p[1], basis.s.values, nu_hat, 1 / 24)
                         for p in parts])

    between = grid[:-1] + 0.37 * np.diff(grid)
    spline = CubicSpline(grid, moduli(grid), axis=0)(between)
    direct = moduli(between)
    assert np.abs(spline - direct).max() < 1e-5 * np.abs(direct).max()


def test_the_peak_is_refined_between_grid_points():
    nu_hat = 2 * np.pi * np.linspace(-4, 4, 321)
    k = nu_hat / (2 * np.pi)
    for centre in (0.7234, 1.3111):
        peak = 5 * np.exp(-(k - centre) ** 2 / 0.5) * np.sign(k)
        height, position = modulus_extremum(nu_hat, peak)
        assert position[0] == pytest.approx(centre, abs=1e-4)  # the grid's step is 0.025
        assert height[0] == pytest.approx(5.0, rel=1e-6)


def test_the_peak_is_the_extremum_whichever_way_the_wave_runs():
    """A wave travelling the other way turns Im over: its maximum over nu_hat > 0 would be
    a small positive lobe (8.8 at 3.35 here), its extremum is the peak (-1.43e4 at 0.93),
    signed; with a sign given, the extremum of that sign (a resample's same peak)."""
    nu_hat = 2 * np.pi * np.linspace(-4, 4, 321)
    k = nu_hat / (2 * np.pi)
    im = -1.43e4 * np.exp(-(k - 0.93) ** 2 / 0.1) + 8.8 * np.exp(-(k - 3.35) ** 2 / 0.01)
    height, position = modulus_extremum(nu_hat, im * np.sign(k))
    assert height[0] == pytest.approx(-1.43e4, rel=1e-3)
    assert position[0] == pytest.approx(0.93, abs=1e-3)
    height, position = modulus_extremum(nu_hat, im * np.sign(k), sign=1)
    assert height[0] == pytest.approx(8.8, rel=1e-2)
    assert position[0] == pytest.approx(3.35, abs=1e-2)
    assert np.all(np.isnan(modulus_extremum(nu_hat, np.full(321, np.nan))))


@pytest.fixture(scope="module")
def record_file(tmp_path_factory):
    """A short synthetic record (90 fps, 2 s, 0.1 um of tracking noise) as NetCDF in um,
    and the same in metres."""
    folder = tmp_path_factory.mktemp("records")
    rec = microscopy_record(frame_rate=90.0, n_frames=180, tracking_noise_um=0.1, seed=4)
    data = rec.drop_vars("q_true")
    data.to_netcdf(folder / "um.nc")
    metres = data.copy()
    for k in ("x", "y"):
        metres[k] = data[k] * 1e-6
        metres[k].attrs["units"] = "m"
    metres.to_netcdf(folder / "m.nc")
    return rec, folder


FAST = ["--n-links", 20, "--n-phase", 8, "--n-nu-hat", 81, "--n-bootstrap", 2,
        "--estimator", "linear", "--noise", "additive", "--quiet"]


@pytest.fixture(scope="module")
def from_data(record_file):
    """``oddehd modulus --from-data`` on the record in um, in m, and at twice the
    viscosity."""
    _, folder = record_file
    out = {}
    for name, source, mu in (("um", "um.nc", 1e-3), ("m", "m.nc", 1e-3),
                             ("viscous", "um.nc", 2e-3)):
        target = folder / f"out_{name}.nc"
        plot = ["--plot", folder / "um.png", "--bending-rigidity", 1000, 1e4] * (name == "um")
        run = oddehd_cli("modulus", folder / source, "--from-data", "--viscosity", mu,
                         "-o", target, *FAST, *plot)
        assert run.returncode == 0, run.stderr
        out[name] = xr.load_dataset(target)
    return out


def test_the_command_writes_the_data_contract(from_data):
    ds = from_data["um"]
    for name in ("modulus_real", "modulus_imag"):
        assert ds[name].attrs["units"] == "pN um2"
        for end in ("low", "high"):
            assert ds[f"{name}_{end}"].attrs["units"] == "pN um2"
        assert np.all(ds[f"{name}_low"] <= ds[name] + 1e-9 * abs(ds[name]).max())
        assert np.all(ds[name] <= ds[f"{name}_high"] + 1e-9 * abs(ds[name]).max())
    for name in ("odd_peak_height", "odd_peak_position"):
        assert float(ds[f"{name}_low"]) <= float(ds[name]) <= float(ds[f"{name}_high"])
    for key in ("viscosity_pa_s", "flagellum_length_um", "flagellum_radius_um",
                "xi_perp_n_s_per_m2", "xi_par_n_s_per_m2", "kd_per_s", "noise", "estimator",
                "ke_per_s", "ke_stderr_per_s", "kno_stderr_per_s", "tracking_noise_um",
                "n_bootstrap", "dominant_uncertainty"):
        assert key in ds.attrs, key
    assert ds.attrs["tracking_noise_um"] == pytest.approx(0.1, rel=0.05)
    assert ds.attrs["flagellum_length_um"] == pytest.approx(46.0, rel=5e-3)
    assert ds.attrs["kd_per_s"] == pytest.approx(0.1 * abs(ds.attrs["ko_per_s"]))
    assert ds.elastic_cov.shape == (4, 4)
    for end in ("", "_low", "_high"):  # the peak per joint: over (N - 1), a rigidity
        assert float(ds[f"odd_peak_height_per_joint{end}"]) == pytest.approx(
            float(ds[f"odd_peak_height{end}"]) / (ds.attrs["n_links"] - 1), rel=1e-12)
    assert (ds.attrs["bending_rigidity_low_pn_um2"], ds.attrs["bending_rigidity_high_pn_um2"]) == (
        1000.0, 1e4)


def test_the_modulus_of_a_beat_grows_as_the_number_of_links():
    """The exact modulus of one beat (a synthetic record's constants and shape) on 20,
    40 and 80 links: doubling the links doubles the odd peak (to 0.3 %), and the peak
    per joint, against which a bending rigidity is set (passive_bending_modulus: a
    passive filament reads (n_links - 1) B), converges at first order.  A property of
    the modulus's definition for joint torques (docs/errata.md), not of the record."""
    from oddehd.analysis.config import nu_hat_grid
    from oddehd.analysis.modulus_from_data import true_modulus
    from oddehd.filament.elasticity import passive_bending_modulus

    record = microscopy_record(frame_rate=90.0, n_frames=20, seed=0)
    nu_hat = nu_hat_grid(4.0, 161)
    links = (20, 40, 80)
    peaks = np.array([float(modulus_extremum(nu_hat, true_modulus(
        record, n_links=n, viscosity_pa_s=7e-4, flagellum_radius_um=0.25, nu_hat=nu_hat,
        n_phase=16).imag)[0][0]) for n in links])
    np.testing.assert_allclose(peaks[1:] / peaks[:-1], 2.0, rtol=3e-3)
    per_joint = peaks / [passive_bending_modulus(1.0, n) for n in links]
    changes = np.abs(np.diff(per_joint)) / per_joint[1:]
    assert changes[1] < 0.02 and changes[0] / changes[1] > 1.7


def test_the_command_draws_fig15(record_file, from_data):
    """--plot draws Fig. 15's three panels (the ratio with --bending-rigidity)."""
    import matplotlib.image

    _, folder = record_file
    image = matplotlib.image.imread(folder / "um.png")
    assert image.shape[1] > 3 * image.shape[0]  # three panels side by side (two: 2.6)


@pytest.mark.parametrize("rigidity", [(1e3, 1e4), (1e4, 1e3)])
def test_fig15c_calls_the_high_rigidity_the_stiff_end(from_data, rigidity):
    """Panel (c) labels the larger rigidity "stiff end" whichever order it is given in
    (a library call is not checked as the command and the config are), and draws the
    peak over the modulus a passive filament of each rigidity has on as many links."""
    from oddehd.figures.from_data import plot_fig15

    ds = from_data["um"]
    fig = plot_fig15(ds, bending_rigidity_pn_um2=rigidity)
    labels = [t.get_text() for t in fig.axes[2].get_xticklabels()]
    assert labels[0].startswith("B = 10,000 pN") and labels[0].endswith("(stiff end)")
    assert labels[1].startswith("B = 1,000 pN") and labels[1].endswith("(soft end)")
    # The peak against what each rigidity reads as a modulus on these links: (N - 1) B.
    ratios = [float(bar.lines[0].get_ydata()[0]) for bar in fig.axes[2].containers]
    passive = ds.attrs["n_links"] - 1
    assert ds.attrs["passive_modulus_per_rigidity"] == passive
    np.testing.assert_allclose(ratios, abs(float(ds.odd_peak_height)) / passive
                               / np.array([1e4, 1e3]), rtol=1e-12)


def test_double_the_viscosity_doubles_the_modulus_and_its_bands(from_data):
    a, b = from_data["um"], from_data["viscous"]
    for name in ("modulus_imag", "modulus_real_low", "modulus_imag_high", "odd_peak_height",
                 "odd_peak_height_low", "modulus_imag_paper"):
        np.testing.assert_allclose(b[name], 2 * a[name], rtol=1e-10, atol=0)
    np.testing.assert_array_equal(b.odd_peak_position, a.odd_peak_position)


def test_a_record_in_metres_gives_the_same_pn_um2(from_data):
    a, b = from_data["um"], from_data["m"]
    assert b.attrs["flagellum_length_um"] == pytest.approx(a.attrs["flagellum_length_um"],
                                                           rel=1e-12)
    for name in ("modulus_imag", "modulus_real", "modulus_imag_low", "odd_peak_height"):
        np.testing.assert_allclose(b[name], a[name], rtol=1e-6,
                                   atol=1e-9 * float(abs(a[name]).max()))


def test_the_paper_curve_is_fig8s_modulus_in_the_same_units(record_file, from_data):
    """modulus_*_paper against the paper's computation in its own units
    (:func:`oddehd.analysis.records.modulus_from_file`: ke = -1, ko = kn = 1, kno = 0, Sp = 1),
    times the time unit (the data's beat frequency) and xi_perp L^4."""
    from oddehd.analysis.records import modulus_from_file

    _, folder = record_file
    ds = from_data["um"]
    a = ds.attrs
    paper = modulus_from_file(folder / "um.nc", n_links=20, sperm_number=1.0,
                              drag_ratio=a["xi_par_n_s_per_m2"] / a["xi_perp_n_s_per_m2"],
                              kd=a["kd"], n_phase=8, n_nu_hat=81)
    scale = a["modulus_unit_pn_um2"] * a["data_beat_angular_frequency_per_s"]
    np.testing.assert_allclose(ds.modulus_imag_paper, scale * paper.modulus_imag.isel(r=0),
                               rtol=1e-9, atol=1e-9 * float(abs(ds.modulus_imag_paper).max()))
    np.testing.assert_allclose(ds.modulus_real_paper, scale * paper.modulus_real.isel(r=0),
                               rtol=1e-9, atol=1e-9 * float(abs(ds.modulus_real_paper).max()))


@pytest.mark.parametrize("args, message", [
    ([], "--from-data needs --viscosity"),
    (["--viscosity", "1e-3", "--bending-rigidity", "5", "1"], "0 < LOW < HIGH"),
    (["--viscosity", "-1"], "--viscosity must be positive"),
    (["--viscosity", "1e-3", "--n-bootstrap", "-2"], "--n-bootstrap must be >= 0"),
    (["--viscosity", "1e-3", "--flagellum-radius", "0"], "--flagellum-radius must be positive"),
])
def test_bad_arguments_of_from_data_are_refused_before_any_work(record_file, tmp_path, args,
                                                                 message):
    _, folder = record_file
    run = oddehd_cli("modulus", folder / "um.nc", "--from-data", *args, "-o",
                     tmp_path / "out.nc")
    assert run.returncode == 2 and message in run.stderr, run.stderr
    assert not (tmp_path / "out.nc").exists()


def test_physical_options_without_from_data_are_refused(record_file, tmp_path):
    _, folder = record_file
    run = oddehd_cli("modulus", folder / "um.nc", "--viscosity", "1e-3", "-o",
                     tmp_path / "out.nc")
    assert run.returncode == 2 and "--viscosity only apply with --from-data" in run.stderr


def test_a_tangent_angle_record_needs_its_length(tmp_path):
    source = beat(tmp_path / "angles.nc", n_frames=120)
    run = oddehd_cli("modulus", source, "--from-data", "--viscosity", "1e-3", "-o",
                     tmp_path / "out.nc", *FAST)
    assert run.returncode == 2 and "--flagellum-length" in run.stderr, run.stderr
    assert not (tmp_path / "out.nc").exists()


def test_a_tangent_angle_record_with_its_length_gives_the_modulus(tmp_path):
    """With --flagellum-length the record's length is known: the modulus is computed, no
    tracking noise is read off (there are no points), and the length is recorded."""
    source = beat(tmp_path / "angles.nc", n_frames=120)
    out = tmp_path / "out.nc"
    run = oddehd_cli("modulus", source, "--from-data", "--viscosity", "1e-3",
                     "--flagellum-length", "50", "-o", out, "--n-links", 20, "--n-phase", 8,
                     "--n-nu-hat", 81, "--n-bootstrap", 0, "--estimator", "linear", "--noise",
                     "additive", "--quiet")
    assert run.returncode == 0, run.stderr
    ds = xr.load_dataset(out)
    assert ds.attrs["flagellum_length_um"] == 50.0 and np.isnan(ds.attrs["tracking_noise_um"])
    assert ds.attrs["n_bootstrap"] == 0 and "bootstrap" not in ds.attrs["band_sources"]
    assert float(ds.odd_peak_height) > 0


def test_a_record_too_short_for_the_bootstrap_says_so_and_leaves_its_band_out(tmp_path):
    """1.9 beats (16 frames at 90 fps) hold no four blocks of 2 beats: one warning line,
    the covariance and smoothing bands only (a resample of one block hardly varies)."""
    rec = microscopy_record(frame_rate=90.0, n_frames=16, tracking_noise_um=0.1, seed=2)
    rec.drop_vars("q_true").to_netcdf(tmp_path / "short.nc")
    run = oddehd_cli("modulus", tmp_path / "short.nc", "--from-data", "--viscosity", "1e-3",
                     "-o", tmp_path / "out.nc", "--n-links", 20, "--n-phase", 8, "--estimator",
                     "linear", "--noise", "additive", "--quiet")
    assert run.returncode == 0, run.stderr
    assert "oddehd: warning: the record (16 frames) holds fewer than 4 blocks" in run.stderr
    ds = xr.load_dataset(tmp_path / "out.nc")
    assert ds.attrs["n_bootstrap"] == 0 and ds.attrs["band_sources"] == "covariance smoothing"


def test_a_record_in_frames_not_seconds_is_refused(record_file, tmp_path):
    rec, _ = record_file
    frames = rec.drop_vars("q_true").assign_coords(time=np.arange(rec.sizes["time"]) * 1.0)
    frames.time.attrs["units"] = "1"
    frames.to_netcdf(tmp_path / "frames.nc")
    run = oddehd_cli("modulus", tmp_path / "frames.nc", "--from-data", "--viscosity", "1e-3",
                     "-o", tmp_path / "out.nc", *FAST)
    assert run.returncode == 2 and "not in seconds" in run.stderr, run.stderr


def _study():
    """docs/studies/odd_modulus_coverage.py (the study is documentation; its trial is the
    test's)."""
    import importlib.util

    from helpers.workflow import ROOT

    spec = importlib.util.spec_from_file_location(
        "odd_modulus_coverage", ROOT / "docs" / "studies" / "odd_modulus_coverage.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _covered(ds, truth):
    """(band covers the exact Im at its peak, height ratio, position interval covers)."""
    height, position = (float(v[0]) for v in modulus_extremum(ds.nu_hat.values, truth.imag))
    i = int(np.argmin(np.abs(ds.nu_hat.values - 2 * np.pi * position)))
    band = float(ds.modulus_imag_low[i]) <= truth.imag[i] <= float(ds.modulus_imag_high[i])
    where = float(ds.odd_peak_position_low) <= position <= float(ds.odd_peak_position_high)
    return band, float(ds.odd_peak_height) / height, where


def test_one_seed_of_the_synthetic_twin_recovers_the_true_modulus(tmp_path):
    """The quick tier's seed of the coverage study ('fine': 680 fps, 6500 frames, about
    100 beats of 64 frames, 0.1 um of tracking noise): the 95 % band covers the exact
    Im kappa at its peak, the position interval the exact position, and the peak
    height is within 5 % of the exact one."""
    ds, truth, noise_um = _study().trial("fine", 0, tmp_path)
    band, ratio, where = _covered(ds, truth)
    assert band and where
    assert ratio == pytest.approx(1.0, abs=0.05)
    assert noise_um == pytest.approx(0.1, rel=0.02)


@pytest.mark.validation
def test_the_bands_cover_the_true_modulus_over_twenty_seeds(tmp_path):
    """Issue 24's goal at fine sampling: over 20 seeds the band covers the exact Im at
    its peak in >= 85 % of them and the peak height's bias is within 5 %
    (docs/odd_modulus_from_data.md has the table)."""
    study = _study()
    rows = [_covered(*study.trial("fine", seed, tmp_path)[:2]) for seed in range(20)]
    band, ratio, where = (np.array(column) for column in zip(*rows))
    assert band.mean() >= 0.85, band
    assert abs(ratio.mean() - 1) < 0.05, ratio
    assert where.mean() >= 0.85, where


def test_one_seed_of_the_public_records_twin_recovers_the_true_modulus(tmp_path):
    """The quick tier's seed of the 'twin' study: the public raw laboratory record's twin
    (100 points on 46 um, 90 fps, 272 frames, its tracking error, outliers, uneven
    spacing; swimming, turning, rolling, the roll angle measured with 15 degrees of
    error) through the command's pipeline: the 95 % band covers the exact Im kappa at
    its peak, the height within 10 % (one seed's scatter is 4 %), the length within 1 %."""
    ds, truth, noise_um = _study().trial("twin", 1, tmp_path)
    band, ratio, where = _covered(ds, truth)
    assert band and where
    assert ratio == pytest.approx(1.0, abs=0.1)
    assert ds.attrs["frame"] == "lab" and ds.attrs["frame_roll_source"] == "head_roll_angle"
    assert ds.attrs["flagellum_length_um"] == pytest.approx(46.0, rel=0.01)
    assert 0.1 < noise_um < 0.2


@pytest.mark.validation
def test_the_bands_cover_the_truth_at_the_public_records_conditions(tmp_path):
    """Issue 32's goal: over 20 seeds of the public raw laboratory record's twin the band
    covers the exact Im at its peak in >= 85 % of them and the peak height's bias is
    below 5 % (docs/odd_modulus_from_data.md has the table)."""
    study = _study()
    rows = [_covered(*study.trial("twin", seed, tmp_path)[:2]) for seed in range(20)]
    band, ratio, where = (np.array(column) for column in zip(*rows))
    assert band.mean() >= 0.85, band
    assert abs(ratio.mean() - 1) < 0.05, ratio


@pytest.mark.validation
def test_the_authors_smoothing_reads_the_cells_twin_high(tmp_path):
    """docs/raw_records.md, section 4: the twin of the raw head-fixed record with that
    record's own beat.  The pipeline reads its odd peak within 12 % of the truth (4
    seeds; +7 % over 10), the authors' smoothing (csaps) of the same records more than
    15 % above the pipeline (+26 % over 10): the size of the gap between the public
    cell's raw and smoothed records (+31 % head-fixed, +22 % laboratory)."""
    study = _study()
    ours, theirs = ([_covered(*study.trial(condition, seed, tmp_path)[:2])[1]
                     for seed in range(4)] for condition in ("cell", "cell_csaps"))
    assert abs(np.mean(ours) - 1) < 0.12, ours
    assert np.mean(theirs) / np.mean(ours) > 1.15, (ours, theirs)


@pytest.mark.validation
def test_the_noise_fit_of_a_record_at_the_datas_point_density(tmp_path):
    """Issue 32's synthetic microscopy at the public record's point density (100 points
    on 46 um; 625 fps, 10 s, 0.1 um of white tracking noise, additive D = 1.5 s^-1):
    ``oddehd noise`` recommends an estimator whose ke, ko and D are within max(3
    standard errors, 10 %) of the truth (D in the pipeline's scale, where the data's
    mean orbit is the unit circle).  Before the points were denoised it recommended the
    linear estimator at a measurement-noise ratio of 10.4, and its ke was -1674."""
    rec = microscopy_record(frame_rate=625.0, n_frames=6250, n_points=100,
                            tracking_noise_um=0.1, noise="additive", seed=0)
    rec.drop_vars("q_true").to_netcdf(tmp_path / "fine.nc")
    run = oddehd_cli("noise", tmp_path / "fine.nc", "--noise", "additive",
                     "--no-model-selection", "-o", tmp_path / "fit.nc")
    assert run.returncode == 0, run.stderr
    ds = xr.load_dataset(tmp_path / "fit.nc")
    best = ds.attrs["recommended_estimator"]
    assert ds.attrs["measurement_noise_ratio"] < 3.0
    scale = float(np.mean(np.hypot(rec.q_true[:, 0], rec.q_true[:, 1])))
    truth = {"ke": -30.0, "ko": 80.0, "D": 1.5 / scale**2}
    for name, value in truth.items():
        fitted = float(ds[name].sel(estimator=best).squeeze())
        stderr = float(ds[f"{name}_stderr"].sel(estimator=best).squeeze())
        assert abs(fitted - value) <= max(3 * stderr, 0.1 * abs(value)), (name, fitted, stderr)
