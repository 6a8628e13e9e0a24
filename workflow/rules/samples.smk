# Records of the samples sheet (config/samples.tsv), one job each: the modulus from the
# record alone (Fig. 15's method), the record as the pipeline used it, and Fig. 16 (the
# records of one cell side by side).


rule sample_record:
    input:
        data=lambda w: SAMPLES[w.sample]["file"],
    output:
        record="results/samples/{sample}/record.nc",
    log:
        "logs/samples/{sample}/record.log",
    benchmark:
        "logs/benchmarks/samples/{sample}/record.tsv"
    conda:
        "../envs/oddehd.yaml"
    params:
        code=code("sample_record"),
        sample=lambda w: w.sample,
        n_links=config["human_sperm"]["n_links"],
        data=lambda w: sample_data(w.sample),
    message:
        "sample {wildcards.sample}: denoised, in the cell's frame"
    script:
        "../scripts/sample_record.py"


rule sample_modulus:
    input:
        data=lambda w: SAMPLES[w.sample]["file"],
    output:
        modulus="results/samples/{sample}/modulus_from_data.nc",
    log:
        "logs/samples/{sample}/modulus_from_data.log",
    benchmark:
        "logs/benchmarks/samples/{sample}/modulus_from_data.tsv"
    wildcard_constraints:
        sample="|".join(re.escape(s) for s in OWN_SAMPLES) or "(?!)",
    conda:
        "../envs/oddehd.yaml"
    threads: 1
    params:
        code=code("modulus_from_data"),
        sample=lambda w: SAMPLES[w.sample],
        n_links=config["human_sperm"]["n_links"],
        data=lambda w: sample_data(w.sample),
        settings=lambda w: sample_settings(w.sample),
    message:
        "sample {wildcards.sample}: the odd-bending modulus in pN um2 from the record alone"
    script:
        "../scripts/modulus_from_data.py"


rule sample_modulus_of_fig15:
    input:
        modulus="results/human_sperm/data/modulus_from_data.nc",
    output:
        modulus="results/samples/{sample}/modulus_from_data.nc",
    log:
        "logs/samples/{sample}/modulus_from_data.log",
    benchmark:
        "logs/benchmarks/samples/{sample}/modulus_from_data.tsv"
    wildcard_constraints:
        sample="|".join(re.escape(s) for s in SHARED_SAMPLES) or "(?!)",
    conda:
        "../envs/oddehd.yaml"
    params:
        code=code("sample_of_fig15"),
        sample=lambda w: SAMPLES[w.sample],
    message:
        "sample {wildcards.sample}: Fig. 15's record and settings, its modulus"
    script:
        "../scripts/sample_of_fig15.py"


rule one_cell:
    input:
        moduli=expand(
            "results/samples/{sample}/modulus_from_data.nc", sample=FIG16_SAMPLES
        ),
        records=expand("results/samples/{sample}/record.nc", sample=FIG16_SAMPLES),
    output:
        table="results/samples/one_cell.nc",
    log:
        "logs/samples/one_cell.log",
    benchmark:
        "logs/benchmarks/samples/one_cell.tsv"
    localrule: True  # on a cluster, on the submitting node: a few seconds
    conda:
        "../envs/oddehd.yaml"
    params:
        code=code("one_cell"),
        samples=FIG16_SAMPLES,
        fig16=config["samples"]["fig16"],
        descriptions={s: SAMPLES[s]["description"] for s in FIG16_SAMPLES},
    message:
        "Fig. 16 data: the records of cell {params.fig16[cell]} side by side"
    script:
        "../scripts/one_cell.py"
