"""The Snakemake workflow, run in a temporary copy: outputs, data, rebuilds, bad config."""

import json
import re
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
import yaml

from helpers.workflow import HUMAN_SPERM_DATA, ROOT, SMALL, copy_workflow, edit_config, snakemake
from helpers.workflow import NO_PLOTS, PLOT_RULES, clone_built

pytestmark = pytest.mark.workflow

FIGURES = ["fig5_limit_cycle", "fig6_sinusoidal", "fig7_chlamydomonas", "fig8_human_sperm_model",
           "fig9_noise", "fig10_noise_moments", "fig3_elastic_matrix", "fig11_swimming_formula",
           "fig12_convergence", "fig8_human_sperm_data", "fig2_human_sperm_pca",
           "fig13_noise_from_data", "fig14_hydrodynamics", "fig15_odd_modulus_from_data",
           "fig16_one_cell", "fig17_swimming_3d"]


def open_result(workdir, name):
    with xr.open_dataset(workdir / "results" / name) as ds:
        return ds.load()


def check_figures(workdir, stems):
    for stem in stems:
        png = (workdir / "figures" / f"{stem}.png").read_bytes()
        pdf = (workdir / "figures" / f"{stem}.pdf").read_bytes()
        assert png.startswith(b"\x89PNG") and len(png) > 5_000
        assert pdf.startswith(b"%PDF")


def test_all_figures_built(built_workflow):
    """The default config builds every figure, those of the shipped data included."""
    check_figures(built_workflow, FIGURES)


def test_outputs_get_the_mode_of_the_umask(built_workflow):
    """Not the private 0600 of a temporary file: collaborators can read the results."""
    import os
    import stat

    mask = os.umask(0)
    os.umask(mask)
    files = [p for folder in ("results", "figures") for p in (built_workflow / folder).rglob("*")
             if p.is_file()]
    assert len(files) > 40
    modes = {stat.S_IMODE(p.stat().st_mode) for p in files}
    assert modes == {0o666 & ~mask}, {oct(m) for m in modes}


def test_modulus_contract_and_provenance(built_workflow):
    ds = open_result(built_workflow, "sinusoidal/modulus.nc")
    for name in ("modulus_real", "modulus_imag"):
        assert ds[name].dims == ("r", "nu_hat")
        assert ds[name].dtype == np.float64
    np.testing.assert_allclose(ds.r, [0.0, 1.0, 1.5])
    assert ds.nu_hat.max() == pytest.approx(2 * np.pi * 4.0)
    for name in list(ds.data_vars) + list(ds.coords):
        assert "long_name" in ds[name].attrs, name
    for name in ds.data_vars:
        assert "units" in ds[name].attrs, name
    params = json.loads(ds.attrs["parameters"])
    assert params["filament_settings"] == {
        "n_links": 80, "sperm_number": 3.0, "drag_ratio": 0.5,
        "resistance": {"model": "rft", "head_radius": 0.0, "filament_radius": 0.01,
                       "points_per_link": 5, "head_points": 200}}
    assert params["modulus"]["n_phase"] == 64
    assert re.fullmatch(r"[0-9a-f]{64}", ds.attrs["parameters_sha256"])
    assert ds.attrs["Conventions"].startswith("CF-1.")
    assert ds.attrs["version_numpy"] == np.__version__
    assert "git_commit" in ds.attrs
    basis = open_result(built_workflow, "sinusoidal/shape_basis.nc")
    w = basis.W.values
    np.testing.assert_allclose(w.T @ w, np.eye(79), atol=1e-10)


def test_fig6_matches_the_papers_description(built_workflow):
    """Paper Sec. V.B: Re ~ 0 on the limit cycle, Re < 0 at the wavenumber for r = 0,
    enhanced (positive) there for r = 1.5; Im odd with its peak near the wavenumber."""
    ds = open_result(built_workflow, "sinusoidal/modulus.nc")
    nu = 3 * np.pi
    re_, im_ = ds.modulus_real, ds.modulus_imag
    at_nu = dict(nu_hat=[-nu, nu], method="nearest")
    scale = float(np.abs(im_.sel(r=1.0)).max())
    assert float(np.abs(re_.sel(r=1.0)).max()) < 1e-8 * scale
    assert (re_.sel(r=0.0).sel(**at_nu) < -0.5).all()
    assert (re_.sel(r=1.5).sel(**at_nu) > 1.0).all()
    for r in ds.r.values:
        np.testing.assert_allclose(re_.sel(r=r), re_.sel(r=r)[::-1], atol=1e-9 * scale)
        np.testing.assert_allclose(im_.sel(r=r), -im_.sel(r=r)[::-1], atol=1e-9 * scale)
    peak = float(abs(ds.nu_hat[im_.sel(r=1.0).argmax("nu_hat")])) / (2 * np.pi)
    assert 1.0 < peak < 2.0
    # Non-reciprocal interactions strengthen with r (paper: 'also strengthened').
    assert float(im_.sel(r=1.5).max()) > float(im_.sel(r=1.0).max()) > float(im_.sel(r=0.0).max())


def test_swimming_and_trajectory_data(built_workflow):
    sw = open_result(built_workflow, "sinusoidal/swimming.nc")
    assert float(sw.x[0]) == 0.0 and float(sw.y[0]) == 0.0
    assert sw.sizes["snapshot_time"] == 16 and sw.sizes["node"] == 81
    dx, dy = float(sw.x[-1] - sw.x[0]), float(sw.y[-1] - sw.y[0])
    assert dx < 0 and abs(dy) < 1e-9 * abs(dx)  # oriented to swim along -x
    assert sw.time[-1] == pytest.approx(2 * np.pi)  # one beat, omega = ko + kno r^2 = 1
    traj = open_result(built_workflow, "normal_form/trajectory.nc")
    q = traj.q
    assert np.hypot(*q.isel(time=0).values) == pytest.approx(0.05)
    assert np.hypot(*q.isel(time=-1).values) == pytest.approx(1.0, abs=1e-6)


