"""Shared fixtures: a temporary copy of the workflow, and a way to run Snakemake in it."""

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


@pytest.fixture(scope="session")
def built_workflow(tmp_path_factory):
    """A copy of the workflow on which `snakemake` (reproduce_all) has run."""
    workdir = copy_workflow(tmp_path_factory.mktemp("workflow"))
    snakemake(workdir)
    return workdir
