"""Running the workflow in a temporary copy (used by the tests and refresh_baselines.py)."""

import multiprocessing
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[2]
#: The public human sperm data shipped with the repository (data/human_sperm/README.md).
HUMAN_SPERM_DATA = ROOT / "data" / "human_sperm" / "head_fixed_frame_smoothed.mat"


#: What a clone holds that the workflow reads (not results).
WORKFLOW_ITEMS = ("workflow", "config", "profiles", "data")


def copy_workflow(dest, package=False):
    """Copy the Snakefile, workflow/, config/, profiles/ and data/ (not results) to
    ``dest``; with ``package`` also src/oddehd, which :func:`snakemake` then runs
    instead of the installed package (so that a test may edit it)."""
    dest = Path(dest)
    shutil.copy(ROOT / "Snakefile", dest / "Snakefile")
    for folder in WORKFLOW_ITEMS + (("src",) if package else ()):
        shutil.copytree(ROOT / folder, dest / folder,
                        ignore=shutil.ignore_patterns("__pycache__", "*.egg-info"))
    return dest


#: Snakemake runs are forked from a server that has imported Snakemake (see
#: helpers/snakemake_preload.py): the run is ``python -m snakemake`` with its arguments, working
#: directory and environment, without the start-up.
_FORKS = multiprocessing.get_context("forkserver")
_FORKS.set_forkserver_preload(["helpers.snakemake_preload"])


def _snakemake_main(workdir, command, env, stdout, stderr):
    """In a forked child: ``python -m`` ``command`` (``["snakemake", ...]``) in ``workdir``
    with ``env``, its output written to the files ``stdout`` and ``stderr``."""
    os.chdir(workdir)
    os.environ.clear()
    os.environ.update(env)
    sys.path[:0] = [p for p in env.get("PYTHONPATH", "").split(os.pathsep) if p]
    for fd, path in ((1, stdout), (2, stderr)):
        file = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o644)
        os.dup2(file, fd)
        os.close(file)
    sys.argv = list(command)
    from snakemake.cli import main

    main()  # parses sys.argv; exits: the status is the child's


def snakemake(workdir, *args, check=True):
    """Run Snakemake in ``workdir``; returns the completed process (output as text).

    Where ``workdir`` has its own src/ (``copy_workflow(..., package=True)``), the
    workflow and its scripts import oddehd from there (PYTHONPATH comes first).
    """
    env = dict(os.environ)
    if (Path(workdir) / "src" / "oddehd").is_dir():
        env["PYTHONPATH"] = os.pathsep.join(
            filter(None, [str(Path(workdir) / "src"), env.get("PYTHONPATH")]))
    command, timeout = ["snakemake", "--cores", "2", *args], 600
    with tempfile.TemporaryDirectory() as tmp:
        out, err = Path(tmp) / "stdout", Path(tmp) / "stderr"
        child = _FORKS.Process(target=_snakemake_main,
                               args=(str(workdir), command, env, str(out), str(err)))
        child.start()
        child.join(timeout)
        if child.is_alive():
            child.kill()
            child.join()
            raise subprocess.TimeoutExpired(command, timeout)
        proc = subprocess.CompletedProcess(command, child.exitcode,
                                           out.read_text(), err.read_text())
    if check and proc.returncode != 0:
        raise AssertionError(f"snakemake {args} failed:\n{proc.stdout}\n{proc.stderr}")
    return proc


def end_group(proc, sig, timeout=120, log=None):
    """Send ``sig`` to the process group of ``proc`` (started with
    ``start_new_session=True``) and wait for it, at most ``timeout`` seconds: a group
    still running then is killed and the test fails naming it, its processes and the
    tail of ``log`` (its output), instead of hanging."""
    os.killpg(proc.pid, sig)
    try:
        return proc.wait(timeout=timeout)
    except subprocess.TimeoutExpired:
        try:  # a machine without ps still gets the failure, without the list
            ps = subprocess.run(["ps", "-eo", "pgid=,pid=,stat=,etime=,args="], text=True,
                                capture_output=True).stdout.splitlines()
        except OSError as err:
            ps = [f"{proc.pid} (ps: {err})"]
        running = "\n".join(line for line in ps if line.split()[:1] == [str(proc.pid)])
        os.killpg(proc.pid, signal.SIGKILL)
        proc.wait(timeout=timeout)
        tail = Path(log).read_text()[-3000:] if log else ""
        raise AssertionError(f"{proc.args} did not end within {timeout} s of "
                             f"{signal.Signals(sig).name}; still running:\n{running}\n"
                             f"its output ends:\n{tail}") from None


def edit_config(workdir, change):
    """Apply ``change(config_dict)`` to the copy's config/config.yaml."""
    path = Path(workdir) / "config" / "config.yaml"
    config = yaml.safe_load(path.read_text())
    change(config)
    path.write_text(yaml.safe_dump(config, sort_keys=False))


#: Resolution of the PNGs the tests build and compare (small baselines).
TEST_DPI = 72
#: Snakemake arguments selecting the smallest config that runs every rule.
SMALL = ("--configfile", "config/test/config.yaml")
#: The rules that draw figures (the plot_* rules of figures.smk); they write no NetCDF
#: (checked by test_rerun_gives_identical_data).
PLOT_RULES = tuple(re.findall(r"^rule (plot_\w+):", (
    ROOT / "workflow" / "rules" / "figures.smk").read_text(), re.M))
#: Snakemake arguments leaving out the figures (and the targets that need them).
NO_PLOTS = ("--omit-from", *PLOT_RULES)


def build_copy(dest, small=False):
    """Copy the workflow to ``dest`` and run it: every figure, data included, at TEST_DPI,
    or (``small``) every result but no figure, with config/test/config.yaml (its
    readers compare NetCDF files; the plots run in the full build)."""
    workdir = copy_workflow(dest)
    if small:
        snakemake(workdir, *SMALL, *NO_PLOTS)
    else:
        edit_config(workdir, lambda config: config["plotting"].update(dpi=TEST_DPI))
        snakemake(workdir)
    return workdir


def clone_built(built, dest, package=False):
    """Copy a built workflow copy with its config, results, figures (if it has any) and
    Snakemake state (and, with ``package``, src/oddehd: see :func:`copy_workflow`)."""
    dest, built = Path(dest), Path(built)
    figures = ("figures",) if (built / "figures").is_dir() else ()
    for item in ("Snakefile", *WORKFLOW_ITEMS, "results", *figures, ".snakemake"):
        subprocess.run(["cp", "-a", str(built / item), str(dest / item)], check=True)
    if package:
        shutil.copytree(ROOT / "src", dest / "src",
                        ignore=shutil.ignore_patterns("__pycache__", "*.egg-info"))
    return dest
