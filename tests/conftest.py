"""Shared fixtures: a temporary copy of the workflow, built once per session; the
workers' BLAS threads."""

import os
import zlib

import numpy as np
import pytest

from helpers.workflow import build_copy

#: The thread variables of the BLAS and OpenMP libraries numpy and scipy may load.
BLAS_THREADS = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")


def pytest_configure(config):
    """Share the cores among the xdist workers (and the Snakemake runs they start): each
    worker's BLAS gets cores / workers threads unless the environment says otherwise.
    Two workers with two BLAS threads each on two cores ran the quick tier in 202 s, with
    one each in 157 s.  (The workers start after this hook and inherit the variables.)"""
    workers = getattr(config.option, "numprocesses", None)
    if isinstance(workers, int) and workers > 0 and not hasattr(config, "workerinput"):
        cores = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (
            os.cpu_count() or 1)
        for name in BLAS_THREADS:
            os.environ.setdefault(name, str(max(1, cores // workers)))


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
