"""The workflow's config beyond its JSON schema: finite numbers and the size of each job.

The schema checks types and ranges, but ``.nan`` passes ``exclusiveMinimum`` and
``.inf`` every bound, and no schema knows that ``n_links: 100000`` needs 1.3 TB.
:func:`check_config` runs in the Snakefile, after the schema and before any job.
No heavy imports (the Snakefile loads it on every run, a no-op included).
"""

from __future__ import annotations

import collections
import itertools
import math
import os
import warnings
from collections.abc import Mapping, Sequence
from typing import Any

from .atomic import free_bytes
from .budget import (Cost, bootstrap_cost, check, filament_cost, format_bytes, format_seconds,
                     simulation_cost)
from .errors import BudgetError, WorkWarning
from .stochastic.chunks import N_CHUNKS

__all__ = ["non_finite_keys", "config_costs", "check_config", "sweep_points", "sweep_totals",
           "read_samples"]

#: Model sections (each with a filament, a modulus and a swimming run).
MODEL_SECTIONS = ("sinusoidal", "chlamydomonas", "human_sperm")
#: Model sections with a parameter sweep (sections of ``sweeps``).
SWEEP_MODELS = ("sinusoidal", "chlamydomonas")


def sweep_points(config: Mapping[str, Any],
                 model: str) -> list[tuple[float, int, float, str]]:
    """The points of a model's sweep: ``(wavenumber_over_2pi, n_links, drag_ratio,
    hydrodynamics)``, the product of its lists in their order (no ``drag_ratio`` list:
    the model section's).  The sperm numbers are not points: they follow from one
    computation (:func:`oddehd.analysis.models.at_sperm_numbers`)."""
    grid = config["sweeps"][model]
    return list(itertools.product(grid["wavenumber_over_2pi"], grid["n_links"],
                                  grid.get("drag_ratio", [config[model]["drag_ratio"]]),
                                  grid["hydrodynamics"]))


def non_finite_keys(value: Any, key: str = "") -> list[str]:
    """Dotted keys (``noise.D_r``, ``sweeps.sinusoidal.sperm_number[2]``) of every
    NaN or infinite number in a nested mapping."""
    if isinstance(value, dict):
        return [k for name, v in value.items()
                for k in non_finite_keys(v, f"{key}.{name}" if key else str(name))]
    if isinstance(value, (list, tuple)):
        return [k for i, v in enumerate(value) for k in non_finite_keys(v, f"{key}[{i}]")]
    if isinstance(value, float) and not math.isfinite(value):
        return [key]
    return []


def _modulus(what: str, section: Mapping[str, Any], hydro: Mapping[str, Any],
             settings: Mapping[str, Any], radii: Sequence[float] | None = None) -> Cost:
    radii = settings["radii"] if radii is None else radii
    return filament_cost(what, section["n_links"], settings["n_phase"] * len(radii), hydro,
                         settings["n_nu_hat"])


