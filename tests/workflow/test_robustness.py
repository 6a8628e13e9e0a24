"""Interrupted runs, missing and corrupt files: refused with a message naming the file,
nothing half-written left behind, and a rerun completes."""

import re
import signal
import subprocess
import sys
import time

import pytest
import xarray as xr

from helpers.workflow import PLOT_RULES, SMALL, copy_workflow, edit_config, snakemake
from helpers.workflow import clone_built, end_group

pytestmark = pytest.mark.workflow


def leftovers(workdir):
    """Temporary files of interrupted writes."""
    return [p for folder in ("results", "figures") for p in (workdir / folder).rglob(".*tmp*")]


@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGKILL])
def test_killed_run_completes_on_rerun(tmp_path, sig):
    """kill (SIGTERM) lets Snakemake clean up; after kill -9 it needs --unlock first
    (config/test/config.yaml: the interruption, not the figures, is under test).  The
    SIGTERM comes as Snakemake records a finished job, holding its scheduler's lock:
    Snakemake 9.27's own handler deadlocked there (4 of 6 runs; the workflow replaces
    it, workflow/rules/common.smk) and the run never ended.  The SIGKILL comes while a
    later job writes."""
    workdir = copy_workflow(tmp_path)
    log = tmp_path / "snakemake.log"
    with open(log, "w") as out:
        proc = subprocess.Popen(
            [sys.executable, "-m", "snakemake", "--cores", "1", "fig6", "fig7", *SMALL],
            cwd=workdir, stdout=out, stderr=subprocess.STDOUT, start_new_session=True,
        )
    deadline = time.time() + 120
    while time.time() < deadline and "Finished jobid" not in log.read_text():
        time.sleep(0.01)
    if sig == signal.SIGKILL:
        time.sleep(1.0)  # let a later job start writing
    end_group(proc, sig, timeout=60, log=log)
    assert proc.returncode != 0, "the run finished before it could be killed"
    if sig == signal.SIGKILL:
        snakemake(workdir, "--unlock")
    # profiles/default sets rerun-incomplete: a job killed after its output was renamed
    # into place but before Snakemake recorded it is simply run again.
    rerun = snakemake(workdir, "fig6", "fig7", *SMALL)
    assert "Using workflow specific profile profiles/default" in rerun.stdout + rerun.stderr
    assert not leftovers(workdir), (leftovers(workdir), rerun.stdout[-3000:])
    for path in (workdir / "results").rglob("*.nc"):
        xr.load_dataset(path)  # every file is complete NetCDF
    dry = snakemake(workdir, "fig6", "fig7", "--dry-run", *SMALL)
    assert "Nothing to be done" in dry.stdout + dry.stderr, dry.stdout + dry.stderr


def test_missing_data_file_refused_before_any_job(tmp_path):
    workdir = copy_workflow(tmp_path)
    missing = tmp_path / "no_such_sperm.mat"
    edit_config(workdir, lambda c: c["human_sperm"].update(data_path=str(missing)))
    proc = snakemake(workdir, check=False)
    assert proc.returncode != 0
    assert str(missing) in proc.stdout + proc.stderr
    assert not (workdir / "results").exists() and not (workdir / "figures").exists()


def test_changed_data_file_refused_before_any_job(tmp_path):
    """The shipped data are checked against human_sperm.data_sha256 before any job runs."""
    workdir = copy_workflow(tmp_path)
    data = workdir / "data" / "human_sperm" / "head_fixed_frame_smoothed.mat"
    data.write_bytes(data.read_bytes() + b"\0")
    proc = snakemake(workdir, "fig5", check=False)
    text = proc.stdout + proc.stderr
    assert proc.returncode != 0
    assert "data/human_sperm/head_fixed_frame_smoothed.mat: SHA-256" in text, text
    assert "human_sperm.data_sha256" in text
    assert not (workdir / "results").exists() and not (workdir / "figures").exists()
    # A checksum of null turns the check off (for users' own data); the samples sheet
    # pins the same file with its own checksum, named likewise.
    edit_config(workdir, lambda c: c["human_sperm"].update(data_sha256=None))
    proc = snakemake(workdir, "--dry-run", "fig8", check=False)
    assert proc.returncode != 0 and "config/samples.tsv: line 2 (smoothed_head_fixed)" in (
        proc.stdout + proc.stderr)
    edit_config(workdir, lambda c: c["samples"].update(sheet=None))
    assert snakemake(workdir, "--dry-run", "fig8").returncode == 0


def test_no_data_path_turns_the_data_figures_off(tmp_path):
    workdir = copy_workflow(tmp_path)
    edit_config(workdir, lambda c: c["human_sperm"].update(data_path=None))
    out = snakemake(workdir, "--dry-run")
    text = out.stdout + out.stderr
    assert "fig2_human_sperm_pca" not in text and "human_sperm/data" not in text
    assert "fig8_human_sperm_model" in text


