"""Shared fixtures: a temporary copy of the workflow, and a way to run Snakemake in it."""

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[1]


def copy_workflow(dest):
    """Copy the Snakefile, workflow/ and config/ (not results or figures) to ``dest``."""
    dest = Path(dest)
    shutil.copy(ROOT / "Snakefile", dest / "Snakefile")
    for folder in ("workflow", "config"):
        shutil.copytree(ROOT / folder, dest / folder,
                        ignore=shutil.ignore_patterns("__pycache__"))
    return dest


def snakemake(workdir, *args, check=True):
    """Run Snakemake in ``workdir``; returns the completed process (output as text)."""
    proc = subprocess.run(
        [sys.executable, "-m", "snakemake", "--cores", "2", *args],
        cwd=workdir, capture_output=True, text=True, timeout=600,
    )
    if check and proc.returncode != 0:
        raise AssertionError(f"snakemake {args} failed:\n{proc.stdout}\n{proc.stderr}")
    return proc


def edit_config(workdir, change):
    """Apply ``change(config_dict)`` to the copy's config/config.yaml."""
    path = Path(workdir) / "config" / "config.yaml"
    config = yaml.safe_load(path.read_text())
    change(config)
    path.write_text(yaml.safe_dump(config, sort_keys=False))


#: The public human sperm data: $ODDEHD_HUMAN_SPERM_DATA, else ../shared/ beside the repo.
HUMAN_SPERM_DATA = Path(
    os.environ.get(
        "ODDEHD_HUMAN_SPERM_DATA",
        ROOT.parent / "shared" / "data" / "human_sperm" / "head_fixed_frame_smoothed.mat",
    )
)


def human_sperm_data():
    """Path of the shared human sperm data; skip without it, except under CI (a failure)."""
    if HUMAN_SPERM_DATA.is_file():
        return HUMAN_SPERM_DATA
    reason = (f"human sperm data not found at {HUMAN_SPERM_DATA} "
              "(set ODDEHD_HUMAN_SPERM_DATA to head_fixed_frame_smoothed.mat)")
    if os.environ.get("CI") == "true":
        pytest.fail(reason + "; CI must exercise the data path")
    pytest.skip(reason)


@pytest.fixture(scope="session")
def built_workflow(tmp_path_factory):
    """A copy of the workflow on which `snakemake` (reproduce_all) has run,
    with the human sperm data when it is available."""
    workdir = copy_workflow(tmp_path_factory.mktemp("workflow"))
    if HUMAN_SPERM_DATA.is_file():
        edit_config(workdir, lambda c: c["human_sperm"].update(data_path=str(HUMAN_SPERM_DATA)))
    snakemake(workdir)
    return workdir
