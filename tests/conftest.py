"""Shared fixtures: a temporary copy of the workflow, built once per session."""

import pytest

from workflow_helpers import (  # noqa: F401
    ROOT, SMALL, build_copy, copy_workflow, edit_config, snakemake)

#: The public human sperm data shipped with the repository (data/human_sperm/README.md).
HUMAN_SPERM_DATA = ROOT / "data" / "human_sperm" / "head_fixed_frame_smoothed.mat"


@pytest.fixture(scope="session")
def built_workflow(tmp_path_factory):
    """A copy of the workflow on which `snakemake` (reproduce_all) has run, at the test
    resolution: every figure, the data figures included."""
    return build_copy(tmp_path_factory.mktemp("workflow"))


@pytest.fixture(scope="session")
def small_workflow(tmp_path_factory):
    """A copy of the workflow built with config/test/config.yaml: every rule, small."""
    return build_copy(tmp_path_factory.mktemp("small"), small=True)
