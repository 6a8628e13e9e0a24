rule elastic_matrix:
    output:
        matrix="results/verification/elastic_matrix.nc",
    log:
        "logs/verification/elastic_matrix.log",
    benchmark:
        "logs/benchmarks/verification/elastic_matrix.tsv"
    conda:
        "../envs/oddehd.yaml"
    params:
        code=code("elastic_matrix"),
        model=section("sinusoidal"),
        settings=config["verification"]["elastic_matrix"],
    message:
        "Fig. 3 data: the sinusoidal model's K at a small n_links"
    script:
        "../scripts/elastic_matrix.py"


rule swimming_formula:
    input:
        basis="results/sinusoidal/shape_basis.nc",
    output:
        formula="results/verification/swimming_formula.nc",
    log:
        "logs/verification/swimming_formula.log",
    benchmark:
        "logs/benchmarks/verification/swimming_formula.tsv"
    conda:
        "../envs/oddehd.yaml"
    params:
        code=code("swimming_formula"),
        filament_settings=filament_params("sinusoidal"),
        elasticity=config["sinusoidal"]["elasticity"],
        radii=config["verification"]["swimming_formula"]["radii"],
        n_steps=config["verification"]["swimming_formula"]["n_steps"],
    message:
        "Fig. 11 data: swimming formula against free swimming"
    script:
        "../scripts/swimming_formula.py"


rule convergence:
    output:
        convergence="results/verification/convergence_{model}.nc",
    log:
        "logs/verification/convergence_{model}.log",
    benchmark:
        "logs/benchmarks/verification/convergence_{model}.tsv"
    wildcard_constraints:
        model="|".join(TRAVELLING_WAVE_MODELS),
    conda:
        "../envs/oddehd.yaml"
    params:
        code=code("convergence"),
        model=lambda w: section(w.model),
        n_links_values=config["verification"]["convergence"]["n_links"],
        n_phase_values=config["verification"]["convergence"]["n_phase"],
        nu_hat_max_over_2pi=config["verification"]["convergence"]["nu_hat_max_over_2pi"],
        n_nu_hat=config["verification"]["convergence"]["n_nu_hat"],
    message:
        "Fig. 12 data: convergence of the {wildcards.model} modulus"
    script:
        "../scripts/convergence.py"
