"""CF and provenance attributes for every dataset the project writes."""

from __future__ import annotations

import hashlib
import json
import subprocess
from importlib import metadata
from pathlib import Path

#: Packages whose versions are recorded in every output file.
RECORDED_PACKAGES = ("oddehd", "numpy", "scipy", "xarray", "netCDF4", "matplotlib")


def canonical_json(params):
    """Deterministic JSON text of a parameter mapping (sorted keys)."""
    return json.dumps(params, sort_keys=True, separators=(",", ":"), default=float)


def parameter_hash(params):
    """SHA-256 of :func:`canonical_json`, identifying a parameter set."""
    return hashlib.sha256(canonical_json(params).encode()).hexdigest()


def package_versions(packages=RECORDED_PACKAGES):
    """Installed versions, ``"not installed"`` where a package is missing."""
    versions = {}
    for name in packages:
        try:
            versions[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            versions[name] = "not installed"
    return versions


def git_commit(path="."):
    """Commit of the git checkout containing ``path``, or ``"unknown"``."""
    try:
        out = subprocess.run(
            ["git", "-C", str(Path(path)), "rev-parse", "HEAD"],
            capture_output=True, text=True, check=True, timeout=10,
        )
    except (OSError, subprocess.SubprocessError):
        return "unknown"
    return out.stdout.strip() or "unknown"


def with_provenance(ds, params, title, commit="unknown"):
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
    attrs |= {f"version_{k}": v for k, v in package_versions().items()}
    out = ds.copy()
    out.attrs = dict(ds.attrs) | attrs
    return out
