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
include: "workflow/rules/figures.smk"


write_digest_memo(CODE_MEMO_FILE, CODE_MEMO)


# On a cluster, plots and target rules run on the submitting node.
localrules:
    reproduce_all,
    plot_fig2,
    plot_fig13,
    plot_fig14,
    plot_fig5,
    plot_model_figure,
    plot_noise,
    plot_verification,
    plot_sweep,
    plot_fig15,
    plot_fig16,
    one_cell,
    fig2,
    fig3,
    fig5,
    fig6,
    fig7,
    fig8,
    fig9,
    fig10,
    fig11,
    fig12,
    fig13,
    fig14,
    fig15,
    fig16,
    sweeps,


rule reproduce_all:
    default_target: True
    input:
        FIGURES,
        RESULTS,
