from snakemake.utils import validate

# Refuse a bad config before any job runs; fills in the schema's defaults.
validate(config, "../schemas/config.schema.yaml")

# Models built from a travelling-wave waveform (the PCA input is generated).
TRAVELLING_WAVE_MODELS = ["sinusoidal"]
# Paper figure -> files it is made of.
FIGURE_FILES = {
    "fig5": expand("figures/fig5_limit_cycle.{ext}", ext=["pdf", "png"]),
    "fig6": expand("figures/fig6_sinusoidal.{ext}", ext=["pdf", "png"]),
}
FIGURES = [path for paths in FIGURE_FILES.values() for path in paths]


wildcard_constraints:
    model="|".join(TRAVELLING_WAVE_MODELS),


def filament_params(model):
    """Filament parameters of a model section, passed explicitly to the scripts."""
    section = config[model]
    return {key: section[key] for key in ("n_links", "sperm_number", "drag_ratio")}
