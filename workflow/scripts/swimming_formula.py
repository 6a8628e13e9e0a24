"""Fig. 11 data: the swimming formula (Eq. M05d) against free swimming."""

from oddehd.analysis.verification import swimming_formula_dataset
from oddehd.script import derive, run


def main(input, output, params, stamp):
    derive(input["basis"], output["formula"], swimming_formula_dataset, params,
           "swimming formula", stamp)


if __name__ == "__main__":
    run(main, globals().get("snakemake"), __doc__)
