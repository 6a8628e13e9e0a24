"""The noise fit of synthetic microscopy with tracking noise (issue 24's table).

    python docs/studies/tracking_noise_fit.py [N_SEEDS]

Records of the normal form with ke -30, ko 80, kn 30, kno -15 s^-1, additive D 1.5 s^-1
(:func:`oddehd.data.synthetic.microscopy_record`: 46 um, 41 points), written as NetCDF
and fitted by ``oddehd noise`` 's own function, with and without the tracking-noise
correction.  Prints, per condition and estimator, the mean over seeds of ke, ko, D, the
mean standard error, and the fraction of seeds within 3 standard errors of the truth.
ke and ko are rates, the same in any scaling of q; D is compared with its value in the
pipeline's coordinates, where the data's mean orbit is the unit circle:
``D / <|q_true|>^2``.
"""

import sys
import tempfile
import warnings
from pathlib import Path

import numpy as np

from oddehd.analysis.records import noise_from_file
from oddehd.data.synthetic import microscopy_record

CONDITIONS = [(625.0, 6250, 0.0), (625.0, 6250, 0.1), (625.0, 6250, 0.3), (90.0, 279, 0.0),
              (90.0, 279, 0.2)]
TRUTH = {"ke": -30.0, "ko": 80.0, "D": 1.5}


def fits(frame_rate, n_frames, noise_um, seed, folder):
    """The corrected fit, the uncorrected one (the same record read as exact) and the
    truth in the pipeline's coordinates."""
    rec = microscopy_record(frame_rate=frame_rate, n_frames=n_frames,
                            tracking_noise_um=noise_um, seed=seed)
    path = Path(folder) / "record.nc"
    rec.drop_vars("q_true").to_netcdf(path)
    corrected = noise_from_file(path, noise="additive", select_model=False)
    from oddehd.data.record import waveform_basis
    from oddehd.analysis.noise_fit import noise_fit_dataset

    raw = noise_fit_dataset(waveform_basis(path).q, "additive", ("linear", "parametric"), False)
    scale = float(np.mean(np.hypot(*rec.q_true.values.T)))
    return corrected, raw, TRUTH | {"D": TRUTH["D"] / scale**2}


def main(n_seeds):
    warnings.simplefilter("ignore")
    print("| fps | frames | tracking noise (um) | fit | estimator | ke (truth -30) | ko (80) | "
          "D (truth in the pipeline's scale) | all three within 3 SE |")
    print("|---|---|---|---|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as folder:
        for frame_rate, n_frames, noise_um in CONDITIONS:
            runs = [fits(frame_rate, n_frames, noise_um, seed, folder) for seed in range(n_seeds)]
            for which, label in ((1, "uncorrected"), (0, "corrected")):
                if noise_um == 0 and which == 0:
                    continue
                for est in ("linear", "parametric"):
                    cells, inside = [], []
                    for name in ("ke", "ko", "D"):
                        v = np.array([float(r[which][name].sel(estimator=est).squeeze())
                                      for r in runs])
                        e = np.array([float(r[which][f"{name}_stderr"].sel(estimator=est)
                                            .squeeze()) for r in runs])
                        cells.append(f"{np.nanmean(v):.4g} ± {np.nanmean(e):.2g}"
                                     + (f" ({np.mean([r[2]['D'] for r in runs]):.3g})"
                                        if name == "D" else ""))
                        truth = np.array([r[2][name] for r in runs])
                        inside.append(np.abs(v - truth) <= 3 * e)
                    within = np.mean(np.all(inside, axis=0))
                    print(f"| {frame_rate:g} | {n_frames} | {noise_um:g} | {label} | {est} | "
                          + " | ".join(cells) + f" | {within:.0%} |", flush=True)


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 5)