def test_second_run_does_nothing(built_workflow):
    out = snakemake(built_workflow, "--dry-run")
    assert "Nothing to be done" in out.stdout + out.stderr


def planned_jobs(workdir, *args):
    """Rule -> number of jobs Snakemake would run, from the job stats of a dry run."""
    out = snakemake(workdir, "--dry-run", *args)
    text = out.stdout + out.stderr
    block = text.split("Job stats:")[1].split("\n\n")[0]
    jobs = {m.group(1): int(m.group(2)) for m in re.finditer(r"^(\w+)\s+(\d+)\s*$", block, re.M)}
    jobs.pop("total", None)
    return jobs


def planned_rules(workdir, *args):
    return set(planned_jobs(workdir, *args))


def test_changing_sperm_number_reruns_only_the_sinusoid(built_workflow, tmp_path):
    workdir = clone_built(built_workflow, tmp_path)
    edit_config(workdir, lambda c: c["sinusoidal"].update(sperm_number=2.5))
    assert planned_jobs(workdir) == {"modulus": 1, "swimming": 1, "plot_model_figure": 1,
                                     "elastic_matrix": 1, "convergence": 1,
                                     "swimming_formula": 1, "plot_verification": 1,
                                     "hydrodynamics_moduli": 1, "plot_fig14": 1,
                                     "reproduce_all": 1}
    edit_config(workdir, lambda c: c["sinusoidal"].update(sperm_number=3.0))
    edit_config(workdir, lambda c: c["chlamydomonas"].update(sperm_number=1.2))
    assert planned_jobs(workdir) == {"modulus": 1, "swimming": 1, "plot_model_figure": 1,
                                     "convergence": 1, "plot_verification": 1,
                                     "reproduce_all": 1}
    edit_config(workdir, lambda c: c["chlamydomonas"].update(sperm_number=1.0))
    edit_config(workdir, lambda c: c["plotting"].update(dpi=100))  # the built copy has 72
    assert planned_jobs(workdir) == PLOTS


#: Every plotting job of the default workflow (and the target rule).
PLOTS = {"plot_fig2": 1, "plot_fig5": 1, "plot_model_figure": 4, "plot_noise": 1,
         "plot_verification": 1, "plot_sweep": 1, "plot_fig13": 1, "plot_fig14": 1,
         "plot_fig15": 1, "plot_fig16": 1, "plot_fig17": 1, "reproduce_all": 1}


def edit_module(workdir, module, text):
    """Append ``text`` to the copy's src/oddehd/<module>.py (``module`` a path such as
    ``filament/hydrodynamics``)."""
    path = workdir / "src" / "oddehd" / f"{module}.py"
    path.write_text(path.read_text() + text)


def restore_module(workdir, module):
    name = f"src/oddehd/{module}.py"
    shutil.copy(ROOT / name, workdir / name)


#: Jobs that use the filament's hydrodynamics (a Filament), not only its geometry.
HYDRODYNAMIC_RULES = {"modulus", "swimming", "convergence", "elastic_matrix", "swimming_formula",
                      "hydrodynamics_moduli", "sweep_block", "sweep_combine", "plot_model_figure",
                      "plot_verification", "plot_fig14", "plot_sweep", "modulus_from_data",
                      "plot_fig15", "sample_modulus", "sample_modulus_of_fig15", "one_cell",
                      "plot_fig16", "swimming_3d", "plot_fig17", "reproduce_all"}


def test_a_library_change_reruns_exactly_the_jobs_that_run_it(built_workflow, tmp_path):
    """Each rule depends on the digests of the oddehd modules its script imports
    (directly or through each other, with their packages' __init__): editing one reruns
    exactly its dependents."""
    workdir = clone_built(built_workflow, tmp_path, package=True)
    # The copy of the package is the same code: nothing to do.
    assert "Nothing to be done" in snakemake(workdir, "--dry-run").stdout
    # Comments and docstrings do not count.
    path = workdir / "src" / "oddehd" / "filament" / "hydrodynamics.py"
    path.write_text(path.read_text().replace('"""The planar', '"""(edited) The planar', 1)
                    .replace("    def shape_mobility(", "    # a comment\n    def shape_mobility("))
    assert "(edited)" in path.read_text()
    assert "Nothing to be done" in snakemake(workdir, "--dry-run").stdout
    everything = planned_jobs(workdir, "--forceall")
    edit_module(workdir, "stochastic/noise", "\n_CHANGED = 1\n")
    # The noise simulations, and the fits to the data (Figs 13, 15), which use the
    # closed forms.
    assert planned_jobs(workdir) == {"noise_statistics": 2, "plot_noise": 1, "noise_fit": 1,
                                     "plot_fig13": 1, "modulus_from_data": 1,
                                     "plot_fig15": 1, "sample_modulus": 3,
                                     "sample_modulus_of_fig15": 1, "one_cell": 1,
                                     "plot_fig16": 1, "reproduce_all": 1}
    restore_module(workdir, "stochastic/noise")
    edit_module(workdir, "figures/axes", "\n_CHANGED = 1\n")
    assert planned_jobs(workdir) == PLOTS
    restore_module(workdir, "figures/axes")
    edit_module(workdir, "figures/noise", "\n_CHANGED = 1\n")  # a topic: its plots only
    assert planned_jobs(workdir) == {"plot_fig5": 1, "plot_noise": 1, "plot_fig13": 1,
                                     "reproduce_all": 1}
    restore_module(workdir, "figures/noise")
    # The RFT code (and the Filament): the jobs that solve the filament's hydrodynamics,
    # not the waveforms and bases (they need its geometry only), nor the normal-form
    # trajectory, the noise or its fit.
    expected = {rule: n for rule, n in everything.items() if rule in HYDRODYNAMIC_RULES}
    # Four model moduli; the sweeps' 18 + 1 points in one block each (points_per_job 50);
    # three records of the samples sheet (the fourth is Fig. 15's, not computed twice).
    assert expected["modulus"] == 4 and expected["sweep_block"] == 2
    assert expected["sample_modulus"] == 3 and expected["sample_modulus_of_fig15"] == 1
    for module in ("filament/resistance", "filament/hydrodynamics"):
        edit_module(workdir, module, "\n_CHANGED = 1\n")
        assert planned_jobs(workdir) == expected, module
        restore_module(workdir, module)
    edit_module(workdir, "filament/kinematics", "\n_CHANGED = 1\n")
    # The geometry: everything built on the filament, the waveforms and bases included.
    not_filament = {"limit_cycle_trajectory", "plot_fig5", "noise_statistics", "plot_noise"}
    assert planned_jobs(workdir) == {rule: n for rule, n in everything.items()
                                     if rule not in not_filament}


