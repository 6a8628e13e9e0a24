rule limit_cycle_trajectory:
    output:
        trajectory="results/normal_form/trajectory.nc",
    log:
        "logs/normal_form/trajectory.log",
    benchmark:
        "logs/benchmarks/normal_form/trajectory.tsv"
    conda:
        "../envs/oddehd.yaml"
    params:
        code=code("limit_cycle_trajectory"),
        elasticity=config["limit_cycle_trajectory"]["elasticity"],
        q0=config["limit_cycle_trajectory"]["q0"],
        t_end=config["limit_cycle_trajectory"]["t_end"],
        n_times=config["limit_cycle_trajectory"]["n_times"],
    message:
        "Fig. 5 inset: normal-form trajectory onto the limit cycle"
    script:
        "../scripts/limit_cycle_trajectory.py"
