"""Cost growth of a parameter sweep: the workflow against the in-process kernel.

    python benchmarks/bench_sweep.py [--points 10 100 1000] [--full]
                                     [--points-per-job 50 [...]] [--cores 2]

For each number of distinct points (wavenumbers of the sinusoid, 40 links, RFT; three
sperm numbers, which cost nothing) and each ``sweeps.points_per_job``, in a fresh copy of
the workflow: the wall time of a dry run of ``results/sweeps/sinusoidal.nc`` (median of
three), then the wall and CPU time (this process's children: Snakemake and every job) of
building it, the jobs run and the combined file's size.  Beside it, the kernel: the CPU
time per point of :func:`oddehd.analysis.models.sweep_point_dataset` in one warm process
(a sample of the same points), and the ratio of the workflow's CPU per point to it
(goal <= 1.3 at 10^3 points).  A dry run of 10^4 points is always timed (goal <= 5 s);
``--full`` also builds it (about 10 CPU-minutes).
"""

import argparse
import os
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
import warnings
from pathlib import Path

import numpy as np
import yaml

ROOT = Path(__file__).resolve().parents[1]
MODEL = "sinusoidal"
TARGET = f"results/sweeps/{MODEL}.nc"


def wavenumbers(n):
    """``n`` distinct wavenumbers nu / 2 pi (the sinusoid crosses itself below ~1.1 at
    r = 1.5: those circles are NaN, computed all the same)."""
    return [float(x) for x in np.round(np.linspace(0.5, 2.5, n), 6)]


def overlay(n, points_per_job):
    return {"sweeps": {"points_per_job": points_per_job, MODEL: {
        "sperm_number": [2.0, 3.0, 4.0], "wavenumber_over_2pi": wavenumbers(n),
        "n_links": [40], "hydrodynamics": ["rft"]}}}


def workflow_copy(dest):
    """The workflow (the installed oddehd runs it) with a link to the data."""
    shutil.copy(ROOT / "Snakefile", dest / "Snakefile")
    for folder in ("workflow", "config", "profiles"):
        shutil.copytree(ROOT / folder, dest / folder,
                        ignore=shutil.ignore_patterns("__pycache__"))
    (dest / "data").symlink_to(ROOT / "data")
    return dest


def children_cpu():
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def snakemake(workdir, *args):
    return subprocess.run([sys.executable, "-m", "snakemake", TARGET, "--configfile",
                           "config/config.yaml", "sweep.yaml", *args], cwd=workdir,
                          check=True, capture_output=True, text=True)


def measure(n, points_per_job, cores, build=True):
    """{dry_run, wall, cpu, jobs, size} of a sweep of ``n`` points in a fresh copy."""
    with tempfile.TemporaryDirectory() as tmp:
        workdir = workflow_copy(Path(tmp))
        (workdir / "sweep.yaml").write_text(yaml.safe_dump(overlay(n, points_per_job)))
        dry = []
        for _ in range(3):
            start = time.perf_counter()
            snakemake(workdir, "--dry-run", "--quiet")
            dry.append(time.perf_counter() - start)
        out = {"dry_run": statistics.median(dry)}
        if build:
            cpu, start = children_cpu(), time.perf_counter()
            snakemake(workdir, "--cores", str(cores), "--quiet")
            out |= {"wall": time.perf_counter() - start, "cpu": children_cpu() - cpu,
                    "jobs": len(list((workdir / "logs" / "benchmarks" / "sweeps").rglob(
                        "*.tsv"))), "size": (workdir / TARGET).stat().st_size}
        return out


#: What Snakemake sets for a job of one thread (snakemake/shell.py): the kernel is
#: timed under the same, or its BLAS threads would spin on the second core.
ONE_THREAD = {name: "1" for name in ("OMP_NUM_THREADS", "GOTO_NUM_THREADS",
                                     "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS",
                                     "VECLIB_MAXIMUM_THREADS", "NUMEXPR_NUM_THREADS")}


def kernel_cpu_per_point():
    """The kernel's CPU seconds per point, timed in a process of one thread (as a job)."""
    out = subprocess.run([sys.executable, __file__, "--kernel"], check=True,
                         capture_output=True, text=True, env=os.environ | ONE_THREAD)
    return float(out.stdout)


def _kernel(n_sample=60):
    """CPU seconds per point of the kernel in one warm process, for a sample of the
    wavenumbers of the sweeps (first point not counted: imports and compilation)."""
    from oddehd.analysis.models import sweep_point_dataset

    config = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    resistance = config["hydrodynamics"]["rft"]
    times = []
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for i, nu in enumerate([1.0] + wavenumbers(n_sample)):
            start = time.process_time()
            sweep_point_dataset(config[MODEL], nu, 40, "rft", resistance)
            if i:
                times.append(time.process_time() - start)
    return float(np.mean(times))


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--points", type=int, nargs="+", default=[10, 100, 1000])
    parser.add_argument("--full", action="store_true", help="also build 10^4 points")
    parser.add_argument("--points-per-job", type=int, nargs="+", default=[50])
    parser.add_argument("--cores", type=int, default=2)
    parser.add_argument("--kernel", action="store_true", help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    if args.kernel:
        print(_kernel())
        return
    if min(args.points + args.points_per_job) < 1 or args.cores < 1:
        parser.error("--points, --points-per-job and --cores take positive integers")
    kernel = kernel_cpu_per_point()
    print(f"kernel: {1e3 * kernel:.1f} ms CPU per point (sweep_point_dataset, one warm "
          "process of one thread, as a job)")
    print("| points | points_per_job | jobs | dry run (s) | wall (s) | CPU (s) | "
          "CPU per point (ms) | / kernel | file (MB) |")
    print("|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    runs = [(n, p, True) for n in args.points for p in args.points_per_job]
    runs += [(10 ** 4, p, args.full) for p in args.points_per_job]
    for n, p, build in runs:
        m = measure(n, p, args.cores, build)
        if build:
            per_point = m["cpu"] / n
            print(f"| {n} | {p} | {m['jobs']} | {m['dry_run']:.2f} | {m['wall']:.1f} | "
                  f"{m['cpu']:.1f} | {1e3 * per_point:.1f} | {per_point / kernel:.2f} | "
                  f"{m['size'] / 1e6:.2f} |", flush=True)
        else:
            print(f"| {n} | {p} | (dry run only) | {m['dry_run']:.2f} | | | | | |", flush=True)


if __name__ == "__main__":
    main()
