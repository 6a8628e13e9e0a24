"""Odd-bending modulus averaged over circles in the (q1, q2) plane."""

from oddehd.analysis.config import modulus_arguments
from oddehd.analysis.models import modulus_dataset
from oddehd.script import derive, run


def main(input, output, params, stamp):
    derive(input["basis"], output["modulus"],
           lambda basis, **section: modulus_dataset(basis, **modulus_arguments(**section)),
           params, "odd-bending modulus", stamp)


if __name__ == "__main__":
    run(main, globals().get("snakemake"), __doc__)
