"""All benchmarks in one command (numbers for the README's table).

    python benchmarks/run_all.py [--skip-workflow] [--skip-tests]

1. shape mobility at n_links = 80 and 320 against one numpy.linalg.inv (bench_mobility);
2. the modulus: time per phase sample at n_links = 80;
3. SDE trajectory-steps per second (bench_sde);
4. a fit of the stochastic normal form to 10^5 samples (bench_inference);
5. the Stokeslet shape mobility against one Cholesky solve of its mobility (bench_stokeslets);
5a. a 3-D Stokeslet step of the cell against one Cholesky of its mobility (bench_swimming_3d);
5b. ``oddehd modulus --from-data`` on the CC0 record, default bootstrap
   (bench_modulus_from_data; goal < 60 s warm);
6. `snakemake reproduce_all --cores 2` in a fresh clone of this repository and a fresh
   HOME, as on a new machine (numba, JAX and matplotlib caches empty; goal <= 1.2 x the
   warm rebuild), then a warm rebuild (`--forceall`, goal <= 45 s wall) and the median of
   five no-op reruns (goal <= 1.5 s), with the time of each job of the warm rebuild from
   Snakemake's `benchmark:` files (logs/benchmarks/), largest first;
7. wall time of the test suite, `python -m pytest` (goal <= 180 s), and of its quick
   tier, `python -m pytest -m "not workflow and not validation"` (goal <= 30 s).

It ends with the table of the everyday loop (issue 26), dated, with the machine's CPU
model, for the README.  The sweep's cost growth is benchmarks/bench_sweep.py (about 5
minutes; not run here).
"""

import argparse
import os
import resource
import statistics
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
import bench_modulus_from_data  # noqa: E402
import bench_sde  # noqa: E402
import bench_stokeslets  # noqa: E402
import bench_swimming_3d  # noqa: E402

from oddehd.filament.elasticity import intrinsic_elasticity  # noqa: E402
from oddehd.filament.hydrodynamics import Filament  # noqa: E402
from oddehd.stochastic.normal_form import NormalForm  # noqa: E402
from oddehd.data.shape_basis import pca_basis  # noqa: E402
from oddehd.data.waveforms import travelling_wave  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]


def modulus_per_phase_sample(n_links=80):
    basis = pca_basis(travelling_wave(n_links, 3 * np.pi, 1.0))
    f, nf = Filament(n_links, 3.0), NormalForm()
    q = np.zeros(n_links - 1)
    q[0] = 1.0
    return min(timeit.repeat(lambda: intrinsic_elasticity(f, basis, nf, q), number=20,
                             repeat=5)) / 20


def job_times(workdir):
    """{benchmark file: seconds} of a built workflow, from its benchmark: files."""
    out = {}
    for path in sorted((Path(workdir) / "logs" / "benchmarks").rglob("*.tsv")):
        with open(path) as f:
            row = dict(zip(*(line.rstrip("\n").split("\t") for line in f)))
        out[str(path.relative_to(Path(workdir) / "logs" / "benchmarks"))] = float(row["s"])
    return out


def children_cpu():
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def workflow_times():
    """A fresh clone whose own package runs (PYTHONPATH: its committed code, numba caches
    empty) in a fresh HOME (JAX's persistent cache and matplotlib's font cache empty), as
    on a new machine: the first build, then a warm rebuild (--forceall, the caches
    filled), then five no-op reruns.  Returns {first, warm, warm_cpu, noop, jobs}."""
    with tempfile.TemporaryDirectory() as tmp, tempfile.TemporaryDirectory() as home:
        subprocess.run(["git", "clone", "-q", str(ROOT), tmp], check=True)
        env = {k: v for k, v in os.environ.items()
               if k not in ("XDG_CACHE_HOME", "ODDEHD_JAX_CACHE", "MPLCONFIGDIR")}
        env |= {"HOME": home, "PYTHONPATH": os.pathsep.join(
            filter(None, [str(Path(tmp) / "src"), os.environ.get("PYTHONPATH")]))}
        cmd = [sys.executable, "-m", "snakemake", "reproduce_all", "--cores", "2", "--quiet"]

        def timed(*extra):
            cpu, start = children_cpu(), time.perf_counter()
            subprocess.run([*cmd, *extra], cwd=tmp, check=True, capture_output=True, env=env)
            return time.perf_counter() - start, children_cpu() - cpu

        first, _ = timed()
        warm, warm_cpu = timed("--forceall")
        noop = statistics.median(timed()[0] for _ in range(5))
        return {"first": first, "warm": warm, "warm_cpu": warm_cpu, "noop": noop,
                "jobs": job_times(tmp)}