def config_costs(config: Mapping[str, Any]) -> list[Cost]:
    """One :class:`oddehd.budget.Cost` per job of a validated config (defaults filled)."""
    hydro = config["hydrodynamics"]
    costs = []
    for name in MODEL_SECTIONS:
        sec = config[name]
        h = hydro.get(sec["hydrodynamics"], {})
        costs.append(_modulus(f"{name}.modulus (n_links = {sec['n_links']})", sec, h,
                              sec["modulus"]))
        swim = sec["swimming"]
        costs.append(filament_cost(f"{name}.swimming (n_links = {sec['n_links']})",
                                   sec["n_links"], 4 * swim["n_beats"] * swim["n_steps"], h))
    dk = config["human_sperm"]["dresdner_katz"]
    costs.append(_array("human_sperm.dresdner_katz", 10 * dk["n_points"] * dk["n_frames"]))
    fig14 = config["fig14"]
    for model in fig14["models"]:
        for name, radii in (("sinusoidal", fig14["sinusoidal_radii"]), ("human_sperm", [1.0])):
            costs.append(_modulus(f"fig14 ({name}, {model})", config[name],
                                  hydro.get(model, {}), fig14, radii))
    ver, sin = config["verification"], config["sinusoidal"]
    sin_h = hydro.get(sin["hydrodynamics"], {})
    em = ver["elastic_matrix"]
    costs.append(filament_cost("verification.elastic_matrix", em["n_links"], em["n_phase"],
                               sin_h))
    sf = ver["swimming_formula"]
    costs.append(filament_cost("verification.swimming_formula", sin["n_links"],
                               4 * sf["n_steps"] * len(sf["radii"]), sin_h))
    conv = ver["convergence"]
    for name in SWEEP_MODELS:  # the convergence studies are of the travelling waves
        sec = config[name]
        h = hydro.get(sec["hydrodynamics"], {})
        what = f"verification.convergence ({name}, n_links up to {max(conv['n_links'])})"
        job = [filament_cost(what, n, sec["modulus"]["n_phase"], h, conv["n_nu_hat"])
               for n in conv["n_links"]]
        job += [filament_cost(what, sec["n_links"], p, h, conv["n_nu_hat"])
                for p in conv["n_phase"]]
        costs.append(sum(job[1:], job[0]))
    sweeps = config["sweeps"]
    for name in SWEEP_MODELS:
        grid, sec = sweeps[name], config[name]
        # A job computes a block of points, one after the other: a block of the
        # heaviest of them bounds its time.
        n_points = len(sweep_points(config, name))
        size = min(sweeps["points_per_job"], n_points)
        for n in grid["n_links"]:
            for h in grid["hydrodynamics"]:
                point = _modulus(f"sweeps.{name} (a block of n_links = {n}, {h})",
                                 sec | {"n_links": n}, hydro.get(h, {}), sec["modulus"])
                costs.append(sum([point] * (size - 1), point))
        costs.append(_array(f"sweeps.{name} (the combined file)",
                            _combined_doubles(config, name, n_points)))
    noise = config["noise"]
    sim, hist = noise["simulation"], noise["histogram"]
    steps = sim["n_traj"] * (sim["t_burn"] + sim["t_run"]) / sim["dt"]
    # The main run, then each noise strength of the sweep at an eighth of n_traj (twice:
    # the multiplicative model and the literal tensor).
    steps *= 1 + 2 * len(noise["sweep"]) / 8
    costs.append(simulation_cost(
        f"noise.simulation (n_traj = {sim['n_traj']}, histogram n_q = {hist['n_q']})", steps,
        N_CHUNKS, 2, hist["n_r"], hist["n_q"]))
    fit = config["human_sperm"]["noise_fit"]
    fsim, fhist = fit["simulation"], fit["histogram"]
    steps = 1.1 * fsim["n_traj"] * fsim["n_periods"] * fsim["steps_per_period"] * len(fit["noise"])
    costs.append(simulation_cost(
        f"human_sperm.noise_fit.simulation (n_traj = {fsim['n_traj']}, histogram n_q = "
        f"{fhist['n_q']})", steps, N_CHUNKS, 1, fhist["n_r"], fhist["n_q"]))
    lc = config["limit_cycle_trajectory"]
    costs.append(_array("limit_cycle_trajectory.n_times", 2 * lc["n_times"]))
    mfd = config["human_sperm"]["modulus_from_data"]
    costs.append(bootstrap_cost(
        f"human_sperm.modulus_from_data.n_bootstrap = {mfd['n_bootstrap']} (n_draws = "
        f"{mfd['n_draws']}, n_nu_hat = {mfd['n_nu_hat']})", mfd["n_bootstrap"],
        mfd["n_nu_hat"], mfd["n_draws"]))
    return costs


