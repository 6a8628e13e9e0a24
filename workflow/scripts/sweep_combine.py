"""Combine the blocks of a sweep into one Dataset on (wavenumber, n_links,
hydrodynamics); the sperm numbers follow from one computation by the exact Sp^4 law."""

import json

from oddehd.analysis.models import at_sperm_numbers, sweep_grid
from oddehd.io import read_netcdf, write_netcdf
from oddehd.script import run


def main(input, output, params, stamp):
    blocks = [read_netcdf(path) for path in input["blocks"]]
    # Every block shares the model section; its points are the grid's coordinates.
    models = {json.dumps(json.loads(b.attrs["parameters"])["model"], sort_keys=True)
              for b in blocks}
    if len(models) != 1:
        raise ValueError(f"the {len(blocks)} sweep blocks were computed from different "
                         "model sections (rerun the sweep)")
    # The attributes the blocks share are kept (the provenance is stamped anew).
    ds = at_sperm_numbers(sweep_grid(blocks), params["sperm_numbers"])
    recorded = params | {"model": json.loads(models.pop()), "blocks": len(blocks)}
    write_netcdf(stamp(ds, "parameter sweep", params=recorded), output["sweep"])


if __name__ == "__main__":
    run(main, globals().get("snakemake"), __doc__)
