# Regenerates every data figure of "Odd elastohydrodynamics" (Ishimoto, Moreau, Yasuda)
# from config/config.yaml.  Default target: reproduce_all.

from snakemake.utils import min_version

min_version("9.0")


configfile: "config/config.yaml"


include: "workflow/rules/common.smk"
include: "workflow/rules/normal_form.smk"
include: "workflow/rules/models.smk"
include: "workflow/rules/noise.smk"
include: "workflow/rules/verification.smk"
include: "workflow/rules/figures.smk"


rule reproduce_all:
    default_target: True
    input:
        FIGURES,
