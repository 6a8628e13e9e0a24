rule limit_cycle_trajectory:
    message:
        "Fig. 5 inset: normal-form trajectory onto the limit cycle"
    output:
        trajectory="results/normal_form/trajectory.nc",
    params:
        elasticity=config["limit_cycle_trajectory"]["elasticity"],
        q0=config["limit_cycle_trajectory"]["q0"],
        t_end=config["limit_cycle_trajectory"]["t_end"],
        n_times=config["limit_cycle_trajectory"]["n_times"],
    log:
        "logs/normal_form/trajectory.log",
    script:
        "../scripts/limit_cycle_trajectory.py"
