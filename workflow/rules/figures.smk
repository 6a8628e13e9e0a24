rule plot_fig5:
    input:
        trajectory="results/normal_form/trajectory.nc",
    output:
        pdf="figures/fig5_limit_cycle.pdf",
        png=report(
            "figures/fig5_limit_cycle.png",
            caption="../report/fig5_limit_cycle.rst",
            category="Figures",
        ),
    log:
        "logs/figures/fig5_limit_cycle.log",
    benchmark:
        "logs/benchmarks/figures/fig5_limit_cycle.tsv"
    localrule: True  # on a cluster, on the submitting node: a few seconds
    conda:
        "../envs/oddehd.yaml"
    params:
        code=code("plot_fig5"),
        dpi=config["plotting"]["dpi"],
    message:
        "Fig. 5 inset"
    script:
        "../scripts/plot_fig5.py"


rule plot_model_figure:
    input:
        modulus=lambda w: f"results/{MODEL_FIGURES[w.figure]}/modulus.nc",
        swimming=lambda w: f"results/{MODEL_FIGURES[w.figure]}/swimming.nc",
    output:
        pdf="figures/{figure}.pdf",
        png=report(
            "figures/{figure}.png",
            caption="../report/model_figure.rst",
            category="Figures",
        ),
    log:
        "logs/figures/{figure}.log",
    benchmark:
        "logs/benchmarks/figures/{figure}.tsv"
    localrule: True  # on a cluster, on the submitting node: a few seconds
    conda:
        "../envs/oddehd.yaml"
    params:
        code=code("plot_model_figure"),
        dpi=config["plotting"]["dpi"],
        note=lambda w: FIGURE_NOTES.get(w.figure, ""),
    message:
        "{wildcards.figure}: waveforms and odd-bending modulus"
    script:
        "../scripts/plot_model_figure.py"


rule plot_fig2:
    input:
        basis="results/human_sperm/data/shape_basis.nc",
    output:
        pdf="figures/fig2_human_sperm_pca.pdf",
        png=report(
            "figures/fig2_human_sperm_pca.png",
            caption="../report/fig2_human_sperm_pca.rst",
            category="Figures",
        ),
    log:
        "logs/figures/fig2_human_sperm_pca.log",
    benchmark:
        "logs/benchmarks/figures/fig2_human_sperm_pca.tsv"
    localrule: True  # on a cluster, on the submitting node: a few seconds
    conda:
        "../envs/oddehd.yaml"
    params:
        code=code("plot_fig2"),
        dpi=config["plotting"]["dpi"],
        note=PUBLIC_DATA_NOTE,
    message:
        "Fig. 2 (a, b): PCA of the human sperm data"
    script:
        "../scripts/plot_fig2.py"


rule plot_fig13:
    input:
        fit="results/human_sperm/data/noise_fit.nc",
    output:
        pdf="figures/fig13_noise_from_data.pdf",
        png=report(
            "figures/fig13_noise_from_data.png",
            caption="../report/fig13_noise_from_data.rst",
            category="Figures",
        ),
    log:
        "logs/figures/fig13_noise_from_data.log",
    benchmark:
        "logs/benchmarks/figures/fig13_noise_from_data.tsv"
    localrule: True  # on a cluster, on the submitting node: a few seconds
    conda:
        "../envs/oddehd.yaml"
    params:
        code=code("plot_fig13"),
        dpi=config["plotting"]["dpi"],
        note=PUBLIC_DATA_NOTE,
    message:
        "Fig. 13: the noisy limit cycle inferred from the human sperm data"
    script:
        "../scripts/plot_fig13.py"


rule plot_fig15:
    input:
        modulus="results/human_sperm/data/modulus_from_data.nc",
    output:
        pdf="figures/fig15_odd_modulus_from_data.pdf",
        png=report(
            "figures/fig15_odd_modulus_from_data.png",
            caption="../report/fig15_odd_modulus_from_data.rst",
            category="Figures",
        ),
    log:
        "logs/figures/fig15_odd_modulus_from_data.log",
    benchmark:
        "logs/benchmarks/figures/fig15_odd_modulus_from_data.tsv"
    localrule: True  # on a cluster, on the submitting node: a few seconds
    conda:
        "../envs/oddehd.yaml"
    params:
        code=code("plot_fig15"),
        dpi=config["plotting"]["dpi"],
        note=PUBLIC_DATA_NOTE,
    message:
        "Fig. 15: the odd-bending modulus of the human sperm data from the record alone"
    script:
        "../scripts/plot_fig15.py"


rule plot_fig16:
    input:
        table="results/samples/one_cell.nc",
    output:
        pdf="figures/fig16_one_cell.pdf",
        png=report(
            "figures/fig16_one_cell.png",
            caption="../report/fig16_one_cell.rst",
            category="Figures",
        ),
    log:
        "logs/figures/fig16_one_cell.log",
    benchmark:
        "logs/benchmarks/figures/fig16_one_cell.tsv"
    localrule: True  # on a cluster, on the submitting node: a few seconds
    conda:
        "../envs/oddehd.yaml"
    params:
        code=code("plot_fig16"),
        dpi=config["plotting"]["dpi"],
        note=(
            f"cell {config['samples']['fig16']['cell']}: public CC0 data (Gadelha lab), "
            "head-fixed and laboratory frame, raw and smoothed; not the paper's data"
        ),
    message:
        "Fig. 16: one cell, its records side by side"
    script:
        "../scripts/plot_fig16.py"