def test_fig17_swimming_3d_of_the_public_cell(built_workflow):
    """The public cell's 3-D swim (docs/swimming_3d.md): the measured net progress, path
    speed and roll of its laboratory record as measured upstream (21.6-21.7 um/s,
    34.8-35.9 um/s, -7.0 to -7.1 Hz), each band holding its value; every model predicts
    the roll's sign and, within 10 %, its rate (the beat turns the cell); the head slows
    the cell's wobble (path speed) under both hydrodynamic models."""
    ds = open_result(built_workflow, "human_sperm/data/swimming_3d.nc")
    assert 21.0 < float(ds.measured_net_progress) < 22.5
    assert 34.0 < float(ds.measured_path_speed) < 37.0
    assert -7.2 < float(ds.measured_roll_rate) < -6.9
    for name in ("net_progress", "path_speed", "roll_rate"):
        low, high = sorted(float(ds[f"measured_{name}_{e}"]) for e in ("low", "high"))
        assert low < float(ds[f"measured_{name}"]) < high
        assert ds[name].attrs["units"] == ds[f"measured_{name}"].attrs["units"]
    roll = ds.roll_rate.sel(head_scale=1.0)
    assert np.all(np.abs(roll / float(ds.measured_roll_rate) - 1) < 0.1)
    speed = ds.path_speed.sel(head_scale=1.0)
    assert float(speed.sel(model="rft_head")) < float(speed.sel(model="rft"))
    assert ds.predicted_position.dims == ("model", "time", "space")
    assert ds.predicted_position.attrs["units"] == "um"


def test_fig16_one_cell_four_records(built_workflow):
    """Issue 32's goal on the public cell: for the raw head-fixed and both laboratory
    records the beat frequency is within 1 % of the upstream 10.26 Hz and the length
    within 3 % of the smoothed record's; each record's band holds the reference's peak
    (the raw records' peaks lie a few % below the reference's band: docs/raw_records.md);
    the laboratory records were found to be so and brought into the cell's frame."""
    ds = open_result(built_workflow, "samples/one_cell.nc")
    assert list(ds.sample.values) == ["smoothed_head_fixed", "raw_head_fixed",
                                      "raw_lab_frame", "smoothed_lab_frame"]
    assert np.all(np.abs(ds.beat_frequency.values / 10.257 - 1) < 0.01)
    reference = ds.sel(sample="smoothed_head_fixed")
    assert np.all(np.abs(ds.flagellum_length / reference.flagellum_length - 1) < 0.03)
    assert list(ds.frame_kind.values) == ["body", "body", "lab", "lab"]
    assert "head_roll_angle" in str(ds.roll_source.sel(sample="raw_lab_frame").values)
    assert "the beat" in str(ds.roll_source.sel(sample="smoothed_lab_frame").values)
    h = float(reference.odd_peak_height)
    assert np.all((ds.odd_peak_height_low <= h) & (h <= ds.odd_peak_height_high))
    assert np.all(ds.tracking_noise.sel(sample=["raw_head_fixed", "raw_lab_frame"]) > 0.1)
    assert ds.frame_x.shape[0] == 3 and np.isfinite(ds.frame_x).all()
    modulus = open_result(built_workflow, "samples/raw_lab_frame/modulus_from_data.nc")
    assert modulus.attrs["frame"] == "lab" and modulus.attrs["denoise_n_failed_frames"] == 0
    # Per joint (over N - 1: what a passive filament of rigidity B reads is (N - 1) B).
    np.testing.assert_allclose(ds.odd_peak_per_joint,
                               ds.odd_peak_height / (modulus.attrs["n_links"] - 1), rtol=1e-12)
    # The smoothed head-fixed row is Fig. 15's record with Fig. 15's settings: its job.
    shared = open_result(built_workflow, "samples/smoothed_head_fixed/modulus_from_data.nc")
    fig15 = open_result(built_workflow, "human_sperm/data/modulus_from_data.nc")
    xr.testing.assert_equal(shared.drop_attrs(), fig15.drop_attrs())


def test_a_samples_row_change_reruns_only_that_row(built_workflow, tmp_path):
    """The sheet's rows are independent jobs: a row's viscosity reruns its modulus and
    Fig. 16, not the other rows, nor their records."""
    workdir = clone_built(built_workflow, tmp_path)
    sheet = workdir / "config" / "samples.tsv"
    lines = sheet.read_text().splitlines()
    lines[2] = lines[2].replace("\t0.0007\t", "\t0.001\t")
    sheet.write_text("\n".join(lines) + "\n")
    assert planned_jobs(workdir) == {"sample_modulus": 1, "one_cell": 1, "plot_fig16": 1,
                                     "reproduce_all": 1}
    lines[2] = lines[2].replace("\tauto\t", "\tsideways\t")
    sheet.write_text("\n".join(lines) + "\n")
    proc = snakemake(workdir, "--dry-run", check=False)
    assert proc.returncode != 0 and "line 3: frame: 'sideways' is not one of" in (
        proc.stdout + proc.stderr)


