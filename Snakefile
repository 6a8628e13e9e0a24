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
include: "workflow/rules/sweeps.smk"
include: "workflow/rules/hydrodynamics.smk"
include: "workflow/rules/samples.smk"
include: "workflow/rules/swimming.smk"
include: "workflow/rules/figures.smk"


write_digest_memo(CODE_MEMO_FILE, CODE_MEMO)


rule reproduce_all:
    default_target: True
    input:
        FIGURES,
        RESULTS,
    localrule: True