def test_corrupt_data_file_fails_at_the_rule_that_reads_it(tmp_path):
    workdir = copy_workflow(tmp_path)
    bad = tmp_path / "corrupt.mat"
    bad.write_bytes(b"MATLAB 5.0 MAT-file, but then nothing sensible" * 20)
    edit_config(workdir, lambda c: c["human_sperm"].update(data_path=str(bad), data_sha256=None))
    proc = snakemake(workdir, "results/human_sperm/data/waveform.nc", check=False)
    assert proc.returncode != 0
    log = (workdir / "logs" / "human_sperm" / "data" / "waveform.log").read_text()
    assert str(bad) in log and "not a readable MATLAB file" in log
    assert not (workdir / "results" / "human_sperm" / "data" / "waveform.nc").exists()
    assert not leftovers(workdir)


def test_corrupt_intermediate_is_named(built_workflow, tmp_path):
    workdir = clone_built(built_workflow, tmp_path)
    basis = workdir / "results" / "sinusoidal" / "shape_basis.nc"
    basis.write_bytes(b"truncated")
    proc = snakemake(workdir, "results/sinusoidal/modulus.nc", "--forcerun", "modulus",
                     check=False)
    assert proc.returncode != 0
    log = (workdir / "logs" / "sinusoidal" / "modulus.log").read_text()
    assert f"{basis.relative_to(workdir)}: not a readable NetCDF file" in log


def test_very_long_job_is_announced_before_it_starts(tmp_path):
    """noise.simulation.n_traj = 1e12 (an integer, valid to the schema) runs, but the
    estimated time is said first."""
    workdir = copy_workflow(tmp_path)
    edit_config(workdir, lambda c: c["noise"]["simulation"].update(n_traj=10**12))
    proc = snakemake(workdir, "--dry-run", "results/noise/multiplicative.nc")
    text = proc.stdout + proc.stderr
    assert ("config: warning: noise.simulation (n_traj = 1000000000000, histogram n_q = 40): "
            "about") in text, text
    assert "years of computing" in text


@pytest.mark.parametrize("make, problem", [
    (lambda d: d / "none.mat", "no such file"),
    (lambda d: d, "a directory"),
])
def test_a_mistyped_data_path_is_refused_in_a_built_directory(built_workflow, tmp_path, make,
                                                              problem):
    """Snakemake would say "Nothing to be done" (it does not look at the inputs of
    up-to-date jobs) and keep the old data figures."""
    workdir = clone_built(built_workflow, tmp_path)
    path = make(workdir / "data")
    edit_config(workdir, lambda c: c["human_sperm"].update(data_path=str(path),
                                                          data_sha256=None))
    proc = snakemake(workdir, check=False)
    text = proc.stdout + proc.stderr
    assert proc.returncode != 0, text
    assert f"human_sperm.data_path: {path}: {problem}" in text, text
    assert "Nothing to be done" not in text


def test_following_the_advice_for_a_truncated_intermediate_rebuilds_everything(
        built_workflow, tmp_path):
    """The job that reads a truncated intermediate fails naming it and says how to rebuild
    it; doing exactly that, then running snakemake again, restores every result."""
    workdir = clone_built(built_workflow, tmp_path)
    before = sorted(p.relative_to(workdir) for p in (workdir / "results").rglob("*.nc"))
    basis = workdir / "results" / "sinusoidal" / "shape_basis.nc"
    basis.write_bytes(basis.read_bytes()[:100])
    proc = snakemake(workdir, check=False)
    assert proc.returncode != 0
    # The first of its readers to run fails (the modulus, the swimming, Fig. 14's ...).
    log = "".join(p.read_text() for p in (workdir / "logs").rglob("*.log"))
    advice = "snakemake --force results/sinusoidal/shape_basis.nc"
    assert "results/sinusoidal/shape_basis.nc: not a readable NetCDF file" in log, log
    assert f"rebuild it with: {advice}" in log, log
    assert "Traceback" not in log
    snakemake(workdir, *advice.split()[1:])
    snakemake(workdir)
    after = sorted(p.relative_to(workdir) for p in (workdir / "results").rglob("*.nc"))
    assert after == before
    dry = snakemake(workdir, "--dry-run")
    assert "Nothing to be done" in dry.stdout + dry.stderr


def target_rules(workdir):
    """reproduce_all and the figure targets (one per entry of FIGURE_FILES)."""
    rules = snakemake(workdir, "--list-rules").stdout.split()
    return [r for r in rules if r == "reproduce_all" or re.fullmatch(r"fig\d+|sweeps", r)]


