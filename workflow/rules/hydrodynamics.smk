# Fig. 14 (beyond the paper): the modulus under each hydrodynamic model.


rule hydrodynamics_modulus:
    input:
        basis="results/{model}/shape_basis.nc",
    output:
        modulus="results/hydrodynamics/{model}/{hydro}.nc",
    log:
        "logs/hydrodynamics/{model}/{hydro}.log",
    benchmark:
        "logs/benchmarks/hydrodynamics/{model}/{hydro}.tsv"
    wildcard_constraints:
        model="|".join(re.escape(m) for m in FIG14_WAVEFORMS),
        hydro="|".join(HYDRO),
    conda:
        "../envs/oddehd.yaml"
    params:
        code=code("modulus"),
        filament=lambda w: filament_params(w.model, w.hydro),
        clamped=lambda w: section(w.model)["clamped"],
        elasticity=lambda w: section(w.model)["elasticity"],
        modulus=lambda w: fig14_modulus(w.model),
    message:
        "Fig. 14 data: {wildcards.model} modulus, {wildcards.hydro}"
    script:
        "../scripts/modulus.py"


rule hydrodynamics_combine:
    input:
        moduli=lambda w: expand(
            "results/hydrodynamics/{model}/{hydro}.nc",
            model=w.model,
            hydro=config["fig14"]["models"],
        ),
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
        code=code("hydrodynamics_combine"),
        names=config["fig14"]["models"],
    message:
        "Fig. 14 data: {wildcards.model}, the models side by side"
    script:
        "../scripts/hydrodynamics_combine.py"
