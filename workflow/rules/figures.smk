rule plot_fig5:
    message:
        "Fig. 5 inset"
    input:
        trajectory="results/normal_form/trajectory.nc",
    output:
        pdf="figures/fig5_limit_cycle.pdf",
        png="figures/fig5_limit_cycle.png",
    params:
        dpi=config["plotting"]["dpi"],
    log:
        "logs/figures/fig5.log",
    script:
        "../scripts/plot_fig5.py"


rule plot_fig6:
    message:
        "Fig. 6: sinusoidal flagellum"
    input:
        modulus="results/sinusoidal/modulus.nc",
        swimming="results/sinusoidal/swimming.nc",
    output:
        pdf="figures/fig6_sinusoidal.pdf",
        png="figures/fig6_sinusoidal.png",
    params:
        dpi=config["plotting"]["dpi"],
    log:
        "logs/figures/fig6.log",
    script:
        "../scripts/plot_fig6.py"


rule fig5:
    input:
        FIGURE_FILES["fig5"],


rule fig6:
    input:
        FIGURE_FILES["fig6"],
