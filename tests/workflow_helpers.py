"""Running the workflow in a temporary copy (used by the tests and refresh_baselines.py)."""

import shutil
import subprocess
import sys
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]


def copy_workflow(dest):
    """Copy the Snakefile, workflow/, config/ and profiles/ (not results) to ``dest``."""
    dest = Path(dest)
    shutil.copy(ROOT / "Snakefile", dest / "Snakefile")
    for folder in ("workflow", "config", "profiles"):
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


#: Resolution of the PNGs the tests build and compare (small baselines).
TEST_DPI = 72


def build_copy(dest, data=None):
    """Copy the workflow to ``dest``, point it at ``data`` (or not), set TEST_DPI, run it."""
    workdir = copy_workflow(dest)

    def change(config):
        config["plotting"]["dpi"] = TEST_DPI
        if data is not None:
            config["human_sperm"]["data_path"] = str(data)

    edit_config(workdir, change)
    snakemake(workdir)
    return workdir


def clone_built(built, dest):
    """Copy a built workflow copy with its config, results, figures and Snakemake state."""
    dest = Path(dest)
    for item in ("Snakefile", "workflow", "config", "profiles", "results", "figures",
                 ".snakemake"):
        subprocess.run(["cp", "-a", str(Path(built) / item), str(dest / item)], check=True)
    return dest
