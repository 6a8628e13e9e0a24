"""Lazy exports of a package's names (PEP 562).

A package's ``__init__`` maps each public name to the module that defines it, and the
module is imported on first use: ``from oddehd import Filament`` imports the filament
mechanics only, and a workflow job's code digests (:mod:`oddehd.provenance`, which
follows ``import`` statements) cover the modules it uses, not a whole subpackage.
"""

from __future__ import annotations

import importlib


def lazy_exports(package, exports):
    """``(__getattr__, __dir__)`` for ``package`` whose ``exports`` map a public name to
    the module (relative to ``package``) that defines it."""

    def __getattr__(name):
        module = exports.get(name)
        if module is None:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        return getattr(importlib.import_module(f"{package}.{module}"), name)

    def __dir__():
        return sorted(exports)

    return __getattr__, __dir__