def test_figure_targets_build_only_what_they_need(tmp_path):
    workdir = copy_workflow(tmp_path)
    assert planned_rules(workdir, "fig5") == {"limit_cycle_trajectory", "plot_fig5", "fig5"}
    assert "limit_cycle_trajectory" not in planned_rules(workdir, "figures/fig6_sinusoidal.pdf")


@pytest.mark.parametrize("change, key", [
    (lambda c: c["sinusoidal"].update(n_links="eighty"), "n_links"),
    (lambda c: c["sinusoidal"].update(n_links=2), "n_links"),
    (lambda c: c["sinusoidal"]["elasticity"].update(kn=0.0), "kn"),
    (lambda c: c["sinusoidal"]["elasticity"].update(ke=0.5), "ke"),
    (lambda c: c["sinusoidal"].update(sperm_nubmer=3.0), "sperm_nubmer"),
    (lambda c: c.update(sinusodial=c.pop("sinusoidal")), "sinusodial"),
    (lambda c: c["sinusoidal"]["modulus"].update(radii=[-1.0]), "radii"),
    # Valid to the schema (NaN passes exclusiveMinimum, infinity every bound), not to
    # the physics; and sizes that cannot fit in memory.
    (lambda c: c["noise"].update(D_r=float("nan")), "not a finite number: noise.D_r"),
    (lambda c: c["sweeps"]["sinusoidal"].update(sperm_number=[2.0, float("inf")]),
     "not a finite number: sweeps.sinusoidal.sperm_number[1]"),
    (lambda c: c["chlamydomonas"]["elasticity"].update(kno=float("-inf")),
     "chlamydomonas.elasticity.kno"),
    (lambda c: c["sinusoidal"].update(n_links=100000),
     "sinusoidal.modulus (n_links = 100000) needs about 1.17 TiB of memory"),
    (lambda c: c["noise"]["histogram"].update(n_q=100000), "noise.simulation"),
    (lambda c: c["sweeps"].update(points_per_job=0), "points_per_job"),
    # 10^4 points of 2 x 10^5 wavenumbers nu_hat: the combined file alone, 96 GB.
    (lambda c: (c["sweeps"]["sinusoidal"].update(
        wavenumber_over_2pi=[1.0 + i / 1e4 for i in range(5000)]),
        c["sinusoidal"]["modulus"].update(n_nu_hat=200001)),
     "sweeps.sinusoidal (the combined file) needs about"),
    (lambda c: c["human_sperm"]["modulus_from_data"].update(n_bootstrap=10**7),
     "human_sperm.modulus_from_data.n_bootstrap = 10000000 (n_draws = 400, n_nu_hat = 321) "
     "needs about 48.4 GiB of memory"),
    (lambda c: c["human_sperm"]["swimming_3d"].update(head_scales=[0.8, 1.2]),
     "head_scales"),
    (lambda c: c["human_sperm"]["modulus_from_data"].update(
        bending_rigidity_pn_um2=[1e4, 1e3]),
     "human_sperm.modulus_from_data.bending_rigidity_pn_um2: [10000.0, 1000.0] is not a "
     "range (low, high) with low < high"),
])
def test_bad_config_refused_before_any_job(tmp_path, change, key):
    workdir = copy_workflow(tmp_path)
    edit_config(workdir, change)
    proc = snakemake(workdir, check=False)
    text = proc.stdout + proc.stderr
    assert proc.returncode != 0
    assert key in text, text
    assert not (workdir / "results").exists() and not (workdir / "figures").exists()


def test_a_large_sweep_is_announced_before_it_is_planned(tmp_path):
    """10^6 points: one line with its jobs, computing time and size in all, before the
    dry run spends its minute planning them (config/README.md: the limits)."""
    workdir = copy_workflow(tmp_path)
    edit_config(workdir, lambda c: c["sweeps"]["sinusoidal"].update(
        wavenumber_over_2pi=[1.0 + i / 1e6 for i in range(500000)]))  # x 2 models: 10^6
    proc = snakemake(workdir, "fig5", "--dry-run")
    line, = [x for x in (proc.stdout + proc.stderr).splitlines() if "config: warning: sweeps:" in x]
    # 10^6 / 50 blocks and a combination, and the one-point chlamydomonas sweep's two.
    assert "sweeps: 20003 jobs, about " in line, line
    assert "of computing in all and" in line and "of combined files" in line


def test_scripts_run_alone_with_explicit_params(built_workflow, tmp_path):
    basis = built_workflow / "results" / "sinusoidal" / "shape_basis.nc"
    ref = open_result(built_workflow, "sinusoidal/modulus.nc")
    params = json.loads(ref.attrs["parameters"])
    out = tmp_path / "modulus.nc"
    subprocess.run(
        [sys.executable, str(ROOT / "workflow" / "scripts" / "modulus.py"),
         "--input", f"basis={basis}", "--output", f"modulus={out}",
         "--params", json.dumps(params)],
        check=True, capture_output=True, text=True, timeout=600,
    )
    with xr.open_dataset(out) as ds:
        xr.testing.assert_identical(ds.drop_attrs(), ref.drop_attrs())
    bad = subprocess.run(
        [sys.executable, str(ROOT / "workflow" / "scripts" / "modulus.py"), "--params", "{"],
        capture_output=True, text=True, timeout=600,
    )
    assert bad.returncode != 0 and "--params is not valid JSON" in bad.stderr


def rule_outputs(rules_file, rule):
    """The quoted file names in a rule's output section (a snakefmt-formatted file)."""
    text = (ROOT / "workflow" / "rules" / rules_file).read_text()
    block = re.search(rf"^rule {rule}:\n(.*?)(?=^rule |\Z)", text, re.M | re.S).group(1)
    output = re.search(r"^    output:\n(.*?)(?=^    \w+:)", block, re.M | re.S).group(1)
    return re.findall(r'"([^"]+)"', output)


