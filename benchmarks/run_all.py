"""All benchmarks in one command (numbers for the README's table).

    python benchmarks/run_all.py [--skip-workflow]

1. shape mobility at n_links = 80 and 320 against one numpy.linalg.inv (bench_mobility);
2. the modulus: time per phase sample at n_links = 80;
3. SDE trajectory-steps per second (bench_sde);
4. a fit of the stochastic normal form to 10^5 samples (bench_inference);
5. the Stokeslet shape mobility against one Cholesky solve of its mobility (bench_stokeslets);
6. wall time of `snakemake reproduce_all --cores 2` in a fresh clone of this
   repository (goal < 60 s) and of the no-op rerun (goal < 3 s).
"""

import argparse
import subprocess
import sys
import tempfile
import time
import timeit
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).parent))

import bench_inference  # noqa: E402
import bench_mobility  # noqa: E402
import bench_sde  # noqa: E402
import bench_stokeslets  # noqa: E402

from oddehd.elasticity import intrinsic_elasticity  # noqa: E402
from oddehd.hydrodynamics import Filament  # noqa: E402
from oddehd.normal_form import NormalForm  # noqa: E402
from oddehd.shape_basis import pca_basis  # noqa: E402
from oddehd.waveforms import travelling_wave  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]


def modulus_per_phase_sample(n_links=80):
    basis = pca_basis(travelling_wave(n_links, 3 * np.pi, 1.0))
    f, nf = Filament(n_links, 3.0), NormalForm()
    q = np.zeros(n_links - 1)
    q[0] = 1.0
    return min(timeit.repeat(lambda: intrinsic_elasticity(f, basis, nf, q), number=20,
                             repeat=5)) / 20


def workflow_times():
    with tempfile.TemporaryDirectory() as tmp:
        subprocess.run(["git", "clone", "-q", str(ROOT), tmp], check=True)
        cmd = [sys.executable, "-m", "snakemake", "reproduce_all", "--cores", "2", "--quiet"]
        start = time.perf_counter()
        subprocess.run(cmd, cwd=tmp, check=True, capture_output=True)
        full = time.perf_counter() - start
        start = time.perf_counter()
        subprocess.run(cmd, cwd=tmp, check=True, capture_output=True)
        return full, time.perf_counter() - start


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--skip-workflow", action="store_true", help="skip the workflow timing")
    args = parser.parse_args()
    print("== shape mobility ==")
    bench_mobility.main()
    print(f"\n== modulus: {1e3 * modulus_per_phase_sample():.3f} ms per phase sample "
          "(n_links = 80) ==")
    print("\n== SDE ==")
    bench_sde.main()
    print("\n== noise inference (SFI) ==")
    bench_inference.main()
    print("\n== regularized Stokeslets ==")
    bench_stokeslets.main()
    if not args.skip_workflow:
        full, noop = workflow_times()
        print(f"\n== workflow: reproduce_all --cores 2 from a fresh clone {full:.1f} s "
              f"(goal < 60 s); no-op rerun {noop:.1f} s (goal < 3 s) ==")


if __name__ == "__main__":
    main()
