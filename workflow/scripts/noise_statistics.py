"""Closed forms and SDE statistics of the noisy limit cycle (Figs 9 and 10)."""

from oddehd.io import write_netcdf
from oddehd.models import noise_dataset
from oddehd.provenance import with_provenance
from oddehd.script import run


def main(input, output, params, commit):
    ds = noise_dataset(**params)
    write_netcdf(with_provenance(ds, params, f"noisy limit cycle ({params['kind']} noise)",
                                 commit), output["noise"])


if __name__ == "__main__":
    run(main, globals().get("snakemake"), __doc__)