def test_rerun_gives_identical_data(small_workflow, tmp_path):
    """Every NetCDF file, data and attributes, is identical after a forced rerun of every
    rule that writes one (the smallest config, config/test/config.yaml; the plot
    rules write none)."""
    assert len(PLOT_RULES) >= 8
    for rule in PLOT_RULES:
        outputs = rule_outputs("figures.smk", rule)
        assert any(name.startswith("figures/") for name in outputs), (rule, outputs)
        assert not any(name.endswith(".nc") for name in outputs), (rule, outputs)
    workdir = clone_built(small_workflow, tmp_path)
    (tmp_path / "full_config").mkdir()  # not "default": Snakemake would take it for the profile
    every_rule = set(planned_jobs(copy_workflow(tmp_path / "full_config"), "--forceall"))
    assert set(planned_jobs(workdir, *SMALL, "--forceall")) == every_rule
    without_plots = set(planned_jobs(workdir, *SMALL, "--forceall", *NO_PLOTS))
    assert without_plots == every_rule - set(PLOT_RULES) - {"reproduce_all"}
    snakemake(workdir, *SMALL, "--forceall", *NO_PLOTS)
    files = sorted((small_workflow / "results").rglob("*.nc"))
    assert len(files) >= 30
    for path in files:
        rel = str(path.relative_to(small_workflow / "results"))
        xr.testing.assert_identical(open_result(workdir, rel), open_result(small_workflow, rel))


def test_lint_and_format_clean():
    lint = subprocess.run([sys.executable, "-m", "snakemake", "--lint"], cwd=ROOT,
                          capture_output=True, text=True, timeout=600)
    assert lint.returncode == 0 and "Lints for" not in lint.stdout + lint.stderr, lint.stdout
    fmt = subprocess.run(["snakefmt", "--check", "."], cwd=ROOT, capture_output=True, text=True,
                         timeout=600)
    assert fmt.returncode == 0, fmt.stderr
    ruff = subprocess.run(["ruff", "check", "."], cwd=ROOT, capture_output=True, text=True,
                          timeout=600)
    assert ruff.returncode == 0, ruff.stdout
    mypy = subprocess.run([sys.executable, "-m", "mypy"], cwd=ROOT, capture_output=True,
                          text=True, timeout=600)
    assert mypy.returncode == 0, mypy.stdout


def test_fig7_chlamydomonas_matches_the_papers_description(built_workflow):
    """Sec. V.C: even part positive near nu_hat/2pi ~ 0.5, negative near 1.5;
    odd part peaking at the waveform's wavenumber (1)."""
    ds = open_result(built_workflow, "chlamydomonas/modulus.nc")
    assert ds.attrs["limit_cycle_radius"] == pytest.approx(0.4)
    m = ds.isel(r=0).assign_coords(k=ds.nu_hat / (2 * np.pi)).swap_dims(nu_hat="k")
    assert float(m.modulus_real.sel(k=slice(0.3, 0.8)).max()) > 0.1
    assert float(m.modulus_real.sel(k=slice(1.1, 1.8)).min()) < -0.1
    peak = float(m.k[m.modulus_imag.argmax("k")])
    assert peak == pytest.approx(1.0, abs=0.25)
    sw = open_result(built_workflow, "chlamydomonas/swimming.nc")
    np.testing.assert_allclose(sw.x_node[:, 0], 0.0)  # clamped base
    np.testing.assert_allclose(sw.y_node[:, 1], 0.0, atol=1e-15)  # clamped first link


def check_sperm_result(workdir, source):
    basis = open_result(workdir, f"human_sperm/{source}/shape_basis.nc")
    w = basis.W.values
    # Two leading modes scaled to the mean orbit, the others orthonormal.
    norms = np.linalg.norm(w, axis=0)
    np.testing.assert_allclose(norms[:2], basis.attrs["mean_orbit_radius"], rtol=1e-10)
    np.testing.assert_allclose(norms[2:], 1.0, rtol=1e-10)
    q = basis.q
    assert float(np.hypot(q.sel(mode=1), q.sel(mode=2)).mean()) == pytest.approx(1.0)
    ds = open_result(workdir, f"human_sperm/{source}/modulus.nc")
    assert ds.modulus_real.dims == ("r", "nu_hat")
    sw = open_result(workdir, f"human_sperm/{source}/swimming.nc")
    assert float(sw.x[-1]) < 0  # free swimmer, oriented to swim along -x
    return basis


def test_fig8_model(built_workflow):
    basis = check_sperm_result(built_workflow, "model")
    assert basis.attrs["phase_frequency"] == pytest.approx(1 / (2 * np.pi), rel=0.02)


def test_fig8_data_beat_frequency_and_direction(built_workflow):
    import scipy.io as sio

    basis = check_sperm_result(built_workflow, "data")
    measured = sio.loadmat(HUMAN_SPERM_DATA.parent / "beat_frequencies.mat")["HF_Freq"][0, 7]
    assert basis.attrs["phase_frequency"] == pytest.approx(measured, rel=0.10)
    assert basis.attrs["variance_two_modes"] > 0.8
    # The limit cycle, run forward (ko > 0: counter-clockwise), predicts the next frame
    # better than running it backward: it goes the same way round as the data.
    wave = open_result(built_workflow, "human_sperm/data/waveform.nc").sigma.values
    q = basis.q.values
    phi = np.arctan2(q[:, 1], q[:, 0])
    step = 2 * np.pi * basis.attrs["phase_frequency"] / 90.0
    w2, s0 = basis.W.values[:, :2], basis.sigma0.values
    cycle = lambda p: s0[:, None] + w2 @ np.array([np.cos(p), np.sin(p)])
    fwd = np.linalg.norm(cycle(phi[:-1] + step).T - wave[1:], axis=1)
    bwd = np.linalg.norm(cycle(phi[:-1] - step).T - wave[1:], axis=1)
    assert np.mean(fwd < bwd) > 0.7