rule plot_fig17:
    input:
        swimming="results/human_sperm/data/swimming_3d.nc",
    output:
        pdf="figures/fig17_swimming_3d.pdf",
        png=report(
            "figures/fig17_swimming_3d.png",
            caption="../report/fig17_swimming_3d.rst",
            category="Figures",
        ),
    log:
        "logs/figures/fig17_swimming_3d.log",
    benchmark:
        "logs/benchmarks/figures/fig17_swimming_3d.tsv"
    localrule: True  # on a cluster, on the submitting node: a few seconds
    conda:
        "../envs/oddehd.yaml"
    params:
        code=code("plot_fig17"),
        dpi=config["plotting"]["dpi"],
        note=PUBLIC_DATA_NOTE,
    message:
        "Fig. 17: the human sperm cell's swimming in 3-D, predicted and measured"
    script:
        "../scripts/plot_fig17.py"


rule plot_fig14:
    input:
        sinusoidal="results/hydrodynamics/sinusoidal.nc",
        sperm="results/hydrodynamics/human_sperm/model.nc",
    output:
        pdf="figures/fig14_hydrodynamics.pdf",
        png=report(
            "figures/fig14_hydrodynamics.png",
            caption="../report/fig14_hydrodynamics.rst",
            category="Figures",
        ),
    log:
        "logs/figures/fig14_hydrodynamics.log",
    benchmark:
        "logs/benchmarks/figures/fig14_hydrodynamics.tsv"
    localrule: True  # on a cluster, on the submitting node: a few seconds
    conda:
        "../envs/oddehd.yaml"
    params:
        code=code("plot_fig14"),
        dpi=config["plotting"]["dpi"],
    message:
        "Fig. 14: the modulus under four hydrodynamic models"
    script:
        "../scripts/plot_fig14.py"


rule plot_noise:
    input:
        multiplicative="results/noise/multiplicative.nc",
        additive="results/noise/additive.nc",
    output:
        fig9_pdf="figures/fig9_noise.pdf",
        fig9_png=report(
            "figures/fig9_noise.png",
            caption="../report/fig9_noise.rst",
            category="Figures",
        ),
        fig10_pdf="figures/fig10_noise_moments.pdf",
        fig10_png=report(
            "figures/fig10_noise_moments.png",
            caption="../report/fig10_noise_moments.rst",
            category="Figures",
        ),
    log:
        "logs/figures/noise.log",
    benchmark:
        "logs/benchmarks/figures/noise.tsv"
    localrule: True  # on a cluster, on the submitting node: a few seconds
    conda:
        "../envs/oddehd.yaml"
    params:
        code=code("plot_noise"),
        dpi=config["plotting"]["dpi"],
    message:
        "Figs 9 and 10: noisy limit cycle"
    script:
        "../scripts/plot_noise.py"


rule plot_verification:
    input:
        matrix="results/verification/elastic_matrix.nc",
        formula="results/verification/swimming_formula.nc",
        convergence_sinusoidal="results/verification/convergence_sinusoidal.nc",
        convergence_chlamydomonas="results/verification/convergence_chlamydomonas.nc",
    output:
        fig3_pdf="figures/fig3_elastic_matrix.pdf",
        fig3_png=report(
            "figures/fig3_elastic_matrix.png",
            caption="../report/fig3_elastic_matrix.rst",
            category="Figures",
        ),
        fig11_pdf="figures/fig11_swimming_formula.pdf",
        fig11_png=report(
            "figures/fig11_swimming_formula.png",
            caption="../report/fig11_swimming_formula.rst",
            category="Figures",
        ),
        fig12_pdf="figures/fig12_convergence.pdf",
        fig12_png=report(
            "figures/fig12_convergence.png",
            caption="../report/fig12_convergence.rst",
            category="Figures",
        ),
    log:
        "logs/figures/verification.log",
    benchmark:
        "logs/benchmarks/figures/verification.tsv"
    localrule: True  # on a cluster, on the submitting node: a few seconds
    conda:
        "../envs/oddehd.yaml"
    params:
        code=code("plot_verification"),
        dpi=config["plotting"]["dpi"],
    message:
        "Figs 3, 11 and 12: verification"
    script:
        "../scripts/plot_verification.py"


rule plot_sweep:
    input:
        sweep="results/sweeps/sinusoidal.nc",
    output:
        pdf="figures/sweep_sinusoidal.pdf",
        png=report(
            "figures/sweep_sinusoidal.png",
            caption="../report/sweep_sinusoidal.rst",
            category="Sweeps",
        ),
    log:
        "logs/figures/sweep_sinusoidal.log",
    benchmark:
        "logs/benchmarks/figures/sweep_sinusoidal.tsv"
    localrule: True  # on a cluster, on the submitting node: a few seconds
    conda:
        "../envs/oddehd.yaml"
    params:
        code=code("plot_sweep"),
        dpi=config["plotting"]["dpi"],
        title="sinusoidal model: the modulus peaks against the wavenumber",
    message:
        "sweep summary: sinusoidal"
    script:
        "../scripts/plot_sweep.py"


# One target rule per entry of FIGURE_FILES (common.smk): its figures and their
# NetCDF deliverables.  A new figure gets its target by its entry there.
for target in FIGURE_FILES:

    rule:
        name:
            target
        input:
            FIGURE_FILES[target],
            RESULT_FILES[target],
        localrule: True
