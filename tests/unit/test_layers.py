"""The package's layers: no module imports a layer above its own (README, "The
library"), and the names a user needs come from ``oddehd`` itself."""

import ast
import subprocess
import sys

import pytest
from helpers.workflow import ROOT

PACKAGE = ROOT / "src" / "oddehd"
#: What each part of the package may import (besides itself, ``oddehd._lazy``,
#: ``oddehd.stopping``, which every layer checks at its safe points, and
#: ``oddehd.errors``, the errors every layer raises).
ALLOWED = {
    "filament": set(),
    "stochastic": set(),
    "data": {"filament", "stochastic"},
    "analysis": {"filament", "stochastic", "data"},
    # Datasets in, figures out: nothing computed, so nothing imported (no SFI, no fit).
    "figures": set(),
    # Files and provenance: no physics.
    "atomic": set(), "io": {"atomic"}, "provenance": {"atomic"}, "budget": set(),
    "_lazy": set(), "__init__": set(), "stopping": set(), "errors": set(),
    # The workflow's glue and the command: anything.
    "script": None, "config_checks": None, "cli": None, "cli_arguments": None,
}


def _part(path):
    rel = path.relative_to(PACKAGE)
    return rel.parts[0] if len(rel.parts) > 1 else rel.stem


def _imports(path):
    """(line, part of oddehd) of every import statement of ``path``, at any depth."""
    module = ["oddehd", *path.relative_to(PACKAGE).with_suffix("").parts]
    if module[-1] == "__init__":
        module.pop()
        base = module
    else:
        base = module[:-1]
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom):
            name = (".".join(base[:len(base) - node.level + 1] + [node.module or ""])
                    if node.level else node.module or "")
            names = [name.rstrip(".")]
        elif isinstance(node, ast.Import):
            names = [a.name for a in node.names]
        else:
            continue
        for name in names:
            parts = name.split(".")
            if parts[0] == "oddehd" and len(parts) > 1:
                yield node.lineno, parts[1]


def _modules():
    return sorted(PACKAGE.rglob("*.py"))


def test_every_part_of_the_package_has_a_rule():
    assert {_part(p) for p in _modules()} == set(ALLOWED)


@pytest.mark.parametrize("path", _modules(), ids=lambda p: str(p.relative_to(PACKAGE)))
def test_no_module_imports_a_layer_above_its_own(path):
    part = _part(path)
    allowed = ALLOWED[part]
    if allowed is None:
        return
    bad = [(line, target) for line, target in _imports(path)
           if target not in allowed | {part, "_lazy", "stopping", "errors"}]
    assert not bad, f"{path.relative_to(PACKAGE)} ({part}) imports {bad}"


def test_the_readme_example_imports_from_the_package():
    from oddehd import Filament, NormalForm, load_waveform, modulus_on_circles  # noqa: F401


@pytest.mark.parametrize("package", ["oddehd", "oddehd.filament", "oddehd.stochastic",
                                     "oddehd.data", "oddehd.analysis",
                                     "oddehd.figures"])
def test_every_exported_name_resolves(package):
    import importlib

    module = importlib.import_module(package)
    for name in module.__all__:
        assert getattr(module, name) is not None, f"{package}.{name}"


def test_importing_the_package_switches_nothing_for_the_process():
    """No matplotlib backend chosen, no JAX imported, no heavy module loaded, by
    importing the package and its figure code."""
    # The raw rcParams value: reading rcParams["backend"] would itself resolve it.
    code = ("import sys, matplotlib; raw = lambda: dict.__getitem__(matplotlib.rcParams, "
            "'backend'); before = raw(); "
            "import oddehd, oddehd.figures.model, oddehd.figures.noise, oddehd.figures.from_data, "
            "oddehd.figures.verification, oddehd.stochastic.inference; "
            "from oddehd import Filament; "
            "print(raw() is before, 'jax' in sys.modules, 'matplotlib.pyplot' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True, timeout=120).stdout.split()
    assert out == ["True", "False", "False"], out