@pytest.mark.parametrize("kind", ["multiplicative", "additive"])
def test_noise_results(built_workflow, kind):
    ds = open_result(built_workflow, f"noise/{kind}.nc")
    for name in ("r2", "r4", "J"):
        theory, sim, err = (float(ds[f"{name}_theory"]), float(ds[f"{name}_sim"]),
                            float(ds[f"{name}_sim_stderr"]))
        assert abs(sim - theory) < 4 * err, (name, sim, err, theory)
    params = json.loads(ds.attrs["parameters"])
    assert params["D_r"] == 0.3 and params["elasticity"]["kno"] == 1.0
    # Histogram normalised; the sweep's simulation follows its theory.
    dr = float(ds.r[1] - ds.r[0])
    assert float(ds.radial_density_sim.sum()) * dr == pytest.approx(1.0, abs=1e-3)
    z = (ds[f"J_sim_sweep_{kind}"] - ds.J_theory_sweep) / ds[f"J_sim_sweep_{kind}_stderr"]
    assert float(np.abs(z).max()) < 4.5
    if kind == "multiplicative":
        z = (ds.J_sim_sweep_literal - ds.J_theory_sweep) / ds.J_sim_sweep_literal_stderr
        assert float(z.min()) > 10  # the literal A02 tensor is demonstrably off


def test_fig3_elastic_matrix(built_workflow):
    ds = open_result(built_workflow, "verification/elastic_matrix.nc")
    k = ds.K.values
    assert k.shape == (10, 10)
    np.testing.assert_allclose(ds.K_even + ds.K_odd, k, atol=1e-14)
    np.testing.assert_allclose(ds.K_even, ds.K_even.T, atol=1e-14)
    np.testing.assert_allclose(ds.K_odd, -ds.K_odd.T, atol=1e-14)
    # Parseval: the 2-D transform carries the matrix's norm.
    assert float((ds.K_spectrum**2).sum()) == pytest.approx(100 * float((ds.K**2).sum()))
    assert float(np.abs(ds.K_odd).max()) > 0.1 * float(np.abs(k).max())  # really odd


def test_fig11_swimming_formula(built_workflow):
    """Eq. M05d: simulated mean velocity / F_12 J -> 1 as r -> 0, error ~ r^2."""
    ds = open_result(built_workflow, "verification/swimming_formula.nc")
    ratio = (ds.velocity_sim / ds.velocity_formula).sel(component="v_x").values
    r = ds.r.values
    assert abs(ratio[0] - 1) < 5e-3
    err = np.abs(ratio - 1)
    slopes = np.diff(np.log(err)) / np.diff(np.log(r))
    assert np.all((slopes > 1.5) & (slopes < 2.5))
    speed = np.abs(ds.velocity_sim.sel(component="v_x").values)
    assert np.diff(np.log(speed[:3])) / np.diff(np.log(r[:3])) == pytest.approx(2.0, abs=0.05)


@pytest.mark.parametrize("model", ["sinusoidal", "chlamydomonas"])
def test_fig12_convergence(built_workflow, model):
    """At a fixed physical waveform, modulus / n_links converges at first order in 1/n;
    over the phase samples it converges spectrally."""
    ds = open_result(built_workflow, f"verification/convergence_{model}.nc")
    scaled = np.concatenate([ds.modulus_real, ds.modulus_imag], axis=1) / ds.n_links.values[:, None]
    change = np.abs(np.diff(scaled, axis=0)).max(axis=1)
    ratios = change[:-1] / change[1:]
    assert np.all((ratios > 1.6) & (ratios < 2.6))
    ph = np.concatenate([ds.modulus_real_phase, ds.modulus_imag_phase], axis=1)
    err = np.abs(ph - ph[-1]).max(axis=1) / np.abs(ph[-1]).max()
    assert err[2] < 1e-8 and err[0] > err[1] > err[2]


def test_committed_rule_graph_is_current():
    """docs/rulegraph.dot (rendered as docs/rulegraph.svg in the README) matches the workflow.

    Regenerate: snakemake --rulegraph > docs/rulegraph.dot && dot -Tsvg docs/rulegraph.dot
    -o docs/rulegraph.svg
    """
    out = subprocess.run([sys.executable, "-m", "snakemake", "--rulegraph"], cwd=ROOT,
                         capture_output=True, text=True, check=True, timeout=600).stdout
    # Snakemake orders the edges differently from run to run: compare as sets of lines.
    assert sorted(out.splitlines()) == sorted((ROOT / "docs" / "rulegraph.dot").read_text()
                                              .splitlines())


def caption_titles():
    """Figure stem -> the bold title that opens its caption in workflow/report/."""
    titles = {}
    for caption in (ROOT / "workflow" / "report").glob("*.rst"):
        text = caption.read_text()
        if caption.stem == "model_figure":  # one template, a branch per figure
            titles |= dict(re.findall(r'figure == "(\w+)" %}\s*\*\*(.+?)\*\*', text))
        else:
            titles[caption.stem] = text.split("**")[1]
    return titles


def test_report_has_a_clean_caption_for_every_figure(built_workflow):
    """Every figure of the report has its own caption, rendered without a docutils message."""
    snakemake(built_workflow, "--report", "report.html")
    html = (built_workflow / "report.html").read_text()
    assert "System Message" not in html and "system-message" not in html
    script = html.split('<script id="results">', 1)[1].split("</script>", 1)[0]
    results = json.loads(script.strip().removeprefix("var results = ").rstrip(";"))
    captions = {Path(path).stem: entry["caption"] for path, entry in results.items()}
    titles = caption_titles()
    assert set(captions) == set(titles) == set(FIGURES) | {"sweep_sinusoidal"}
    for stem, title in titles.items():
        assert title in captions[stem], stem
        assert sum(title in c for c in captions.values()) == 1, title


