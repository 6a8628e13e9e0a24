rule plot_fig5:
    input:
        trajectory="results/normal_form/trajectory.nc",
    output:
        pdf="figures/fig5_limit_cycle.pdf",
        png="figures/fig5_limit_cycle.png",
    log:
        "logs/figures/fig5.log",
    conda:
        "../envs/oddehd.yaml"
    params:
        dpi=config["plotting"]["dpi"],
    message:
        "Fig. 5 inset"
    script:
        "../scripts/plot_fig5.py"


rule plot_fig6:
    input:
        modulus="results/sinusoidal/modulus.nc",
        swimming="results/sinusoidal/swimming.nc",
    output:
        pdf="figures/fig6_sinusoidal.pdf",
        png="figures/fig6_sinusoidal.png",
    log:
        "logs/figures/fig6.log",
    conda:
        "../envs/oddehd.yaml"
    params:
        dpi=config["plotting"]["dpi"],
    message:
        "Fig. 6: sinusoidal flagellum"
    script:
        "../scripts/plot_fig6.py"


rule fig5:
    input:
        FIGURE_FILES["fig5"],


rule fig6:
    input:
        FIGURE_FILES["fig6"],