def _jobs(workdir, targets, *args):
    """Rule -> jobs of a dry run that write NetCDF (not plots, not targets)."""
    out = snakemake(workdir, "--dry-run", *args)
    block = (out.stdout + out.stderr).split("Job stats:")[1].split("\n\n")[0]
    jobs = {m.group(1): int(m.group(2)) for m in re.finditer(r"^(\w+)\s+(\d+)\s*$", block, re.M)}
    return {rule: n for rule, n in jobs.items()
            if rule not in (*PLOT_RULES, *targets, "total")}


def test_every_netcdf_deliverable_is_a_target(built_workflow, tmp_path):
    """With every results/*.nc deleted and the figures kept, the plain command and each
    figure's alias plan every job that writes one (the same jobs as --forceall): a
    missing deliverable is rebuilt, not passed over because the figures are newer."""
    workdir = clone_built(built_workflow, tmp_path)
    files = list((workdir / "results").rglob("*.nc"))
    assert len(files) >= 40
    for path in files:
        path.unlink()
    targets = target_rules(workdir)
    assert len(targets) >= 16
    for target in targets:
        forced = _jobs(workdir, targets, "--forceall", target)
        assert forced, target
        assert _jobs(workdir, targets, target) == forced, target


def test_a_killed_forcerun_is_restored_by_the_plain_command(built_workflow, tmp_path):
    """kill -9 of a ``--forcerun`` job after Snakemake removed its old output: the plain
    ``snakemake`` (after --unlock) restores it, and every NetCDF file is byte-identical
    to the build's; nothing is left to do."""
    workdir = clone_built(built_workflow, tmp_path)
    target = "results/noise/multiplicative.nc"
    before = {p.relative_to(workdir): p.read_bytes() for p in (workdir / "results").rglob("*.nc")}
    log = workdir / "logs" / "noise" / "multiplicative.log"
    log.unlink(missing_ok=True)
    proc = subprocess.Popen([sys.executable, "-m", "snakemake", "--cores", "1", "--forcerun",
                             "noise_statistics", target], cwd=workdir,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                            start_new_session=True)
    deadline = time.time() + 120
    while not (log.exists() and "inputs" in log.read_text()) and time.time() < deadline:
        time.sleep(0.1)
    end_group(proc, signal.SIGKILL)
    assert not (workdir / target).exists(), "the job finished before it could be killed"
    snakemake(workdir, "--unlock")
    snakemake(workdir)
    after = {p.relative_to(workdir): p.read_bytes() for p in (workdir / "results").rglob("*.nc")}
    assert sorted(after) == sorted(before)
    changed = [str(p) for p in before if after[p] != before[p]]
    assert not changed, changed
    dry = snakemake(workdir, "--dry-run")
    assert "Nothing to be done" in dry.stdout + dry.stderr, dry.stdout[-2000:]


#: Snakemake options followed by a value that is not a target.
VALUE_OPTIONS = {"--cores", "-c", "--jobs", "-j", "--configfile", "--profile", "--report",
                 "--directory", "--executor"}


def test_every_target_the_docs_name_is_a_rule_and_runs_locally(tmp_path):
    """Each `snakemake NAME` of the README and docs/ names a rule (README promised
    `snakemake fig15` when there was none); each entry of FIGURE_FILES has its target
    rule; the plots, Fig. 16's table and the targets run on the submitting node."""
    from helpers.workflow import ROOT

    workdir = copy_workflow(tmp_path)
    rules = set(snakemake(workdir, "--list-rules").stdout.split())
    texts = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
    named = set()
    for path in texts:  # the commands in code spans and code blocks
        for args in re.findall(r"(?:`|^)snakemake ([^`\n#|>&;]*)", path.read_text(), re.M):
            words = args.split()
            named |= {w for k, w in enumerate(words) if re.fullmatch(r"[a-z_][a-z0-9_]*", w)
                      and not (k and words[k - 1] in VALUE_OPTIONS)}
    assert {"fig15", "fig16", "reproduce_all", "sweeps"} <= named, named
    assert not named - rules, named - rules
    common = (ROOT / "workflow" / "rules" / "common.smk").read_text()
    figures = re.search(r"^FIGURE_FILES = \{(.*?)^\}", common, re.M | re.S).group(1)
    assert set(re.findall(r'^    "(\w+)":', figures, re.M)) <= rules
    for name in ("figures.smk", "samples.smk"):
        text = (ROOT / "workflow" / "rules" / name).read_text()
        for rule, body in re.findall(r"^rule (plot_\w+|one_cell):\n(.*?)(?=^rule |^\S|\Z)",
                                     text, re.M | re.S):
            assert "    localrule: True" in body, rule
