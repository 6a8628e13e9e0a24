"""Fig. 16: one cell, several records (the public cell: head-fixed and laboratory frame,
smoothed by its authors and raw from the tracker), each through the modulus from the
record alone (:func:`oddehd.analysis.records.modulus_from_data_file`), side by side.

The dataset (:func:`one_cell_dataset`; the plot is
:func:`oddehd.figures.from_data.plot_fig16`) lays the records' moduli with their 95 % bands
on one ``sample`` axis,
with a table (length, beat frequency, tracking noise, odd peak and its interval, the
peak per joint, whether the peak lies in the reference record's band) and one frame of
one record drawn raw, denoised and as the reference has it.  No computation beyond
arranging: every number comes from the records' own files.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
import xarray as xr

__all__ = ["TABLE", "one_cell_dataset"]

#: The table's columns: (variable, source attribute or variable, units, long name).
TABLE = (
    ("flagellum_length", "flagellum_length_um", "um", "flagellum length (denoised)"),
    ("beat_frequency", "data_beat_angular_frequency_per_s", "Hz",
     "beat frequency (phase of (q1, q2))"),
    ("tracking_noise", "tracking_noise_um", "um", "tracking noise (fourth differences)"),
    ("odd_peak_height", "odd_peak_height", "pN um2", "odd peak (extremum of Im)"),
    ("odd_peak_height_low", "odd_peak_height_low", "pN um2", "odd peak, 95 % interval low"),
    ("odd_peak_height_high", "odd_peak_height_high", "pN um2", "odd peak, 95 % interval high"),
    ("odd_peak_per_joint", "odd_peak_height_per_joint", "pN um2",
     "odd peak per joint (the rigidity of a passive filament with that modulus)"),
    ("odd_peak_position", "odd_peak_position", "1", "odd peak position, nu_hat / 2 pi"),
)
_PARTS = ("modulus_imag", "modulus_imag_low", "modulus_imag_high", "modulus_real",
          "modulus_real_low", "modulus_real_high")


def _value(ds: xr.Dataset, name: str) -> float:
    return float(ds[name]) if name in ds else float(ds.attrs.get(name, np.nan))


def _projected(record: xr.Dataset, names: Sequence[str],
               angle: float) -> tuple[np.ndarray, np.ndarray]:
    """(x, in-plane displacement) of one frame's points, on the plane through x at
    ``angle`` degrees in (y, z) (the plane a record's modulus was computed in)."""
    x = record[names[0]].values
    if names[2] in record:
        a = np.radians(angle)
        return x, np.cos(a) * record[names[1]].values + np.sin(a) * record[names[2]].values
    return x, record[names[1]].values


def one_cell_dataset(moduli: Mapping[str, xr.Dataset], records: Mapping[str, xr.Dataset],
                     reference: str, frame_sample: str, frame: int,
                     descriptions: Mapping[str, str] | None = None) -> xr.Dataset:
    """The data of Fig. 16.

    Parameters
    ----------
    moduli : mapping
        ``{sample: modulus Dataset}`` (:func:`oddehd.analysis.records.modulus_from_data_file`), all
        on one ``nu_hat`` grid.
    records : mapping
        ``{sample: record Dataset}``: the prepared record (``x, y[, z]`` in the cell's
        frame) with the points as read (``raw_x`` ...) and ``projection_angle_deg``.
    reference : str
        The sample whose band the others' peaks are compared with.
    frame_sample : str
        The sample whose frame ``frame`` is drawn raw and denoised, beside the
        reference's.
    frame : int
    descriptions : mapping, optional
        ``{sample: text}`` for the caption.

    Returns
    -------
    xarray.Dataset
        The moduli on (``sample``, ``nu_hat``) in pN um^2 with their bands; the table
        on ``sample``; ``in_reference_band`` (the peak inside the reference's 95 % band
        of Im at the peak's position); the frame's points on (``curve``, ``point``).
    """
    names = list(moduli)
    for name in (reference, frame_sample):
        if name not in moduli or name not in records:
            raise ValueError(f"sample {name!r} is not among the records {names}")
    grid = moduli[reference].nu_hat
    for name in names:
        if not np.array_equal(moduli[name].nu_hat.values, grid.values):
            raise ValueError(f"sample {name!r}: its nu_hat grid differs from {reference!r}'s")
    pn = {"units": "pN um2"}
    data: dict[str, Any] = {
        part: (("sample", "nu_hat"), np.stack([moduli[n][part].values for n in names]),
               pn | {"long_name": moduli[reference][part].attrs.get("long_name", part)})
        for part in _PARTS}
    for var, source, units, long_name in TABLE:
        values = np.array([_value(moduli[n], source) for n in names])
        if source.endswith("angular_frequency_per_s"):
            values = values / (2 * np.pi)
        data[var] = ("sample", values, {"units": units, "long_name": long_name})
    ref = moduli[reference]
    inside = []
    for n in names:
        position = _value(moduli[n], "odd_peak_position")
        i = int(np.argmin(np.abs(grid.values / (2 * np.pi) - position)))
        height = _value(moduli[n], "odd_peak_height")
        inside.append(float(ref.modulus_imag_low[i]) <= height <= float(ref.modulus_imag_high[i]))
    data["in_reference_band"] = ("sample", np.array(inside, dtype=np.int8), {
        "units": "1", "long_name": f"odd peak inside {reference}'s 95 % band of Im"})
    data["frame_kind"] = ("sample", [str(moduli[n].attrs.get("frame", "body")) for n in names],
                          {"long_name": "the record's frame as found"})
    data["roll_source"] = ("sample", [str(moduli[n].attrs.get("frame_roll_source", "")) for n in
                                      names], {"long_name": "where the roll came from"})
    # One frame: raw and denoised of frame_sample, and the reference's, in its plane.
    angle = float(records[frame_sample].attrs.get("projection_angle_deg", 0.0))
    curves = [(frame_sample, ("raw_x", "raw_y", "raw_z")), (frame_sample, ("x", "y", "z")),
              (reference, ("x", "y", "z"))]
    n_points = max(records[s].sizes["point"] for s, _ in curves)
    xs = np.full((3, n_points), np.nan)
    ys = np.full((3, n_points), np.nan)
    for c, (name, keys) in enumerate(curves):
        rec = records[name].isel(time=int(frame))
        x, y = _projected(rec, keys, angle)
        xs[c, :x.size], ys[c, :y.size] = x - x[0], y - y[0]
    um = {"units": "um"}
    data["frame_x"] = (("curve", "point"), xs, um | {"long_name": "along the head axis"})
    data["frame_y"] = (("curve", "point"), ys, um | {
        "long_name": "in the projection plane, across the head axis"})
    ds = xr.Dataset(data, coords={
        "sample": ("sample", names), "nu_hat": grid,
        "curve": ("curve", [f"{frame_sample} raw", f"{frame_sample} denoised",
                            f"{reference}"])})
    ds.attrs = {"reference": reference, "frame_sample": frame_sample, "frame": int(frame),
                "projection_angle_deg": angle, "band_level": ref.attrs.get("band_level", 0.95)}
    for n, text in (descriptions or {}).items():
        ds.attrs[f"description_{n}"] = str(text)
    return ds
