"""Shared fixtures: a temporary copy of the workflow, and the shared human sperm data."""

import os
from pathlib import Path

import pytest

from workflow_helpers import ROOT, build_copy, copy_workflow, edit_config, snakemake  # noqa: F401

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
    """A copy of the workflow on which `snakemake` (reproduce_all) has run, at the test
    resolution, with the human sperm data when it is available."""
    data = HUMAN_SPERM_DATA if HUMAN_SPERM_DATA.is_file() else None
    return build_copy(tmp_path_factory.mktemp("workflow"), data)
