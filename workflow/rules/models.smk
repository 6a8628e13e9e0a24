rule travelling_wave:
    output:
        waveform="results/{model}/waveform.nc",
    log:
        "logs/{model}/waveform.log",
    conda:
        "../envs/oddehd.yaml"
    params:
        n_links=lambda w: config[w.model]["n_links"],
        waveform=lambda w: config[w.model]["waveform"],
    message:
        "{wildcards.model}: sample the travelling-wave waveform"
    script:
        "../scripts/travelling_wave.py"


rule shape_basis:
    input:
        waveform="results/{model}/waveform.nc",
    output:
        basis="results/{model}/shape_basis.nc",
    log:
        "logs/{model}/shape_basis.log",
    conda:
        "../envs/oddehd.yaml"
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
    conda:
        "../envs/oddehd.yaml"
    params:
        filament=lambda w: filament_params(w.model),
        clamped=lambda w: config[w.model]["clamped"],
        elasticity=lambda w: config[w.model]["elasticity"],
        modulus=lambda w: config[w.model]["modulus"],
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
    conda:
        "../envs/oddehd.yaml"
    params:
        filament=lambda w: filament_params(w.model),
        elasticity=lambda w: config[w.model]["elasticity"],
        swimming=lambda w: config[w.model]["swimming"],
    message:
        "{wildcards.model}: free swimming along the limit cycle"
    script:
        "../scripts/swimming.py"
