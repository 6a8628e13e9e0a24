rule sweep_block:
    output:
        block="results/sweeps/{model}/block{b}.nc",
    log:
        "logs/sweeps/{model}/block{b}.log",
    benchmark:
        "logs/benchmarks/sweeps/{model}/block{b}.tsv"
    wildcard_constraints:
        model="|".join(TRAVELLING_WAVE_MODELS),
        b=r"[0-9]+",
    conda:
        "../envs/oddehd.yaml"
    resources:
        mem_mb=1000,
        # A cluster job per block: about a second a point at the heaviest settings.
        runtime=lambda w: 10 + len(sweep_block(w.model, w.b)) // 30,
    params:
        code=code("sweep_block"),
        model=lambda w: sweep_base(w.model),
        points=lambda w: sweep_block(w.model, w.b),
        resistances=lambda w: {p[-1]: HYDRO[p[-1]] for p in sweep_block(w.model, w.b)},
        elastic_matrix=config["sweeps"]["elastic_matrices"],
    message:
        "sweep {wildcards.model}: block {wildcards.b} of points"
    script:
        "../scripts/sweep_block.py"


rule sweep_combine:
    input:
        blocks=lambda w: sweep_block_files(w.model),
    output:
        sweep="results/sweeps/{model}.nc",
    log:
        "logs/sweeps/{model}.log",
    benchmark:
        "logs/benchmarks/sweeps/{model}.tsv"
    wildcard_constraints:
        model="|".join(TRAVELLING_WAVE_MODELS),
    conda:
        "../envs/oddehd.yaml"
    params:
        code=code("sweep_combine"),
        sperm_numbers=lambda w: config["sweeps"][w.model]["sperm_number"],
    message:
        "sweep {wildcards.model}: combine the blocks (the sperm numbers by Sp^4)"
    script:
        "../scripts/sweep_combine.py"
