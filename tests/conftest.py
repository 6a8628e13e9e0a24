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
    """A copy of the workflow built with config/test/config.yaml: every rule that writes
    results (the plots are left out: the tests reading it compare NetCDF files)."""
    return build_copy(tmp_path_factory.mktemp("small"), small=True)


#: Session-built workflows: the tests reading one share an xdist group (one worker).
SESSION_BUILDS = ("built_workflow", "small_workflow")


def pytest_collection_modifyitems(items):
    """Keep the tests of one expensive fixture on one worker: a session build's tests
    in its group, a module-scoped fixture's tests in their module's group."""
    for item in items:
        builds = [name for name in SESSION_BUILDS if name in item.fixturenames]
        assert len(builds) <= 1, f"{item.nodeid} reads two session builds"
        defs = item._fixtureinfo.name2fixturedefs.values()
        if builds:
            item.add_marker(pytest.mark.xdist_group(builds[0]))
        elif any(d[-1].scope == "module" for d in defs):
            item.add_marker(pytest.mark.xdist_group(item.module.__name__))
