"""The habits of a public project: licence, citation, changelog, hosted CI, the config
README, the catalog file, the conda environment, and a plain (non-editable) install."""

import os
import re
import shutil
import subprocess
import sys
import tomllib

import yaml

from helpers.config_readme import SCHEMA, render
from helpers.workflow import ROOT


def pyproject():
    return tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]


def pins(lines):
    """{normalised name: version} of ``name==version`` lines."""
    out = {}
    for line in lines:
        m = re.fullmatch(r"\s*-?\s*([A-Za-z0-9_.\-]+)==([^\s#]+)\s*", line)
        if m:
            out[m.group(1).lower().replace("_", "-")] = m.group(2)
    return out


def test_licence_is_the_declared_mit():
    assert pyproject()["license"] == {"text": "MIT"}
    text = (ROOT / "LICENSE").read_text()
    assert text.startswith("MIT License") and "WITHOUT WARRANTY OF ANY KIND" in text


def test_citation_names_the_software_the_paper_and_the_data():
    cff = yaml.safe_load((ROOT / "CITATION.cff").read_text())
    assert cff["cff-version"].startswith("1.2") and cff["type"] == "software"
    assert cff["version"] == pyproject()["version"] and cff["license"] == "MIT"
    titles = " ".join(r["title"] for r in cff["references"])
    assert "Odd elastohydrodynamics" in titles and "sperm" in titles
    assert any(r["type"] == "dataset" and r["license"] == "CC0-1.0" for r in cff["references"])


def test_changelog_keeps_a_changelog():
    text = (ROOT / "CHANGELOG.md").read_text()
    assert "keepachangelog.com" in text and "## [Unreleased]" in text
    assert f"## [{pyproject()['version']}]" in text
    for section in ("### Added", "### Changed", "### Fixed"):
        assert section in text


def test_hosted_ci_runs_the_projects_ci_with_the_declared_python():
    ci = yaml.safe_load((ROOT / ".github" / "workflows" / "ci.yml").read_text())
    triggers = ci[True] if True in ci else ci["on"]  # YAML reads a bare `on` as True
    assert {"push", "pull_request"} <= set(triggers)
    steps = [s for job in ci["jobs"].values() for s in job["steps"]]
    assert any(s.get("run", "").strip() == "bash .ci/run" for s in steps)
    python = [s["with"]["python-version"] for s in steps if "setup-python" in s.get("uses", "")]
    minimum = re.fullmatch(r">=\s*([0-9.]+)", pyproject()["requires-python"]).group(1)
    assert python == [minimum]


def test_config_readme_is_generated_from_the_schema():
    """Regenerate with: python tests/helpers/config_readme.py > config/README.md"""
    assert (ROOT / "config" / "README.md").read_text() == render(
        yaml.safe_load(SCHEMA.read_text()))
    config = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    text = (ROOT / "config" / "README.md").read_text()
    for section in config:
        assert f"## `{section}`" in text, section


def test_workflow_catalog_file():
    catalog = yaml.safe_load((ROOT / ".snakemake-workflow-catalog.yml").read_text())
    usage = catalog["usage"]
    assert "environment.txt" in usage["mandatory-flags"]["desc"]
    assert usage["software-stack-deployment"]["conda"] is True and usage["report"] is True


def test_conda_environment_pins_what_environment_txt_pins():
    env = yaml.safe_load((ROOT / "workflow" / "envs" / "oddehd.yaml").read_text())
    pip_lines = next(d["pip"] for d in env["dependencies"] if isinstance(d, dict))
    conda_pins = pins(pip_lines)
    txt_pins = pins((ROOT / "environment.txt").read_text().splitlines())
    assert conda_pins and all(txt_pins.get(name) == v for name, v in conda_pins.items()), (
        {n: (v, txt_pins.get(n)) for n, v in conda_pins.items() if txt_pins.get(n) != v})
    runtime = {re.split(r"[<>=]", d)[0].lower().replace("_", "-")
               for d in pyproject()["dependencies"]}
    assert runtime <= set(conda_pins) and runtime <= set(txt_pins), runtime - set(conda_pins)
    python = next(d for d in env["dependencies"] if isinstance(d, str) and d.startswith("python"))
    assert python == "python=" + pyproject()["requires-python"].lstrip(">= ")


def test_plain_install_gives_a_working_command_outside_the_repository(tmp_path):
    """`pip install .` (not editable; here into a target folder, offline: no build
    isolation, the pinned setuptools) and the command run from elsewhere."""
    source = tmp_path / "source"
    source.mkdir()
    for item in ("pyproject.toml", "README.md", "src"):
        copy = shutil.copytree if (ROOT / item).is_dir() else shutil.copy
        copy(ROOT / item, source / item)
    target = tmp_path / "target"
    subprocess.run([sys.executable, "-m", "pip", "install", "--quiet", "--no-deps",
                    "--no-build-isolation", "--target", str(target), str(source)],
                   check=True, capture_output=True, text=True, timeout=600)
    assert not (target / "oddehd" / "__init__.py").is_symlink()
    env = dict(os.environ, PYTHONPATH=str(target))
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    version = subprocess.run([str(target / "bin" / "oddehd"), "--version"], cwd=elsewhere,
                             env=env, capture_output=True, text=True, check=True, timeout=120)
    assert version.stdout.strip() == f"oddehd {pyproject()['version']}"
    where = subprocess.run([sys.executable, "-c", "import oddehd; print(oddehd.__file__)"],
                           cwd=elsewhere, env=env, capture_output=True, text=True, check=True,
                           timeout=120)
    assert where.stdout.startswith(str(target))
    waveform = ROOT / "data" / "human_sperm" / "head_fixed_frame_smoothed.mat"
    run = subprocess.run([str(target / "bin" / "oddehd"), "modulus", str(waveform),
                          "--frame-rate", "90", "-o", "m.nc", "--n-links", "20", "--n-phase",
                          "4", "--n-nu-hat", "21"], cwd=elsewhere, env=env,
                         capture_output=True, text=True, timeout=600)
    assert run.returncode == 0, run.stderr
    assert (elsewhere / "m.nc").stat().st_size > 0
