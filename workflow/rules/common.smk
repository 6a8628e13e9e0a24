import functools
import hashlib
import re
import warnings
from pathlib import Path

from snakemake.exceptions import WorkflowError
from snakemake.logging import logger
from snakemake.utils import validate

from oddehd.config_checks import (
    MODEL_SECTIONS,
    SWEEP_MODELS,
    check_config,
    read_samples,
    sweep_points,
)
from oddehd.analysis.config import FILAMENT_KEYS
from oddehd.provenance import code_digests, read_digest_memo, write_digest_memo


def _graceful_stop_without_lock():
    """Snakemake 9's SIGTERM handler (``JobScheduler.exit_gracefully``) takes the
    scheduler's lock, a ``threading.Lock``, in the main thread, where Python runs signal
    handlers: a SIGTERM that arrives while that thread holds the lock (as it does after
    each job, in ``_finish_jobs``) deadlocks the run, which then never ends (4 of 6
    SIGTERMs sent as a job finished, at 9.27.1; README, Stopping).  The handler here
    records the request as Snakemake's does, without the lock and without waking the
    scheduler: the scheduler reads it when a running job ends (the group's jobs end at
    the same signal), then stops as it would have.  Left alone where the scheduler does
    not look as it did (another Snakemake)."""
    from snakemake.scheduling.job_scheduler import JobScheduler

    original = getattr(JobScheduler, "exit_gracefully", None)
    if original is None or getattr(original, "oddehd", False):
        return

    def exit_gracefully(self, *args):
        self._user_kill = "graceful"

    exit_gracefully.oddehd = True
    JobScheduler.exit_gracefully = exit_gracefully


_graceful_stop_without_lock()


# Refuse a bad config before any job runs; fills in the schema's defaults.  Then what
# the schema cannot see: NaN or infinite numbers, jobs too large for the machine's
# memory (refused), jobs that will take very long (a warning).
validate(config, "../schemas/config.schema.json")
with warnings.catch_warnings(record=True) as caught:
    warnings.simplefilter("always")
    try:
        check_config(config)
    except ValueError as err:
        raise WorkflowError(f"config: {err}") from None
for warning in caught:
    logger.warning(f"config: warning: {warning.message}")

SCRIPTS = Path(workflow.current_basedir).parent / "scripts"
# Parsed code, kept between runs (checked against each file's SHA-256); saved at the
# end of the Snakefile.
CODE_MEMO_FILE = Path(".snakemake/oddehd/code_digests.json")
CODE_MEMO = read_digest_memo(CODE_MEMO_FILE)


def code(script):
    """Digests of a workflow script and of every oddehd module it imports, directly or
    through other modules (oddehd.provenance.code_digests).  Passed as the parameter
    'code' of each rule, so that a change of that code (not of its comments or
    docstrings) reruns the jobs that run it."""
    return code_digests(SCRIPTS / f"{script}.py", memo=CODE_MEMO)


def checked_data(section, name, key="data"):
    """``section['<key>_path']`` after checking that it is a file and its SHA-256 against
    ``<key>_sha256`` (null skips the checksum).  Always, before any job: in a built
    directory Snakemake would not look at the input of up-to-date jobs."""
    path, expected = section[f"{key}_path"], section[f"{key}_sha256"]
    if path and not Path(path).is_file():
        what = "a directory" if Path(path).is_dir() else "not a regular file"
        problem = what if Path(path).exists() else "no such file"
        raise WorkflowError(
            f"{name}.{key}_path: {path}: {problem} (set {name}.{key}_path to the data "
            "file, or to null to leave it out)"
        )
    if path and expected:
        actual = hashlib.sha256(Path(path).read_bytes()).hexdigest()
        if actual != expected.lower():
            raise WorkflowError(
                f"{path}: SHA-256 {actual} does not match {name}.{key}_sha256 = {expected}; "
                "the file is not the one the config names (restore it, or set "
                f"{name}.{key}_sha256 to the new file's checksum, or to null)"
            )
    return path


HUMAN_SPERM_DATA = checked_data(config["human_sperm"], "human_sperm")
SWIMMING_3D = config["human_sperm"]["swimming_3d"]
SWIMMING_3D_LAB = checked_data(SWIMMING_3D, "human_sperm.swimming_3d", "lab")

# The samples sheet: each row checked (schema, file, SHA-256) before any job runs.
try:
    SAMPLES = (
        read_samples(
            config["samples"]["sheet"],
            Path(workflow.current_basedir).parent / "schemas" / "samples.schema.json",
            config["samples"]["fig16"],
        )
        if config["samples"]["sheet"]
        else {}
    )
except ValueError as err:
    raise WorkflowError(str(err)) from None
FIG16_SAMPLES = [
    s for s, row in SAMPLES.items() if row["cell"] == config["samples"]["fig16"]["cell"]
]

# Models whose PCA input is a generated travelling wave (each has a sweep).
TRAVELLING_WAVE_MODELS = list(SWEEP_MODELS)

