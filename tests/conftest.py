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
    in its group; the tests of one module-scoped fixture (of one parameter) in theirs,
    so that it is computed once while the module's other tests spread over the
    workers."""
    for item in items:
        builds = [name for name in SESSION_BUILDS if name in item.fixturenames]
        assert len(builds) <= 1, f"{item.nodeid} reads two session builds"
        if builds:
            item.add_marker(pytest.mark.xdist_group(builds[0]))
            continue
        params = item.callspec.params if hasattr(item, "callspec") else {}
        shared = sorted(
            f"{name}[{params[name]}]" if name in params else name
            for name, defs in item._fixtureinfo.name2fixturedefs.items()
            if defs[-1].scope == "module")
        if shared:
            item.add_marker(pytest.mark.xdist_group(f"{item.module.__name__}:{','.join(shared)}"))
