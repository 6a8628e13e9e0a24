rule travelling_wave:
    message:
        "{wildcards.model}: sample the travelling-wave waveform"
    output:
        waveform="results/{model}/waveform.nc",
    params:
        n_links=lambda w: config[w.model]["n_links"],
        waveform=lambda w: config[w.model]["waveform"],
    log:
        "logs/{model}/waveform.log",
    script:
        "../scripts/travelling_wave.py"


rule shape_basis:
    message:
        "{wildcards.model}: PCA shape basis"
    input:
        waveform="results/{model}/waveform.nc",
    output:
        basis="results/{model}/shape_basis.nc",
    log:
        "logs/{model}/shape_basis.log",
    script:
        "../scripts/shape_basis.py"


rule modulus:
    message:
        "{wildcards.model}: odd-bending modulus on circles in (q1, q2)"
    input:
        basis="results/{model}/shape_basis.nc",
    output:
        modulus="results/{model}/modulus.nc",
    params:
        filament=lambda w: filament_params(w.model),
        clamped=lambda w: config[w.model]["clamped"],
        elasticity=lambda w: config[w.model]["elasticity"],
        modulus=lambda w: config[w.model]["modulus"],
    log:
        "logs/{model}/modulus.log",
    script:
        "../scripts/modulus.py"


rule swimming:
    message:
        "{wildcards.model}: free swimming along the limit cycle"
    input:
        basis="results/{model}/shape_basis.nc",
    output:
        swimming="results/{model}/swimming.nc",
    params:
        filament=lambda w: filament_params(w.model),
        elasticity=lambda w: config[w.model]["elasticity"],
        swimming=lambda w: config[w.model]["swimming"],
    log:
        "logs/{model}/swimming.log",
    script:
        "../scripts/swimming.py"
