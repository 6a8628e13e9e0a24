rule travelling_wave:
    output:
        waveform="results/{model}/waveform.nc",
    log:
        "logs/{model}/waveform.log",
    benchmark:
        "logs/benchmarks/{model}/waveform.tsv"
    wildcard_constraints:
        model="|".join(TRAVELLING_WAVE_MODELS),
    conda:
        "../envs/oddehd.yaml"
    params:
        code=code("travelling_wave"),
        n_links=lambda w: section(w.model)["n_links"],
        waveform=lambda w: section(w.model)["waveform"],
    message:
        "{wildcards.model}: sample the travelling-wave waveform"
    script:
        "../scripts/travelling_wave.py"


rule human_sperm_data_waveform:
    input:
        data=HUMAN_SPERM_DATA or [],
    output:
        waveform="results/human_sperm/data/waveform.nc",
    log:
        "logs/human_sperm/data/waveform.log",
    benchmark:
        "logs/benchmarks/human_sperm/data/waveform.tsv"
    # the workflow's longest chain (data, basis, noise fit, Fig. 13) starts first
    priority: 10
    conda:
        "../envs/oddehd.yaml"
    params:
        code=code("human_sperm_data"),
        n_links=config["human_sperm"]["n_links"],
        data=config["human_sperm"]["data"],
    message:
        "human sperm data: centreline -> relative angles"
    script:
        "../scripts/human_sperm_data.py"


rule human_sperm_model_waveform:
    output:
        waveform="results/human_sperm/model/waveform.nc",
    log:
        "logs/human_sperm/model/waveform.log",
    benchmark:
        "logs/benchmarks/human_sperm/model/waveform.tsv"
    conda:
        "../envs/oddehd.yaml"
    params:
        code=code("human_sperm_model"),
        n_links=config["human_sperm"]["n_links"],
        dresdner_katz=config["human_sperm"]["dresdner_katz"],
    message:
        "human sperm model: Dresdner-Katz waveform"
    script:
        "../scripts/human_sperm_model.py"


rule shape_basis:
    input:
        waveform="results/{model}/waveform.nc",
    output:
        basis="results/{model}/shape_basis.nc",
    log:
        "logs/{model}/shape_basis.log",
    benchmark:
        "logs/benchmarks/{model}/shape_basis.tsv"
    # the workflow's longest chain (data, basis, noise fit, Fig. 13) starts first
    priority: 10
    conda:
        "../envs/oddehd.yaml"
    params:
        code=code("shape_basis"),
        scale_to_data_orbit=lambda w: section(w.model)["scale_to_data_orbit"],
    message:
        "{wildcards.model}: PCA shape basis"
    script:
        "../scripts/shape_basis.py"


rule modulus:
    input:
        basis="results/{model}/shape_basis.nc",
    output:
        modulus="results/{model}/modulus.nc",
    log:
        "logs/{model}/modulus.log",
    benchmark:
        "logs/benchmarks/{model}/modulus.tsv"
    conda:
        "../envs/oddehd.yaml"
    params:
        code=code("modulus"),
        filament_settings=lambda w: filament_params(w.model),
        clamped=lambda w: section(w.model)["clamped"],
        elasticity=lambda w: section(w.model)["elasticity"],
        modulus=lambda w: section(w.model)["modulus"],
    message:
        "{wildcards.model}: odd-bending modulus on circles in (q1, q2)"
    script:
        "../scripts/modulus.py"


rule swimming:
    input:
        basis="results/{model}/shape_basis.nc",
    output:
        swimming="results/{model}/swimming.nc",
    log:
        "logs/{model}/swimming.log",
    benchmark:
        "logs/benchmarks/{model}/swimming.tsv"
    conda:
        "../envs/oddehd.yaml"
    params:
        code=code("swimming"),
        filament_settings=lambda w: filament_params(w.model),
        clamped=lambda w: section(w.model)["clamped"],
        elasticity=lambda w: section(w.model)["elasticity"],
        swimming=lambda w: section(w.model)["swimming"],
    message:
        "{wildcards.model}: swimming along the limit cycle"
    script:
        "../scripts/swimming.py"
