# Fig. 14 (beyond the paper): the modulus under each hydrodynamic model.


rule hydrodynamics_moduli:
    input:
        basis="results/{model}/shape_basis.nc",
    output:
        combined="results/hydrodynamics/{model}.nc",
    log:
        "logs/hydrodynamics/{model}.log",
    benchmark:
        "logs/benchmarks/hydrodynamics/{model}.tsv"
    wildcard_constraints:
        model="|".join(re.escape(m) for m in FIG14_WAVEFORMS),
    conda:
        "../envs/oddehd.yaml"
    params:
        code=code("hydrodynamics_moduli"),
        filament_settings=lambda w: {
            name: filament_params(w.model, name) for name in config["fig14"]["models"]
        },
        clamped=lambda w: section(w.model)["clamped"],
        elasticity=lambda w: section(w.model)["elasticity"],
        modulus=lambda w: fig14_modulus(w.model),
    message:
        "Fig. 14 data: the {wildcards.model} modulus under each hydrodynamic model"
    script:
        "../scripts/hydrodynamics_moduli.py"
