"""Lazy exports of a package's names (PEP 562).

A package's ``__init__`` lists, for each module, the public names it defines, and the
module is imported on first use: ``from oddehd import Filament`` imports the filament
mechanics only, and a workflow job's code digests (:mod:`oddehd.provenance`, which
follows ``import`` statements) cover the modules it uses, not a whole subpackage.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable, Mapping
from typing import Any


def lazy_exports(package: str, modules: Mapping[str, str]) -> tuple[
        list[str], Callable[[str], Any], Callable[[], list[str]]]:
    """``(__all__, __getattr__, __dir__)`` for ``package``, whose ``modules`` map each
    module (relative to ``package``; ``.errors`` is one level up) to the public names it
    defines, separated by spaces."""
    exports = {name: module for module, names in modules.items() for name in names.split()}

    def __getattr__(name: str) -> Any:
        module = exports.get(name)
        if module is None:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        return getattr(importlib.import_module(f".{module}", package), name)

    def __dir__() -> list[str]:
        return sorted(exports)

    return list(exports), __getattr__, __dir__
