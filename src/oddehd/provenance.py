"""CF and provenance attributes for every dataset the project writes."""

from __future__ import annotations

import ast
import hashlib
import json
import os
import subprocess
from collections.abc import Iterable, Iterator
from importlib import metadata
from pathlib import Path
from typing import TYPE_CHECKING, Any

from .atomic import atomic_write

if TYPE_CHECKING:  # not imported: the Snakefile uses this module
    import xarray as xr

#: This package's name and folder (the copy that is imported, editable or installed).
PACKAGE = __package__ or "oddehd"
PACKAGE_DIR = Path(__file__).resolve().parent

#: Packages whose versions are recorded in every output file.
RECORDED_PACKAGES = ("oddehd", "numpy", "scipy", "xarray", "netCDF4", "matplotlib")


def canonical_json(params: Any) -> str:
    """Deterministic JSON text of a parameter mapping (sorted keys)."""
    return json.dumps(params, sort_keys=True, separators=(",", ":"), default=float)


def parameter_hash(params: Any) -> str:
    """SHA-256 of :func:`canonical_json`, identifying a parameter set."""
    return hashlib.sha256(canonical_json(params).encode()).hexdigest()


def package_versions(packages: Iterable[str] = RECORDED_PACKAGES) -> dict[str, str]:
    """Installed versions, ``"not installed"`` where a package is missing."""
    versions = {}
    for name in packages:
        try:
            versions[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            versions[name] = "not installed"
    return versions


def git_commit(path: str | os.PathLike[str] = ".") -> str:
    """Commit of the git checkout containing ``path``, or ``"unknown"``."""
    try:
        out = subprocess.run(
            ["git", "-C", str(Path(path)), "rev-parse", "HEAD"],
            capture_output=True, text=True, check=True, timeout=10,
        )
    except (OSError, subprocess.SubprocessError):
        return "unknown"
    return out.stdout.strip() or "unknown"


def _module_file(module: str, package_dir: str | os.PathLike[str]) -> Path | None:
    """File of ``package.sub.module`` inside ``package_dir``, or None if it is not one."""
    base = os.path.join(package_dir, *module.split(".")[1:])
    for path in (base + ".py", os.path.join(base, "__init__.py")):
        if os.path.isfile(path):
            return Path(path)
    return None


def _imported_modules(tree: ast.AST, module: str | None, package: str,
                      is_package: bool = False) -> Iterator[str]:
    """Modules of ``package`` named by every import statement of ``tree`` (any depth);
    ``is_package``: ``tree`` is the ``__init__`` of ``module`` (relative imports then
    start from ``module`` itself)."""
    if is_package:
        assert module is not None  # an __init__ is always a module of the package
        parent = module.split(".")
    else:
        parent = module.split(".")[:-1] if module else []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            yield from (a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = parent[:len(parent) - node.level + 1]
                name = ".".join(base + ([node.module] if node.module else []))
            else:
                name = node.module or ""
            if name.split(".")[0] != package:
                continue
            yield name
            yield from (f"{name}.{a.name}" for a in node.names)  # submodules


def _code_digest(tree: ast.AST) -> str:
    """SHA-256 of a module's syntax tree without docstrings: comments, formatting and
    documentation do not count, every statement that runs does."""
    for node in ast.walk(tree):
        if isinstance(node, (ast.Module, ast.ClassDef, ast.FunctionDef, ast.AsyncFunctionDef)):
            body = node.body
            first = body[0] if body else None
            if (isinstance(first, ast.Expr) and isinstance(first.value, ast.Constant)
                    and isinstance(first.value.value, str)):
                node.body = body[1:] or [ast.Pass()]
    return hashlib.sha256(ast.dump(tree).encode()).hexdigest()[:16]


def _module_info(path: Path, module: str | None, package: str,
                 memo: dict[str, Any]) -> tuple[str, tuple[str, ...]]:
    """(digest, imported module names) of one file, memoised in ``memo`` with the
    SHA-256 of the bytes it was computed from (an edited file is parsed again)."""
    source = Path(path).read_bytes()
    sha = hashlib.sha256(source).hexdigest()
    key = f"{Path(path).resolve()} {module} {package}"
    entry = memo.get(key)
    if entry is None or entry[0] != sha:
        tree = ast.parse(source, filename=str(path))
        names = _imported_modules(tree, module, package, Path(path).name == "__init__.py")
        entry = memo[key] = [sha, _code_digest(tree), list(names)]
    return entry[1], tuple(entry[2])


def code_digests(script: str | os.PathLike[str], package_dir: str | os.PathLike[str] = PACKAGE_DIR,
                 package: str = PACKAGE, memo: dict[str, Any] | None = None) -> dict[str, str]:
    """Digest of a script and of every module of the package it runs.

    The import closure is static: every ``import`` of the script and, in turn, of
    each module it reaches (also imports inside functions) that names a module of
    ``package``, with the ``__init__`` of every package above it (they run first);
    the package's ``__init__`` always runs.  The package ``__init__`` files export
    their names lazily (by name, not by ``import`` statements), so that a job depends
    on the modules it uses, not on a whole subpackage.  Used by the workflow as
    a parameter of each rule, so that a change of the code a job runs reruns it,
    and recorded in every output file.

    Parameters
    ----------
    script : str or pathlib.Path
        A Python file (a workflow script, or a module of the package).
    package_dir : str or pathlib.Path
        Folder of the package as imported (default: this package).
    package : str
    memo : dict, optional
        Parsed files with the SHA-256 of their content, read and updated in place
        (:func:`read_digest_memo` and :func:`write_digest_memo` keep it in a file
        between runs).

    Returns
    -------
    dict
        ``{"script": digest, "<package>/<module>.py": digest, ...}``, sorted.
    """
    package_dir, script = Path(package_dir), Path(script)
    memo = {} if memo is None else memo
    digests, seen = {}, {package}
    pending = [(None, script), (package, package_dir / "__init__.py")]
    while pending:
        module, path = pending.pop()
        key = "script" if path == script else \
            f"{package}/{path.relative_to(package_dir).as_posix()}"
        digests[key], names = _module_info(path, module, package, memo)
        # A module's packages run before it: oddehd.filament.elasticity brings in
        # oddehd.filament (its __init__).
        prefixes = [prefix for name in names
                    for prefix in (".".join(name.split(".")[:k])
                                   for k in range(2, name.count(".") + 2))]
        new = [name for name in dict.fromkeys(prefixes) if name not in seen]
        seen.update(new)  # each name is looked up once (most are not modules)
        pending += [(name, found) for name in new
                    if (found := _module_file(name, package_dir)) is not None]
    return dict(sorted(digests.items()))


def read_digest_memo(path: str | os.PathLike[str]) -> dict[str, Any]:
    """The memo of :func:`code_digests` saved in ``path`` (empty if it is missing or
    unreadable: it is only a cache)."""
    try:
        with open(path) as f:
            memo = json.load(f)
    except (OSError, ValueError):
        return {}
    return memo if isinstance(memo, dict) else {}


def write_digest_memo(path: str | os.PathLike[str], memo: dict[str, Any]) -> None:
    """Save ``memo`` to ``path`` atomically, unless the file already holds it."""
    path = Path(path)
    if read_digest_memo(path) == memo:
        return
    with atomic_write(path) as tmp, open(tmp, "w") as f:
        json.dump(memo, f, indent=0, sort_keys=True)


def with_provenance(ds: xr.Dataset, params: Any, title: str, commit: str = "unknown",
                    code: dict[str, str] | None = None) -> xr.Dataset:
    """Copy of ``ds`` with CF-1.8 global attributes and the parameters used.

    Parameters
    ----------
    ds : xarray.Dataset
    params : dict
        Every parameter that determined ``ds`` (JSON-serialisable).
    title : str
        What the dataset holds.
    commit : str
        Git commit of the code that produced it.
    code : dict, optional
        :func:`code_digests` of the code that ran (attribute ``code_sha256``).

    Returns
    -------
    xarray.Dataset
    """
    attrs = {
        "Conventions": "CF-1.8",
        "title": title,
        "institution": "oddehd",
        "source": "oddehd (odd elastohydrodynamics reference implementation)",
        "references": "Ishimoto, Moreau & Yasuda, Odd elastohydrodynamics: non-reciprocal "
        "living material in a viscous fluid",
        "parameters": canonical_json(params),
        "parameters_sha256": parameter_hash(params),
        "git_commit": commit,
    }
    if code is not None:
        attrs["code_sha256"] = canonical_json(code)
    attrs |= {f"version_{k}": v for k, v in package_versions().items()}
    out = ds.copy()
    out.attrs = dict(ds.attrs) | attrs
    return out