# Named hydrodynamic models; every reference to one must name an entry.
HYDRO = config["hydrodynamics"]
for where, names in [
    *[(f"{m}.hydrodynamics", [config[m]["hydrodynamics"]]) for m in MODEL_SECTIONS],
    ("fig14.models", config["fig14"]["models"]),
    *[
        (f"sweeps.{m}.hydrodynamics", config["sweeps"][m]["hydrodynamics"])
        for m in TRAVELLING_WAVE_MODELS
    ],
]:
    for name in names:
        if name not in HYDRO:
            raise WorkflowError(
                f"{where}: no hydrodynamic model {name!r} in the hydrodynamics section "
                f"(defined: {sorted(HYDRO)})"
            )

# Human sperm: the model waveform always, the measured data when a path is set.
HUMAN_SPERM_SOURCES = ["model"] + (["data"] if HUMAN_SPERM_DATA else [])
MODELS = TRAVELLING_WAVE_MODELS + [f"human_sperm/{s}" for s in HUMAN_SPERM_SOURCES]

# Figures of waveforms + modulus: figure stem -> model, and a line for the figure.
PUBLIC_DATA_NOTE = (
    "public CC0 data (Gadelha lab, 3-D head-fixed centreline), not the paper's data"
)
MODEL_FIGURES = {
    "fig6_sinusoidal": "sinusoidal",
    "fig7_chlamydomonas": "chlamydomonas",
    "fig8_human_sperm_model": "human_sperm/model",
}
FIGURE_NOTES = {"fig8_human_sperm_model": "Dresdner-Katz model waveform"}
if "data" in HUMAN_SPERM_SOURCES:
    MODEL_FIGURES["fig8_human_sperm_data"] = "human_sperm/data"
    FIGURE_NOTES["fig8_human_sperm_data"] = PUBLIC_DATA_NOTE


def figure_files(*stems):
    return expand("figures/{stem}.{ext}", stem=stems, ext=["pdf", "png"])


# Per-figure targets (rules fig2 ... fig12) -> files.
FIGURE_FILES = {
    "fig5": figure_files("fig5_limit_cycle"),
    "fig6": figure_files("fig6_sinusoidal"),
    "fig7": figure_files("fig7_chlamydomonas"),
    "fig8": figure_files(*(s for s in MODEL_FIGURES if s.startswith("fig8"))),
    "fig2": (
        figure_files("fig2_human_sperm_pca") if "data" in HUMAN_SPERM_SOURCES else []
    ),
    "fig9": figure_files("fig9_noise"),
    "fig10": figure_files("fig10_noise_moments"),
    "fig3": figure_files("fig3_elastic_matrix"),
    "fig11": figure_files("fig11_swimming_formula"),
    "fig12": figure_files("fig12_convergence"),
    "fig14": figure_files("fig14_hydrodynamics"),
    "fig13": (
        figure_files("fig13_noise_from_data") if "data" in HUMAN_SPERM_SOURCES else []
    ),
    "fig15": (
        figure_files("fig15_odd_modulus_from_data")
        if "data" in HUMAN_SPERM_SOURCES
        else []
    ),
    "sweeps": figure_files("sweep_sinusoidal"),
    "fig16": figure_files("fig16_one_cell") if FIG16_SAMPLES else [],
    "fig17": (
        figure_files("fig17_swimming_3d") if "data" in HUMAN_SPERM_SOURCES else []
    ),
}
FIGURES = [path for paths in FIGURE_FILES.values() for path in paths]


wildcard_constraints:
    model="|".join(re.escape(m) for m in MODELS),
    figure="|".join(MODEL_FIGURES),
    sample="|".join(re.escape(s) for s in SAMPLES) or "(?!)",


def section(model):
    """Config section of a model ('human_sperm/data' -> config['human_sperm']), with
    its hydrodynamic model's settings as ``resistance`` (``hydrodynamics`` stays its
    name)."""
    sec = config[model.split("/")[0]]
    return sec | {"resistance": HYDRO[sec["hydrodynamics"]]}


def filament_params(model, hydrodynamics=None):
    """Filament settings of a model (optionally with another hydrodynamic model, by
    name), passed explicitly to the scripts."""
    params = {key: section(model)[key] for key in FILAMENT_KEYS}
    if hydrodynamics is not None:
        params["resistance"] = HYDRO[hydrodynamics]
    return params


# Waveforms of Fig. 14 and the radii (in units of the limit cycle) drawn for each.
FIG14_WAVEFORMS = {
    "sinusoidal": config["fig14"]["sinusoidal_radii"],
    "human_sperm/model": [1.0],
}


def fig14_modulus(model):
    """Modulus settings of a Fig. 14 waveform."""
    settings = config["fig14"]
    return {
        "radii": FIG14_WAVEFORMS[model],
        "n_phase": settings["n_phase"],
        "nu_hat_max_over_2pi": settings["nu_hat_max_over_2pi"],
        "n_nu_hat": settings["n_nu_hat"],
        "min_phase_fraction": settings["min_phase_fraction"],
    }


