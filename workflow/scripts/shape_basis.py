"""PCA shape basis (sigma0, W) of a waveform, with the data's apparent coordinates q."""

from oddehd.data.shape_basis import basis_dataset
from oddehd.script import derive, run


def main(input, output, params, stamp):
    derive(input["waveform"], output["basis"], basis_dataset, params, "PCA shape basis", stamp)


if __name__ == "__main__":
    run(main, globals().get("snakemake"), __doc__)
