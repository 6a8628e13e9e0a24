"""Shared fixtures: a temporary copy of the workflow, built once per session."""

import pytest

from workflow_helpers import ROOT, build_copy, copy_workflow, edit_config, snakemake  # noqa: F401

#: The public human sperm data shipped with the repository (data/human_sperm/README.md).
HUMAN_SPERM_DATA = ROOT / "data" / "human_sperm" / "head_fixed_frame_smoothed.mat"


@pytest.fixture(scope="session")
def built_workflow(tmp_path_factory):
    """A copy of the workflow on which `snakemake` (reproduce_all) has run, at the test
    resolution: every figure, the data figures included."""
    return build_copy(tmp_path_factory.mktemp("workflow"))