def test_sweep_through_the_generic_cluster_executor(small_workflow, tmp_path):
    """The sweep via profiles/local-cluster (one local process per job), one point per job,
    equals a local run in blocks of 3 points (its results: the sweep's figure is a local
    rule)."""
    workdir = copy_workflow(tmp_path)
    test_config = workdir / "config" / "test" / "config.yaml"
    settings = yaml.safe_load(test_config.read_text())
    assert settings["sweeps"]["points_per_job"] == 3
    settings["sweeps"]["points_per_job"] = 1
    test_config.write_text(yaml.safe_dump(settings, sort_keys=False))
    sweeps = [f"results/sweeps/{model}.nc" for model in ("sinusoidal", "chlamydomonas")]
    proc = subprocess.run(
        [sys.executable, "-m", "snakemake", "--profile", "profiles/local-cluster", *sweeps,
         *SMALL], cwd=workdir, capture_output=True, text=True, timeout=600,
    )
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert len(list((workdir / ".snakemake" / "local-cluster").glob("*.status"))) == 4 + 1 + 2
    assert len(list((small_workflow / "results" / "sweeps" / "sinusoidal").glob("*.nc"))) == 2
    for model in ("sinusoidal", "chlamydomonas"):
        a = open_result(workdir, f"sweeps/{model}.nc")
        b = open_result(small_workflow, f"sweeps/{model}.nc")
        xr.testing.assert_identical(a.drop_attrs(deep=False), b.drop_attrs(deep=False))
    assert dict(a.sizes) == {"wavenumber_over_2pi": 1, "n_links": 1, "drag_ratio": 1,
                             "hydrodynamics": 1,
                             "r": 1, "sperm_number": 2, "nu_hat": 41}


def test_sweep_data(built_workflow):
    """Points combined on a grid; at a prescribed waveform the peak heights scale as Sp^4
    (Q^-1 is proportional to xi_perp), the fields are kept once (divided by Sp^4), the
    positions do not depend on Sp; self-crossing circles are NaN, their count kept."""
    sweep = open_result(built_workflow, "sweeps/sinusoidal.nc")
    assert dict(sweep.sizes) == {"sperm_number": 3, "wavenumber_over_2pi": 9, "n_links": 1,
                                 "drag_ratio": 1, "hydrodynamics": 2, "r": 3,
                                 "nu_hat": 321}
    assert "K_over_sp4" not in sweep and "sperm_number" not in sweep.odd_position.dims
    ds = sweep.sel(hydrodynamics="rft", n_links=40, drag_ratio=0.5)
    sp = ds.sperm_number
    for name in ("odd_height", "even_height"):
        reduced = ds[name] / sp ** 4  # the same at every Sp, NaN where left out
        np.testing.assert_allclose(reduced, reduced.isel(sperm_number=[0, 0, 0]), rtol=1e-12)
    # The peak heights are those of the stored modulus (divided by Sp^4), refined by the
    # parabola through the largest sample: never below that sample, and within 0.1 %.
    grid_max = ds.modulus_imag_over_sp4.sel(nu_hat=ds.nu_hat > 0).max("nu_hat")
    height = ds.odd_height.isel(sperm_number=0) / float(sp[0]) ** 4
    np.testing.assert_array_equal(np.isnan(height), np.isnan(grid_max))
    finite = np.isfinite(grid_max.values)
    ratio = (height / grid_max).values[finite]
    assert np.all(ratio >= 1 - 1e-12) and np.all(ratio <= 1 + 1e-3), ratio
    # nu/2pi = 1.0 at r = 1.5 crosses itself in 46 of 64 phase samples: below the 0.9
    # of min_phase_fraction its modulus is NaN, the count kept; exactly the circles
    # below the fraction are NaN.
    bad = ds.sel(wavenumber_over_2pi=1.0, r=1.5)
    assert int(bad.n_excluded_phase_samples) == 46 and np.all(np.isnan(bad.odd_height))
    left_out = sweep.n_excluded_phase_samples > 0.1 * 64
    assert int(left_out.sum()) >= 5
    np.testing.assert_array_equal(np.isnan(sweep.odd_position), left_out)
    np.testing.assert_array_equal(np.isnan(sweep.modulus_imag_over_sp4).all("nu_hat"),
                                  left_out)
    # nu/2pi = 1.5 on the limit cycle: the odd peak near the wave's wavenumber.
    assert float(ds.odd_position.sel(wavenumber_over_2pi=1.5, r=1.0)) == pytest.approx(
        1.5, abs=0.3)


def test_noise_fit_of_the_human_sperm_data(built_workflow):
    """results/human_sperm/data/noise_fit.nc: the contract and a limit cycle at the
    measured beat frequency."""
    import scipy.io as sio

    ds = open_result(built_workflow, "human_sperm/data/noise_fit.nc")
    assert set(ds.noise.values) == {"additive", "multiplicative"}
    assert set(ds.estimator.values) == {"linear", "parametric"}
    for name in ("ke", "ko", "kn", "kno", "D", "D_r", "D_theta", "J",
                 "entropy_production_sfi", "entropy_production_normal_form"):
        for var in (name, f"{name}_stderr"):
            assert ds[var].attrs["units"] == "s-1" and "long_name" in ds[var].attrs, var
    assert ds.attrs["samples_per_period"] == pytest.approx(90 / 10.26, rel=0.02)
    assert ds.attrs["recommended_estimator"] == "parametric"
    assert ds.attrs["paper_time_unit"] > 0 and "git_commit" in ds.attrs
    fit = ds.sel(noise="multiplicative", estimator="parametric")
    assert float(fit.ke) < 0 < float(fit.kn)  # a limit cycle
    measured = sio.loadmat(HUMAN_SPERM_DATA.parent / "beat_frequencies.mat")["HF_Freq"][0, 7]
    omega = float(fit.ko + fit.kno * fit.limit_cycle_radius ** 2)
    assert omega / (2 * np.pi) == pytest.approx(measured, rel=0.1)
    assert float(fit.entropy_production_normal_form) > 0 and float(ds.J) > 0