@functools.cache
def sweep_blocks(model):
    """A model's sweep points (oddehd.config_checks.sweep_points) in blocks of
    sweeps.points_per_job (one job each)."""
    points, size = sweep_points(config, model), config["sweeps"]["points_per_job"]
    return [points[i : i + size] for i in range(0, len(points), size)]


def sweep_block(model, b):
    """The points of block ``b`` of a model's sweep."""
    blocks = sweep_blocks(model)
    if int(b) >= len(blocks):
        raise WorkflowError(
            f"results/sweeps/{model}/block{b}.nc: the sweep has blocks 0 to "
            f"{len(blocks) - 1} (sweeps.points_per_job = "
            f"{config['sweeps']['points_per_job']})"
        )
    return blocks[int(b)]


def sweep_block_files(model):
    return [
        f"results/sweeps/{model}/block{b}.nc" for b in range(len(sweep_blocks(model)))
    ]


def sweep_base(model):
    """A model's section without the values a sweep replaces (so that changing them in
    the section does not rerun the sweep)."""
    base = {
        k: v
        for k, v in section(model).items()
        if k
        not in ("sperm_number", "n_links", "drag_ratio", "hydrodynamics", "resistance")
    }
    base["waveform"] = {
        k: v for k, v in base["waveform"].items() if k != "wavenumber_over_2pi"
    }
    return base


def sample_data(name):
    """A row's reading settings: human_sperm.data with the row's own."""
    row = SAMPLES[name]
    return config["human_sperm"]["data"] | {
        "frame_rate": row["frame_rate"],
        "cell": row["mat_cell"],
        "frame": row["frame"],
        "denoise": row["denoise"],
    }


def sample_settings(name):
    """A row's fit and modulus settings: human_sperm.modulus_from_data with the row's own."""
    row = SAMPLES[name]
    return config["human_sperm"]["modulus_from_data"] | {
        k: row[k] for k in ("viscosity_pa_s", "noise", "estimator")
    }


def shares_fig15(name):
    """Whether a row is the human sperm record of Fig. 15 with Fig. 15's settings: its
    modulus is that job's, not computed twice."""
    same_file = (
        HUMAN_SPERM_DATA
        and Path(SAMPLES[name]["file"]).resolve() == Path(HUMAN_SPERM_DATA).resolve()
    )
    return bool(
        same_file
        and sample_data(name) == config["human_sperm"]["data"]
        and sample_settings(name) == config["human_sperm"]["modulus_from_data"]
    )


SHARED_SAMPLES = [s for s in SAMPLES if shares_fig15(s)]
OWN_SAMPLES = [s for s in SAMPLES if s not in SHARED_SAMPLES]


def model_results(model):
    return expand(
        "results/{model}/{name}.nc",
        model=model,
        name=["waveform", "shape_basis", "modulus", "swimming"],
    )


def sample_results(samples):
    return expand(
        "results/samples/{sample}/{name}.nc",
        sample=samples,
        name=["record", "modulus_from_data"],
    )


# The NetCDF deliverables behind each target (the figures' data, and the data of
# those data): targets too, so that a missing one is rebuilt by the plain command
# (Snakemake does not rebuild a missing intermediate whose products are up to date).
# tests/workflow/test_workflow.py checks that every NetCDF file a target's jobs write
# is listed here.
DATA = "data" in HUMAN_SPERM_SOURCES
RESULT_FILES = {
    "fig5": ["results/normal_form/trajectory.nc"],
    "fig6": model_results("sinusoidal"),
    "fig7": model_results("chlamydomonas"),
    "fig8": model_results([f"human_sperm/{s}" for s in HUMAN_SPERM_SOURCES]),
    "fig2": model_results("human_sperm/data")[:2] if DATA else [],
    "fig9": expand("results/noise/{noise}.nc", noise=["multiplicative", "additive"]),
    "fig3": ["results/verification/elastic_matrix.nc"],
    "fig11": ["results/verification/swimming_formula.nc"],
    "fig12": expand(
        "results/verification/convergence_{model}.nc", model=TRAVELLING_WAVE_MODELS
    ),
    "fig14": [
        "results/hydrodynamics/sinusoidal.nc",
        "results/hydrodynamics/human_sperm/model.nc",
    ],
    "fig13": (
        model_results("human_sperm/data")[:2]
        + ["results/human_sperm/data/noise_fit.nc"]
        if DATA
        else []
    ),
    "fig15": ["results/human_sperm/data/modulus_from_data.nc"] if DATA else [],
    "fig16": (
        ["results/samples/one_cell.nc"] + sample_results(FIG16_SAMPLES)
        if FIG16_SAMPLES
        else []
    ),
    "sweeps": [
        path
        for model in TRAVELLING_WAVE_MODELS
        for path in [f"results/sweeps/{model}.nc", *sweep_block_files(model)]
    ],
}
RESULT_FILES["fig17"] = ["results/human_sperm/data/swimming_3d.nc"] if DATA else []
RESULT_FILES["fig10"] = RESULT_FILES["fig9"]
# Every row of the samples sheet, not only Fig. 16's cell.
RESULTS = sorted(
    {path for paths in RESULT_FILES.values() for path in paths}
    | set(sample_results(list(SAMPLES)))
)
