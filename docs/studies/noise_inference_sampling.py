"""What the human sperm record can tell: both SFI estimators on simulated records
sampled like it (docs/noise_inference.md, "Coarse sampling").

    python docs/studies/noise_inference_sampling.py [--seeds 40] > table.md

Simulates the stochastic normal form (oddehd.stochastic.sde) at the parameters inferred from the
data (results/human_sperm/data/noise_fit.nc: multiplicative noise, parametric
estimator; for additive noise its additive fit), samples each record like the data
(8.8 frames per beat, 31 beats), fits it with both estimators
(oddehd.stochastic.inference.fit_normal_form), and prints, per parameter, the bias and spread
over the seeds, the mean reported standard error and the coverage of the 2-sigma
intervals.  Deterministic (seeded).
"""

import argparse
import sys
from pathlib import Path

import numpy as np
import xarray as xr

from oddehd.stochastic.inference import fit_normal_form
from oddehd.stochastic.sde import trajectories
from oddehd.stochastic.noise import NoisyLimitCycle
from oddehd.stochastic.normal_form import NormalForm

FRAMES_PER_BEAT, BEATS = 8.8, 31
ROOT = Path(__file__).resolve().parents[2]


def truth(fit, model):
    sel = fit.sel(noise=model, estimator="parametric")
    p = {k: float(sel[k]) for k in ("ke", "ko", "kn", "kno")}
    d = ({"D": float(sel.D)} if model == "additive" else
         {"D_r": float(sel.D_r), "D_theta": float(sel.D_theta)})
    return p, d


def study(fit, model, seeds):
    p, d = truth(fit, model)
    d_r, d_t = (d["D"], d["D"]) if model == "additive" else (d["D_r"], d["D_theta"])
    period = 2 * np.pi / abs(p["ko"] + p["kno"] * (-p["ke"] / p["kn"]))
    q = trajectories(NoisyLimitCycle(NormalForm(*p.values()), model, d_r, d_t),
                     n_samples=int(FRAMES_PER_BEAT * BEATS),
                     sample_interval=period / FRAMES_PER_BEAT,
                     n_traj=seeds, seed=20261215, steps_per_sample=40)
    q = q.assign_coords(time=q.time.assign_attrs(units="s"))
    names = list(p) + list(d)
    rows = {est: {n: [] for n in names} for est in ("linear", "parametric")}
    for i in range(seeds):
        f = fit_normal_form(q.isel(trajectory=i), noise=model, select_model=False).to_dataset()
        for est in rows:
            for n in names:
                sel = dict(noise=model, estimator=est) if n in p else dict(estimator=est)
                rows[est][n].append((float(f[n].sel(**sel)), float(f[f"{n}_stderr"].sel(**sel))))
        print(f"{model}: seed {i + 1}/{seeds}", file=sys.stderr)
    return p | d, rows


def table(true, rows, model):
    out = [f"**{model} noise** (truth from the data's fit, s^-1)", "",
           "| parameter | truth | estimator | bias | spread (sd) | mean s.e. | 2-sigma coverage |",
           "|---|---|---|---|---|---|---|"]
    for n, value in true.items():
        for est, by_name in rows.items():
            v, e = np.array(by_name[n]).T
            out.append(f"| `{n}` | {value:.3g} | {est} | {np.mean(v) - value:+.3g} "
                       f"({(np.mean(v) - value) / abs(value):+.0%}) | {np.std(v, ddof=1):.3g} | "
                       f"{np.mean(e):.3g} | {np.mean(np.abs(v - value) < 2 * e):.0%} |")
    return "\n".join(out)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=40)
    parser.add_argument("--fit", type=Path,
                        default=ROOT / "results" / "human_sperm" / "data" / "noise_fit.nc")
    args = parser.parse_args()
    fit = xr.load_dataset(args.fit)
    for model in ("multiplicative", "additive"):
        print(table(*study(fit, model, args.seeds), model))
        print()


if __name__ == "__main__":
    main()