def _combined_doubles(config: Mapping[str, Any], name: str, n_points: int) -> int:
    """Doubles of a sweep's combined file of ``n_points`` points: the modulus of every
    point (and its K on request)."""
    sweeps, sec = config["sweeps"], config[name]
    grid = sweeps[name]
    per_point = [len(sec["modulus"]["radii"]) * (2 * sec["modulus"]["n_nu_hat"] + (
        (n - 1) ** 2 if sweeps["elastic_matrices"] else 0)) for n in grid["n_links"]]
    return n_points // len(grid["n_links"]) * sum(per_point)


def sweep_totals(config: Mapping[str, Any]) -> tuple[float, float, float]:
    """(jobs, computing seconds, bytes of the combined files) of every sweep together."""
    jobs = seconds = size = 0.0
    for name in SWEEP_MODELS:
        sweeps, sec = config["sweeps"], config[name]
        points = sweep_points(config, name)
        size += 8.0 * _combined_doubles(config, name, len(points))
        jobs += math.ceil(len(points) / sweeps["points_per_job"]) + 1
        for (n, h), count in collections.Counter((n, h) for _, n, _, h in points).items():
            seconds += count * _modulus("", sec | {"n_links": n},
                                        config["hydrodynamics"].get(h, {}),
                                        sec["modulus"]).seconds
    return jobs, seconds, size


#: Sweeps beyond these totals are announced before the workflow plans them (their
#: dry run alone takes about 2 ms a job).
MAX_QUIET_SWEEP_JOBS = 1000
MAX_QUIET_SWEEP_SECONDS = 4 * 3600.0


def _check_sweeps(config: Mapping[str, Any]) -> None:
    """Announce a large sweep in one line (jobs, CPU time, size), before it is planned;
    refuse one whose combined files cannot fit in the free disk space."""
    jobs, seconds, size = sweep_totals(config)
    if jobs > MAX_QUIET_SWEEP_JOBS or seconds > MAX_QUIET_SWEEP_SECONDS:
        warnings.warn(f"sweeps: {jobs:.0f} jobs, about {format_seconds(seconds)} of computing "
                      f"in all and {format_bytes(size)} of combined files (the sweeps "
                      "section's lists and points_per_job)", WorkWarning, stacklevel=2)
    free = free_bytes(".")
    if size > free:
        raise BudgetError(f"sweeps: the combined files would take about {format_bytes(size)}, "
                          f"and the disk has {format_bytes(free)} free: make the sweeps "
                          "section's lists shorter")


#: Keys holding a range (low, high), dotted; low < high is checked, as the CLI does.
RANGE_KEYS = ("human_sperm.modulus_from_data.bending_rigidity_pn_um2",)


def _check_ranges(config: Mapping[str, Any]) -> None:
    for key in RANGE_KEYS:
        value = config
        for part in key.split("."):
            value = value[part]
        low, high = value
        if not low < high:
            raise ValueError(f"{key}: {list(value)} is not a range (low, high) with low < high")


def _array(what: str, n_doubles: float) -> Cost:
    """Memory of arrays of ``n_doubles`` doubles in all, with no work to speak of."""
    return Cost(what, 8.0 * n_doubles, 0.0)


def check_config(config: Mapping[str, Any], memory: float | None = None) -> None:
    """Refuse a config with a NaN or infinite number, a range whose low end is not below
    its high end, a job that cannot fit in memory or sweeps whose files cannot fit on
    the disk; warn about a job that will take very long (:func:`oddehd.budget.check`)
    and about sweeps large in all (:data:`MAX_QUIET_SWEEP_JOBS`,
    :data:`MAX_QUIET_SWEEP_SECONDS`).

    Raises
    ------
    ValueError
        Naming the keys.
    """
    bad = non_finite_keys(config)
    if bad:
        raise ValueError(f"not a finite number: {', '.join(bad)} (NaN and infinity are "
                         "not valid parameter values)")
    _check_ranges(config)
    check(config_costs(config), memory)
    _check_sweeps(config)


