"""Shared fixtures: a temporary copy of the workflow, built once per session."""

import zlib

import numpy as np
import pytest

from helpers.workflow import build_copy


@pytest.fixture
def rng(request):
    """A generator seeded by the test's own name: the same numbers whatever runs before it
    and on whichever worker (a module-level generator's draws depend on the order)."""
    return np.random.default_rng(zlib.crc32(request.node.name.encode()))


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
    """Keep the tests of one session build on one worker (its xdist group), so that each
    is built once.  (Modules whose tests share a module-scoped fixture mark themselves
    with their own group.)"""
    for item in items:
        builds = [name for name in SESSION_BUILDS if name in item.fixturenames]
        assert len(builds) <= 1, f"{item.nodeid} reads two session builds"
        if builds:
            item.add_marker(pytest.mark.xdist_group(builds[0]))
