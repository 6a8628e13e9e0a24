# Fig. 17 (beyond the paper): the human sperm cell's swimming in 3-D, predicted from its
# beat and measured from its laboratory-frame record.


rule swimming_3d:
    input:
        data=HUMAN_SPERM_DATA or [],
        lab=SWIMMING_3D_LAB or [],
    output:
        swimming="results/human_sperm/data/swimming_3d.nc",
    log:
        "logs/human_sperm/data/swimming_3d.log",
    benchmark:
        "logs/benchmarks/human_sperm/data/swimming_3d.tsv"
    conda:
        "../envs/oddehd.yaml"
    threads: 1
    params:
        code=code("swimming_3d"),
        data=config["human_sperm"]["data"],
        flagellum_radius_um=config["human_sperm"]["modulus_from_data"][
            "flagellum_radius_um"
        ],
        settings={
            k: v for k, v in SWIMMING_3D.items() if k not in ("lab_path", "lab_sha256")
        },
    message:
        "human sperm data: 3-D swimming from the beat, against the measured path"
    script:
        "../scripts/swimming_3d.py"