def read_samples(sheet: str | os.PathLike[str], schema_path: str | os.PathLike[str],
                 fig16: Mapping[str, Any] | None = None) -> dict[str, dict[str, Any]]:
    """The samples sheet (tab-separated), each row validated against its JSON schema
    (defaults filled), as ``{sample: row}``; with ``fig16`` (the config's
    ``samples.fig16``), its cell, reference and frame sample checked against the rows.

    Raises
    ------
    ValueError
        Naming the sheet, the row and the column: an unreadable sheet, a value the
        schema refuses, a sample named twice, a file that is missing or whose SHA-256
        differs, a Fig. 16 sample that is not a row of its cell.
    """
    import csv
    import hashlib
    import json
    from pathlib import Path

    import jsonschema

    path = Path(sheet)
    if not path.is_file():
        raise ValueError(f"samples.sheet: {sheet}: no such file (set samples.sheet to a "
                         "tab-separated table, or to null for no samples)")
    schema = json.loads(Path(schema_path).read_text())
    try:
        with open(path, newline="") as file:
            rows = list(csv.DictReader(file, delimiter="\t"))
    except (OSError, UnicodeDecodeError, csv.Error) as err:
        raise ValueError(f"{sheet}: not a readable tab-separated table ({err})") from None
    types = {k: [v["type"]] if isinstance(v.get("type"), str) else v.get("type", [])
             for k, v in schema["properties"].items()}
    samples = {}
    for i, raw in enumerate(rows, start=2):  # line numbers: the header is line 1
        if None in raw or any(v is None for v in raw.values()):
            raise ValueError(f"{sheet}: line {i}: not as many fields as the header's")
        row: dict[str, Any] = {}
        for key, text in raw.items():
            text = text.strip()
            if text == "":
                continue
            if {"number", "integer"} & set(types.get(key, [])):
                try:
                    row[key] = int(text) if "integer" in types[key] else float(text)
                except ValueError:
                    raise ValueError(f"{sheet}: line {i}: {key}: {text!r} is not a number"
                                     ) from None
                if not math.isfinite(row[key]):
                    raise ValueError(f"{sheet}: line {i}: {key}: {text} is not finite")
            else:
                row[key] = text
        try:
            jsonschema.validate(row, schema)
        except jsonschema.ValidationError as err:
            where = ".".join(str(p) for p in err.absolute_path) or "row"
            raise ValueError(f"{sheet}: line {i}: {where}: {err.message}") from None
        for key, spec in schema["properties"].items():
            row.setdefault(key, spec.get("default"))
        if row["sample"] in samples:
            raise ValueError(f"{sheet}: line {i}: sample {row['sample']!r} is named twice")
        data = Path(row["file"])
        if not data.is_file():
            raise ValueError(f"{sheet}: line {i} ({row['sample']}): file {row['file']}: "
                             f"{'not a regular file' if data.exists() else 'no such file'}")
        if row["sha256"]:
            actual = hashlib.sha256(data.read_bytes()).hexdigest()
            if actual != row["sha256"].lower():
                raise ValueError(f"{sheet}: line {i} ({row['sample']}): {row['file']}: "
                                 f"SHA-256 {actual} does not match the sheet's {row['sha256']}"
                                 " (restore the file, or correct or empty its sha256)")
        samples[row["sample"]] = row
    if fig16 is not None:
        members = [name for name, row in samples.items() if row["cell"] == fig16["cell"]]
        if not members:
            raise ValueError(f"samples.fig16.cell: no row of {sheet} is of cell "
                             f"{fig16['cell']!r} (cells: "
                             f"{sorted({r['cell'] for r in samples.values()})})")
        for key in ("reference", "frame_sample"):
            if fig16[key] not in members:
                raise ValueError(f"samples.fig16.{key}: {fig16[key]!r} is not a sample of cell "
                                 f"{fig16['cell']!r} in {sheet} ({members})")
    return samples
