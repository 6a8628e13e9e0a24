"""Coverage and bias of the odd-bending modulus from synthetic microscopy (issue 24).

    python docs/studies/odd_modulus_coverage.py fine 20      # >= 64 frames/beat, 100 beats, 0.1 um
    python docs/studies/odd_modulus_coverage.py data 20      # 90 fps, 279 frames, 0.2 um
    python docs/studies/odd_modulus_coverage.py twin 20      # the public raw lab record's twin
    python docs/studies/odd_modulus_coverage.py cell 10      # the same, with the cell's own beat
    python docs/studies/odd_modulus_coverage.py cell_csaps 10   # ... smoothed as its authors did

Each seed: a record (:func:`oddehd.data.synthetic.microscopy_record`) written as
NetCDF, the pipeline of ``oddehd modulus --from-data`` (reader -> denoising -> the
cell's frame -> tracking-noise estimate -> smoothing -> PCA -> fit -> modulus with
bands), and the exact modulus (:func:`oddehd.analysis.modulus_from_data.true_modulus`).
``twin`` is the public raw laboratory record's twin
(:func:`oddehd.data.synthetic.public_record_twin`: 100 points on 46 um, 90 fps, 272
frames, its tracking error, a few outliers, uneven spacing; swimming, turning and
rolling at -7.09 Hz, the roll angle recorded with 15 degrees of error; the constants
and noise strengths fitted to the public cell), at 40 links and 20 bootstrap
replicates to keep a seed near 15 s.  ``cell`` is the twin of the raw head-fixed record
with that record's own beat (:meth:`oddehd.data.synthetic.TangentShape.of_basis` of its
basis, not one travelling wave) at 80 links, as the samples sheet runs it, without a
bootstrap; ``cell_csaps`` the same records smoothed by the authors' recipe
(:func:`oddehd.data.denoise.csaps_centrelines`) before the pipeline, which then keeps
them as they are.  Prints one row per seed and
the summary (the table in docs/odd_modulus_from_data.md).
"""

import functools
import sys
import tempfile
import warnings
from pathlib import Path

import numpy as np

from oddehd.analysis.records import modulus_from_data_file
from oddehd.data.denoise import csaps_centrelines
from oddehd.data.record import prepare_record, tracked_record
from oddehd.data.loaders import load_waveform
from oddehd.data.shape_basis import basis_dataset
from oddehd.data.synthetic import LabMotion, TangentShape, microscopy_record, public_record_twin
from oddehd.analysis.peaks import modulus_extremum
from oddehd.analysis.modulus_from_data import true_modulus

CONDITIONS = {
    "fine": dict(frame_rate=680.0, n_frames=6500, tracking_noise_um=0.1, noise="additive",
                 estimator="linear", n_bootstrap=0),
    "data": dict(frame_rate=90.0, n_frames=279, tracking_noise_um=0.2, noise="additive",
                 estimator="parametric", n_bootstrap=20),
    "twin": dict(noise="multiplicative", estimator="parametric", n_bootstrap=20, n_links=40,
                 constants=dict(ke=-27.45, ko=84.67, kn=33.80, kno=-22.01, D_r=5.69,
                                D_theta=10.88)),
}
CONDITIONS["cell"] = CONDITIONS["twin"] | dict(n_bootstrap=0, n_links=80)
CONDITIONS["cell_csaps"] = CONDITIONS["cell"]
CELL_RECORD = Path(__file__).parents[2] / "data" / "human_sperm" / "head_fixed_frame_raw.mat"


@functools.lru_cache
def cell_shape(path=CELL_RECORD):
    """The beat of a record (its tangent angle's mean and two leading modes, scaled to
    its orbit) as the pipeline reads it at 80 links."""
    prepared = prepare_record(load_waveform(path, frame_rate=90.0), path=path)
    _, waveform, _ = tracked_record(path, prepared, 80, 5, None, 0)
    return TangentShape.of_basis(basis_dataset(waveform, scale_to_data_orbit=True))
VISCOSITY, RADIUS, N_LINKS = 0.7e-3, 0.25, 80