def test_modulus_from_data_of_the_human_sperm_data(built_workflow):
    """results/human_sperm/data/modulus_from_data.nc: the contract (pN um2, bands that
    hold the central value, the inputs as attributes), the limit cycle at the measured
    beat frequency, Fig. 13's constants, and a bootstrap of the configured size."""
    import scipy.io as sio

    ds = open_result(built_workflow, "human_sperm/data/modulus_from_data.nc")
    fit = open_result(built_workflow, "human_sperm/data/noise_fit.nc").sel(
        noise="multiplicative", estimator="parametric")
    config = yaml.safe_load((built_workflow / "config" / "config.yaml").read_text())
    settings = config["human_sperm"]["modulus_from_data"]
    for part in ("real", "imag"):
        assert ds[f"modulus_{part}"].attrs["units"] == "pN um2"
        assert np.all(ds[f"modulus_{part}_low"] <= ds[f"modulus_{part}"])
        assert np.all(ds[f"modulus_{part}"] <= ds[f"modulus_{part}_high"])
    assert ds.attrs["viscosity_pa_s"] == settings["viscosity_pa_s"]
    assert ds.attrs["n_bootstrap"] == settings["n_bootstrap"]
    assert ds.bootstrap_constants.shape == (settings["n_bootstrap"], 4)
    assert ds.attrs["flagellum_length_um"] == pytest.approx(46.0, rel=0.05)
    # The same fit; the two jobs draw the tracking noise's image with their own seeds (a
    # Lambda of 3e-8 here, which moves ke by 1e-9 of itself through the Ito correction).
    for name in ("ke", "ko", "kn", "kno"):
        assert ds.attrs[f"{name}_per_s"] == pytest.approx(float(fit[name]), rel=1e-7)
    measured = sio.loadmat(HUMAN_SPERM_DATA.parent / "beat_frequencies.mat")["HF_Freq"][0, 7]
    omega = ds.attrs["beat_angular_frequency_per_s"]
    assert omega / (2 * np.pi) == pytest.approx(measured, rel=0.1)
    height = float(ds.odd_peak_height)
    assert float(ds.odd_peak_height_low) < height < float(ds.odd_peak_height_high)
    assert height == pytest.approx(float(ds.modulus_imag.max()), rel=0.01)
    assert 0 < float(ds.odd_peak_position) < 2


def test_the_noise_command_repeats_the_workflows_fit(small_workflow, tmp_path):
    """`oddehd noise DATA -o fit.nc`, with the options of the workflow's settings, gives
    the workflow's fit, its tracking-noise correction included (the test config's: one
    noise model, one estimator, no PASTIS; the full settings' fit is checked above)."""
    import contextlib
    import io

    from oddehd.cli import main

    settings = yaml.safe_load((small_workflow / SMALL[1]).read_text())
    settings = settings["human_sperm"]["noise_fit"]
    assert settings == {**settings, "noise": ["multiplicative"], "estimators": ["linear"],
                        "select_model": False}
    ds = open_result(small_workflow, "human_sperm/data/noise_fit.nc")
    out = tmp_path / "fit.nc"
    with contextlib.redirect_stderr(io.StringIO()):
        status = main(["noise", str(HUMAN_SPERM_DATA), "--frame-rate", "90", "--n-links",
                       str(yaml.safe_load((small_workflow / SMALL[1]).read_text())
                           ["human_sperm"]["n_links"]),
                       "-o", str(out), "--noise", "multiplicative", "--estimator", "linear",
                       "--no-model-selection"])
    assert status == 0
    cli = xr.load_dataset(out)
    for name in ("ke", "ko", "kn", "kno", "D_r", "D_theta", "entropy_production_normal_form",
                 "entropy_production_sfi", "J"):
        np.testing.assert_allclose(cli[name], ds[name], rtol=1e-9, err_msg=name)
    assert cli.attrs["tracking_noise_um"] == ds.attrs["tracking_noise_um"] > 0


def test_fig14_hydrodynamics(built_workflow):
    """The modulus under four hydrodynamic models: the real part vanishes on the free
    limit cycle without a head (RFT and Stokeslets), not with one; the odd peak stays at
    the wavenumber and grows with nonlocal hydrodynamics and with a head."""
    sin = open_result(built_workflow, "hydrodynamics/sinusoidal.nc")
    sperm = open_result(built_workflow, "hydrodynamics/human_sperm/model.nc")
    assert list(sin.hydrodynamics.values) == ["rft", "rft_head", "stokeslets", "stokeslets_head"]
    assert int(sin.n_excluded_phase_samples.sum() + sperm.n_excluded_phase_samples.sum()) == 0
    cycle = sin.isel(r=1)
    ratio = (np.abs(cycle.modulus_real).max("nu_hat")
             / np.abs(cycle.modulus_imag).max("nu_hat")).to_series()
    assert ratio["rft"] < 1e-12 and ratio["stokeslets"] < 1e-12, ratio
    assert ratio["rft_head"] > 0.05 and ratio["stokeslets_head"] > 0.05, ratio
    for ds in (cycle, sperm.isel(r=0)):
        height = ds.odd_height.to_series()
        assert height["stokeslets"] > 1.2 * height["rft"], height
        assert height["rft_head"] > height["rft"]
        assert height["stokeslets_head"] > height["stokeslets"]
        assert np.ptp(ds.odd_position.values) <= 0.1 + 1e-9
    # The RFT column is Fig. 6's modulus (32 phase samples there 64, nu_hat every other).
    fig6 = open_result(built_workflow, "sinusoidal/modulus.nc").isel(
        r=1, nu_hat=slice(None, None, 2))
    np.testing.assert_allclose(cycle.sel(hydrodynamics="rft").modulus_imag, fig6.modulus_imag,
                               rtol=1e-6, atol=1e-9 * float(np.abs(fig6.modulus_imag).max()))
