rule noise_statistics:
    output:
        noise="results/noise/{noise}.nc",
    log:
        "logs/noise/{noise}.log",
    benchmark:
        "logs/benchmarks/noise/{noise}.tsv"
    wildcard_constraints:
        noise="multiplicative|additive",
    conda:
        "../envs/oddehd.yaml"
    threads: 2
    params:
        code=code("noise_statistics"),
        noise=lambda w: w.noise,
        elasticity=config["noise"]["elasticity"],
        D_r=config["noise"]["D_r"],
        D_theta=config["noise"]["D_theta"],
        sweep=config["noise"]["sweep"],
        simulation=config["noise"]["simulation"],
        histogram=config["noise"]["histogram"],
    message:
        "{wildcards.noise} noise: closed forms and SDE simulation"
    script:
        "../scripts/noise_statistics.py"


rule noise_fit:
    input:
        basis="results/human_sperm/data/shape_basis.nc",
        waveform="results/human_sperm/data/waveform.nc",
        data=HUMAN_SPERM_DATA or [],
    output:
        fit="results/human_sperm/data/noise_fit.nc",
    log:
        "logs/human_sperm/data/noise_fit.log",
    benchmark:
        "logs/benchmarks/human_sperm/data/noise_fit.tsv"
    # the workflow's longest chain (data, basis, noise fit, Fig. 13) starts first
    priority: 10
    conda:
        "../envs/oddehd.yaml"
    threads: 1
    params:
        code=code("noise_fit"),
        settings=config["human_sperm"]["noise_fit"],
        data=config["human_sperm"]["data"],
    message:
        "human sperm data: the noisy limit cycle inferred with SFI"
    script:
        "../scripts/noise_fit.py"


rule modulus_from_data:
    input:
        data=HUMAN_SPERM_DATA or [],
        waveform="results/human_sperm/data/waveform.nc",
        basis="results/human_sperm/data/shape_basis.nc",
    output:
        modulus="results/human_sperm/data/modulus_from_data.nc",
    log:
        "logs/human_sperm/data/modulus_from_data.log",
    benchmark:
        "logs/benchmarks/human_sperm/data/modulus_from_data.tsv"
    conda:
        "../envs/oddehd.yaml"
    threads: 1
    params:
        code=code("modulus_from_data"),
        n_links=config["human_sperm"]["n_links"],
        data=config["human_sperm"]["data"],
        settings=config["human_sperm"]["modulus_from_data"],
    message:
        "human sperm data: the odd-bending modulus in pN um2 from the record alone"
    script:
        "../scripts/modulus_from_data.py"
