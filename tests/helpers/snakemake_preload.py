"""Preloaded by the fork server of :func:`workflow_helpers.snakemake`: Snakemake, its
plugins and the modules every run imports, loaded once per test process instead of
once per run (1.1 s of a 1.6 s dry run).  Nothing of oddehd: a run may import it
from a workflow copy's own src/."""

import jsonschema  # noqa: F401
import pandas  # noqa: F401
import referencing  # noqa: F401
import snakemake.cli
import yte  # noqa: F401

snakemake.cli.get_argument_parser()  # collects the plugins (the registries are singletons)
