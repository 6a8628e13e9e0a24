"""The Snakemake workflow, run in a temporary copy: outputs, data, rebuilds, bad config."""

import json
import re
import subprocess
import sys

import numpy as np
import pytest
import xarray as xr

from conftest import ROOT, copy_workflow, edit_config, snakemake

pytestmark = pytest.mark.workflow

FIGURES = ["fig5_limit_cycle", "fig6_sinusoidal"]


def open_result(workdir, name):
    with xr.open_dataset(workdir / "results" / name) as ds:
        return ds.load()


def test_all_figures_built(built_workflow):
    for stem in FIGURES:
        png = (built_workflow / "figures" / f"{stem}.png").read_bytes()
        pdf = (built_workflow / "figures" / f"{stem}.pdf").read_bytes()
        assert png.startswith(b"\x89PNG") and len(png) > 10_000
        assert pdf.startswith(b"%PDF")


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
    assert params["filament"] == {"n_links": 80, "sperm_number": 3.0, "drag_ratio": 0.5}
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


def planned_rules(workdir, *args):
    """Rules Snakemake would run, from the job-stats table of a dry run."""
    out = snakemake(workdir, "--dry-run", *args)
    text = out.stdout + out.stderr
    block = text.split("Job stats:")[1].split("\n\n")[0]
    return {m.group(1) for m in re.finditer(r"^(\w+)\s+\d+\s*$", block, re.M)} - {"total"}


def test_changing_sperm_number_reruns_only_the_sinusoid(built_workflow, tmp_path):
    workdir = copy_workflow(tmp_path)
    for folder in ("results", "figures", ".snakemake"):
        src = built_workflow / folder
        subprocess.run(["cp", "-a", str(src), str(workdir / folder)], check=True)
    edit_config(workdir, lambda c: c["sinusoidal"].update(sperm_number=2.5))
    assert planned_rules(workdir) == {"modulus", "swimming", "plot_fig6", "reproduce_all"}
    edit_config(workdir, lambda c: c["sinusoidal"].update(sperm_number=3.0))
    edit_config(workdir, lambda c: c["plotting"].update(dpi=100))
    assert planned_rules(workdir) == {"plot_fig5", "plot_fig6", "reproduce_all"}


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
])
def test_bad_config_refused_before_any_job(tmp_path, change, key):
    workdir = copy_workflow(tmp_path)
    edit_config(workdir, change)
    proc = snakemake(workdir, check=False)
    text = proc.stdout + proc.stderr
    assert proc.returncode != 0
    assert key in text, text
    assert not (workdir / "results").exists() and not (workdir / "figures").exists()


def test_scripts_run_alone_with_explicit_params(built_workflow, tmp_path):
    basis = built_workflow / "results" / "sinusoidal" / "shape_basis.nc"
    ref = open_result(built_workflow, "sinusoidal/modulus.nc")
    params = json.loads(ref.attrs["parameters"])
    out = tmp_path / "modulus.nc"
    subprocess.run(
        [sys.executable, str(ROOT / "workflow" / "scripts" / "modulus.py"),
         "--input", f"basis={basis}", "--output", f"modulus={out}",
         "--params", json.dumps(params)],
        check=True, capture_output=True, text=True,
    )
    with xr.open_dataset(out) as ds:
        xr.testing.assert_identical(ds.drop_attrs(), ref.drop_attrs())
    bad = subprocess.run(
        [sys.executable, str(ROOT / "workflow" / "scripts" / "modulus.py"), "--params", "{"],
        capture_output=True, text=True,
    )
    assert bad.returncode != 0 and "--params is not valid JSON" in bad.stderr


def test_rerun_gives_identical_data(built_workflow, tmp_path):
    workdir = copy_workflow(tmp_path)
    snakemake(workdir, "results/sinusoidal/modulus.nc", "results/sinusoidal/swimming.nc")
    for name in ("sinusoidal/modulus.nc", "sinusoidal/swimming.nc"):
        xr.testing.assert_identical(open_result(workdir, name), open_result(built_workflow, name))


def test_lint_and_format_clean():
    lint = subprocess.run([sys.executable, "-m", "snakemake", "--lint"], cwd=ROOT,
                          capture_output=True, text=True)
    assert lint.returncode == 0 and "Lints for" not in lint.stdout + lint.stderr, lint.stdout
    fmt = subprocess.run(["snakefmt", "--check", "."], cwd=ROOT, capture_output=True, text=True)
    assert fmt.returncode == 0, fmt.stderr
