"""Fig. 12 data: the modulus against n_links and the number of phase samples."""

from oddehd.io import write_netcdf
from oddehd.models import convergence_dataset
from oddehd.provenance import with_provenance
from oddehd.script import run


def main(input, output, params, commit):
    ds = convergence_dataset(**params)
    write_netcdf(with_provenance(ds, params, "convergence of the modulus", commit),
                 output["convergence"])


if __name__ == "__main__":
    run(main, globals().get("snakemake"), __doc__)
