"""Free swimming of the filament along its limit cycle over whole beats."""

from oddehd.analysis.config import swimming_arguments
from oddehd.analysis.models import swimming_dataset
from oddehd.script import derive, run


def main(input, output, params, stamp):
    derive(input["basis"], output["swimming"],
           lambda basis, **section: swimming_dataset(basis, **swimming_arguments(**section)),
           params, "free swimming", stamp)


if __name__ == "__main__":
    run(main, globals().get("snakemake"), __doc__)