def cpu_model():
    for line in Path("/proc/cpuinfo").read_text().splitlines():
        if line.startswith("model name"):
            return line.split(":", 1)[1].strip()
    return "unknown CPU"


def suite_times():
    """Wall seconds of the whole test suite and of its quick tier (in this checkout)."""
    out = {}
    quick = "not workflow and not validation"
    tiers = (("python -m pytest", []), (f'python -m pytest -m "{quick}"', ["-m", quick]))
    for name, extra in tiers:
        start = time.perf_counter()
        subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", *extra],
                       cwd=ROOT, check=True, capture_output=True)
        out[name] = time.perf_counter() - start
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--skip-workflow", action="store_true", help="skip the workflow timing")
    parser.add_argument("--skip-tests", action="store_true", help="skip the test-suite timing")
    args = parser.parse_args()
    print("== shape mobility ==")
    bench_mobility.main()
    print(f"\n== modulus: {1e3 * modulus_per_phase_sample():.3f} ms per phase sample "
          "(n_links = 80) ==")
    print("\n== SDE ==")
    rates = bench_sde.main()
    print("\n== noise inference (SFI) ==")
    bench_inference.main()
    print("\n== regularized Stokeslets ==")
    bench_stokeslets.main()
    print("\n== 3-D swimming ==")
    bench_swimming_3d.main()
    print("\n== odd-bending modulus from data ==")
    bench_modulus_from_data.main()
    rows = [("SDE, dynamics only, steps/s (multiplicative / literal / additive)",
             " / ".join(f"{rates[m][1]:.2e}" for m in ("multiplicative", "literal", "additive"))
             + f" (the random numbers alone: {rates['generator alone'][1]:.2e})",
             ">= 1.2e8 each")]
    if not args.skip_workflow:
        wf = workflow_times()
        jobs = wf["jobs"]
        print(f"\n== workflow: {len(jobs)} jobs, {sum(jobs.values()):.1f} s of job time in "
              "the warm rebuild; the largest:")
        for name, seconds in sorted(jobs.items(), key=lambda kv: -kv[1])[:12]:
            print(f"  {seconds:6.2f} s  {name.removesuffix('.tsv')}")
        rows = [("first `snakemake --cores 2` on a new machine (fresh clone and HOME)",
                 f"{wf['first']:.1f} s ({wf['first'] / wf['warm']:.2f} x the warm rebuild)",
                 "<= 1.2 x the warm rebuild"),
                ("warm `snakemake --cores 2 --forceall`",
                 f"{wf['warm']:.1f} s wall, {wf['warm_cpu']:.0f} s CPU", "<= 45 s wall"),
                ("no-op rerun (median of 5)", f"{wf['noop']:.2f} s", "<= 1.5 s")] + rows
    if not args.skip_tests:
        for (name, seconds), goal in zip(suite_times().items(), ("<= 180 s", "<= 30 s")):
            rows.append((f"`{name}`", f"{seconds:.0f} s", goal))
    print(f"\n== the everyday loop ({time.strftime('%Y-%m-%d')}, {os.cpu_count()} cores, "
          f"{cpu_model()}) ==")
    print("| what | measured | goal |\n|---|---|---|")
    for row in rows:
        print("| " + " | ".join(row) + " |")


if __name__ == "__main__":
    main()