def record_of(condition, seed):
    """The synthetic record of a condition and seed (the truth in its attributes)."""
    c = CONDITIONS[condition]
    if condition == "twin":
        return public_record_twin(seed, lab=LabMotion(head_error_deg=15.0), noise=c["noise"],
                                  **c["constants"])
    if condition.startswith("cell"):
        return public_record_twin(seed, noise=c["noise"], shape=cell_shape(), **c["constants"])
    return microscopy_record(frame_rate=c["frame_rate"], n_frames=c["n_frames"],
                             tracking_noise_um=c["tracking_noise_um"], noise=c["noise"],
                             seed=seed)


def trial(condition, seed, folder=None):
    """(estimate Dataset, true modulus, estimated tracking noise) of one seed: the record
    is written as NetCDF (x, y in um) and read back by the command's own function."""
    c = CONDITIONS[condition]
    record = record_of(condition, seed)
    n_links = c.get("n_links", N_LINKS)
    with tempfile.TemporaryDirectory(dir=folder) as tmp:
        path = Path(tmp) / "record.nc"
        written = record.drop_vars(["q_true", "shape_mean", "shape_modes"], errors="ignore")
        (csaps_centrelines(written) if condition == "cell_csaps" else written).to_netcdf(path)
        ds = modulus_from_data_file(path, viscosity_pa_s=VISCOSITY, flagellum_radius_um=RADIUS,
                                    noise=c["noise"], estimator=c["estimator"],
                                    n_bootstrap=c["n_bootstrap"], n_links=n_links, seed=seed)
    truth = true_modulus(record, n_links=n_links, viscosity_pa_s=VISCOSITY,
                         flagellum_radius_um=RADIUS)
    return ds, truth, ds.attrs["tracking_noise_um"]


def main(condition, n_seeds):
    warnings.simplefilter("ignore")
    rows = []
    for seed in range(n_seeds):
        ds, truth, noise_um = trial(condition, seed)
        h_true, p_true = (float(v[0]) for v in modulus_extremum(ds.nu_hat.values, truth.imag))
        i = int(np.argmin(np.abs(ds.nu_hat.values - 2 * np.pi * p_true)))
        row = dict(seed=seed, height=float(ds.odd_peak_height), h_true=h_true,
                   h_low=float(ds.odd_peak_height_low), h_high=float(ds.odd_peak_height_high),
                   position=float(ds.odd_peak_position), p_true=p_true,
                   p_low=float(ds.odd_peak_position_low), p_high=float(ds.odd_peak_position_high),
                   band_covers=bool(ds.modulus_imag_low[i] <= truth.imag[i]
                                    <= ds.modulus_imag_high[i]),
                   ke=ds.attrs["ke_per_s"], ko=ds.attrs["ko_per_s"], kn=ds.attrs["kn_per_s"],
                   kno=ds.attrs["kno_per_s"], noise_um=noise_um)
        rows.append(row)
        print(" ".join(f"{k}={v:.4g}" if isinstance(v, float) else f"{k}={v}"
                       for k, v in row.items()), flush=True)
    h = np.array([r["height"] for r in rows])
    t = np.array([r["h_true"] for r in rows])
    print(f"\n{condition}: {n_seeds} seeds; band covers the true Im at its peak in "
          f"{np.mean([r['band_covers'] for r in rows]):.0%}; peak height bias "
          f"{np.mean(h / t - 1):+.1%} (scatter {np.std(h / t):.1%}); height interval covers "
          f"{np.mean([r['h_low'] <= r['h_true'] <= r['h_high'] for r in rows]):.0%}; position "
          "interval covers "
          f"{np.mean([r['p_low'] <= r['p_true'] <= r['p_high'] for r in rows]):.0%}")
    truth = record_of(condition, 0).attrs
    for name, true in ((k, truth[k]) for k in ("ke", "ko", "kn", "kno")):
        v = np.array([r[name] for r in rows])
        print(f"{name}: mean {v.mean():.4g} (truth {true:g}), scatter {v.std(ddof=1):.3g}")


if __name__ == "__main__":
    main(sys.argv[1], int(sys.argv[2]))
