"""One point of a parameter sweep: the modulus and its peaks."""

from oddehd.io import write_netcdf
from oddehd.models import sweep_point_dataset
from oddehd.provenance import with_provenance
from oddehd.script import run


def main(input, output, params, commit):
    ds = sweep_point_dataset(**params)
    write_netcdf(with_provenance(ds, params, "sweep point", commit), output["point"])


if __name__ == "__main__":
    run(main, globals().get("snakemake"), __doc__)
