"""The cell's own frame: a record from the laboratory brought into a co-moving frame.

The theory needs the beat in a frame that moves with the cell: the head-flagellum
junction fixed, the head's axis fixed, the roll about that axis removed.  A record in
the laboratory frame (the junction travels, or the proximal flagellum turns, or the
beat's pattern rotates about the axis) is transformed, frame by frame, to

- origin: the junction (point 0);
- x: the head's axis, ``head_tangent`` where the record has it, else the direction of
  the proximal flagellum (the chord from the junction to the point
  :data:`PROXIMAL_UM` along it; within 10 degrees of the head's axis in the public
  record, whose head vectors are known);
- y, z: the head normal and binormal where the record has them; else the laboratory
  z axis projected perpendicular to x, turned about x by the roll: ``head_roll_angle``
  where the record has it, else the roll found from the beat itself.

**The roll from the beat.** Let ``c(s, t)`` be the flagellum's displacement
perpendicular to its axis as a complex number (in the laboratory's reference
directions).  A beat ``w(s, t)`` in the cell's frame, rolled by ``phi(t) = Omega t``,
appears as ``c = e^{i Omega t} w``: its mean shape at the frequency ``Omega / 2 pi``
and the beat's two circular components at ``(Omega +- omega) / 2 pi``.  The spectrum
of ``c`` (summed over the flagellum) has that symmetric triplet; its middle peak is
the roll rate (refined by a parabola).  Lines at ``+-f`` with the strongest among them
are a beat that does not roll (its mean shape may not show), and a reading is kept only
if the beat it implies (half the triplet's span) is a line of the squared distance
from the axis, ``|c|^2``, which the roll does not change.  The lines are found in
Hann-windowed spectra, so that a strong line's sidelobes do not pass for lines of their
own.  In the public lab-frame record the peaks are
at 3.15, -7.09 and -17.34 Hz: a roll of -7.09 Hz (the head's own spin angle gives
-7.093 Hz) and a beat of 10.25 Hz.  The roll so found has a constant rate: the head's
wobble about it (19 degrees rms in the public record) stays in the beat.  Without a
triplet the roll cannot be found and the record is refused, naming what would make
it possible.
"""

from __future__ import annotations

import warnings

from typing import Any

import numpy as np
import xarray as xr

from .denoise import coordinates
from ..errors import WaveformWarning
from ..errors import FrameError

__all__ = ["FRAMES", "PROXIMAL_UM", "JUNCTION_TRAVEL_UM", "AXIS_TURN_DEG", "ROLL_TURNS",
           "PEAK_SEPARATION", "frame_evidence", "roll_from_beat", "body_frame"]

#: How a record's frame is taken: detected, or given.
FRAMES = ("auto", "body", "lab")
#: Arclength (um) of the proximal chord that stands for the head's axis.
PROXIMAL_UM = 3.0
#: A junction that moves further than this (um) is not fixed: a laboratory frame.
JUNCTION_TRAVEL_UM = 2.0
#: A proximal axis whose direction turns by more than this between the first and last
#: quarter of the record (degrees) is not fixed.
AXIS_TURN_DEG = 30.0
#: A beat whose pattern rolls about the axis by more than this (turns over the record).
ROLL_TURNS = 0.25
#: Zero padding of the spectrum of the perpendicular displacement (a finer grid for
#: the peaks).
PADDING = 8
#: Peaks of that spectrum searched for the triplet.
N_PEAKS = 6
#: A peak counts only if it is the largest within this many resolution widths
#: (1 / duration) on either side: the Hann window's main lobe is 2 widths wide on each
#: side, and its sidelobes (down 31 dB and falling) are not lines of their own.
PEAK_SEPARATION = 2.0
#: The triplet's middle peak must stand this far above the spectrum's median.
MIN_PEAK_RATIO = 5.0


def _points(data: xr.Dataset) -> np.ndarray:
    return np.stack([data[k].transpose("time", "point").values for k in coordinates(data)],
                    axis=-1)


def _proximal_axis(points: np.ndarray, scale: float) -> np.ndarray:
    """Unit chord from the junction to the point :data:`PROXIMAL_UM` along each frame;
    NaN on a failed frame (NaN points)."""
    ok = np.all(np.isfinite(points), axis=(1, 2))
    good = points[ok]
    seg = np.linalg.norm(np.diff(good, axis=1), axis=2)
    s = np.concatenate([np.zeros((good.shape[0], 1)), np.cumsum(seg, axis=1)], axis=1)
    far = np.maximum(np.argmin(np.abs(s * scale - PROXIMAL_UM), axis=1), 1)
    chord = good[np.arange(good.shape[0]), far] - good[:, 0]
    axis = np.full((points.shape[0], 3), np.nan)
    axis[ok] = chord / np.linalg.norm(chord, axis=1, keepdims=True)
    return axis


def _reference(axis: np.ndarray,
               prefer: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """A laboratory direction perpendicular to each frame's axis: ``prefer`` (the z axis
    for a roll angle measured from it), else the laboratory axis furthest from the
    mean axis; and the second direction ``axis x reference``."""
    if prefer is None:
        mean = np.nanmean(axis, axis=0)
        prefer = np.eye(3)[int(np.argmin(np.abs(mean)))]
    ref = prefer - (axis @ prefer)[:, None] * axis
    ref /= np.linalg.norm(ref, axis=1, keepdims=True)
    return ref, np.cross(axis, ref)


def _lines(freq: np.ndarray, power: np.ndarray, resolution: float) -> list[int]:
    """The :data:`N_PEAKS` strongest local maxima of ``power``, each the largest within
    :data:`PEAK_SEPARATION` resolution widths."""
    inner = np.flatnonzero((power[1:-1] > power[:-2]) & (power[1:-1] >= power[2:])) + 1
    lines: list[int] = []
    for i in inner[np.argsort(power[inner])[::-1]]:  # the strongest first
        if all(abs(freq[i] - freq[k]) > PEAK_SEPARATION * resolution for k in lines):
            lines.append(int(i))
    return lines[:N_PEAKS]


def roll_from_beat(points: np.ndarray, axis: np.ndarray,
                   time: np.ndarray) -> dict[str, Any] | None:
    """The roll rate about ``axis`` from the triplet of the perpendicular displacement's
    spectrum (module docstring).

    Parameters
    ----------
    points : numpy.ndarray, shape (time, point, 3)
        Centrelines (NaN frames are left out of the spectrum).
    axis : numpy.ndarray, shape (time, 3)
        Unit axis of each frame.
    time : numpy.ndarray
        Uniform, in s.

    Returns
    -------
    dict or None
        ``rate_hz`` (the roll: the angle of the pattern about the axis grows at
        ``2 pi rate_hz``; 0 for lines at +-f, one of them the strongest: a beat that
        does not roll), ``beat_hz`` (half the triplet's span), ``peak_ratio`` (the middle
        peak over the spectrum's median), ``reference`` (the laboratory direction the
        angle is measured from); None without a triplet or such a pair, or where the
        beat it implies is not a line of the squared distance from the axis.
    """
    ok = np.all(np.isfinite(points), axis=(1, 2))
    ref, second = _reference(np.where(ok[:, None], axis, np.nan))
    rel = np.nan_to_num(points - points[:, :1])
    c = np.einsum("tpi,ti->tp", rel, np.nan_to_num(ref)) + 1j * np.einsum(
        "tpi,ti->tp", rel, np.nan_to_num(second))
    distance = np.where(ok[:, None], np.abs(c) ** 2, 0.0)
    distance = np.where(ok[:, None], distance - distance[ok].mean(axis=0), 0.0)
    n = c.shape[0] * PADDING
    hann = np.hanning(c.shape[0])[:, None]
    # The lines are found in Hann-windowed spectra: in the plain one a strong line's
    # sidelobes (13-24 dB down, 1.4-4.5 widths out) passed for a triplet about it (a
    # chiral beat in the cell's frame read as a roll at the beat frequency).  The roll's
    # rate is then read off the plain spectrum, which weighs every frame alike.
    plain, power, invariant = (np.sum(np.abs(np.fft.fft(x, n=n, axis=0)) ** 2, axis=1)
                               for x in (c, hann * c, hann * distance))
    dt = float(np.median(np.diff(time)))
    freq = np.fft.fftfreq(n, dt)
    order = np.argsort(freq)
    freq, power, plain, invariant = freq[order], power[order], plain[order], invariant[order]
    resolution = 1.0 / (c.shape[0] * dt)
    tolerance = 1.5 * resolution
    peaks, floor = _lines(freq, power, resolution), float(np.median(power))
    # The squared distance from the axis does not see the roll: its lines are the beat's
    # (its frequency and harmonics) in any frame.  A reading of the spectrum of c is
    # kept only if its beat is one of them.
    beat_lines = np.abs(freq[[i for i in _lines(freq, invariant, resolution)
                              if invariant[i] > MIN_PEAK_RATIO * np.median(invariant)]])
    sampling_hz = 1.0 / dt  # a harmonic above Nyquist shows folded

    def beat_seen(beat: float) -> bool:
        folded = [abs((m * beat + sampling_hz / 2) % sampling_hz - sampling_hz / 2)
                  for m in (1, 2)]
        return any(abs(f - line) <= tolerance for f in folded for line in beat_lines)

    best: tuple[float, int, int | None, int] | None = None
    for i in peaks:
        for k in peaks:
            if freq[k] <= freq[i] or not beat_seen(0.5 * (freq[k] - freq[i])):
                continue
            middle = 0.5 * (freq[i] + freq[k])
            if abs(middle) <= tolerance:
                # Lines at +-f, one of them the strongest: a beat that does not roll,
                # whether or not its mean shape (the middle line) shows.  A beat without
                # a mean shape would otherwise take a triplet of its harmonics
                # (-3f, -f, f) for a roll at -f.
                if peaks[0] not in (i, k):
                    continue
                score = min(power[i], power[k])
                if score > MIN_PEAK_RATIO * floor and (best is None or score > best[0]):
                    best = (score, i, None, k)
                continue
            for j in peaks:
                if j in (i, k) or abs(freq[j] - middle) > tolerance:
                    continue
                score = min(power[i], power[j], power[k])
                if power[j] > MIN_PEAK_RATIO * floor and (best is None or score > best[0]):
                    best = (score, i, j, k)
    if best is None:
        return None
    _, i, middle_line, k = best
    beat = float(0.5 * (freq[k] - freq[i]))
    if middle_line is None:
        return {"rate_hz": 0.0, "beat_hz": beat,
                "peak_ratio": float(min(power[i], power[k]) / floor), "reference": ref}
    near = np.flatnonzero(np.abs(freq - freq[middle_line]) <= tolerance)
    j_plain = int(near[np.argmax(plain[near])])
    lp = np.log(plain[j_plain - 1:j_plain + 2])
    curvature = lp[0] - 2 * lp[1] + lp[2]
    offset = 0.5 * (lp[0] - lp[2]) / curvature if curvature < 0 else 0.0
    rate = freq[j_plain] + offset * (freq[1] - freq[0])
    return {"rate_hz": float(rate), "beat_hz": beat,
            "peak_ratio": float(plain[j_plain] / np.median(plain)), "reference": ref}


def frame_evidence(data: xr.Dataset) -> dict[str, Any]:
    """Whether a centreline record is in the cell's frame, and the evidence.

    Returns
    -------
    dict
        ``junction_travel_um`` (the junction's largest distance from its first
        position), ``axis_turn_deg`` (the proximal axis's mean direction in the first
        quarter of the record against the last), ``roll_turns`` (the beat's roll over the
        record, :func:`roll_from_beat`; NaN without a triplet) and ``kind``,
        ``"body"`` or ``"lab"`` (:data:`JUNCTION_TRAVEL_UM`, :data:`AXIS_TURN_DEG`,
        :data:`ROLL_TURNS`).
    """
    from .tracking import length_scale_um

    scale = length_scale_um(data)
    points = _points(data)
    if points.shape[2] != 3:
        return {"junction_travel_um": np.nan, "axis_turn_deg": np.nan, "roll_turns": np.nan,
                "kind": "body"}  # a planar record: no third dimension to roll in
    ok = np.all(np.isfinite(points), axis=(1, 2))
    good = points[ok]
    travel = float(np.max(np.linalg.norm(good[:, 0] - good[0, 0], axis=1))) * scale
    axis_of_frames = _proximal_axis(points, scale)
    axis = axis_of_frames[ok]
    quarter = max(1, good.shape[0] // 4)
    first, last = (v / np.linalg.norm(v) for v in (axis[:quarter].mean(0), axis[-quarter:].mean(0)))
    turn = float(np.degrees(np.arccos(np.clip(first @ last, -1.0, 1.0))))
    time = data.time.values
    roll = roll_from_beat(points, axis_of_frames, time)
    turns = np.nan if roll is None else roll["rate_hz"] * float(time[-1] - time[0])
    lab = (travel > JUNCTION_TRAVEL_UM or turn > AXIS_TURN_DEG
           or abs(np.nan_to_num(turns)) > ROLL_TURNS)
    return {"junction_travel_um": travel, "axis_turn_deg": turn, "roll_turns": float(turns),
            "kind": "lab" if lab else "body"}


def body_frame(data: xr.Dataset, frame: str = "auto", path: object = "waveform") -> xr.Dataset:
    """A centreline record in the cell's frame (module docstring).

    Parameters
    ----------
    data : xarray.Dataset
        Centrelines ``x, y, z`` on (``time``, ``point``) (denoised:
        :func:`oddehd.data.denoise.denoise_centrelines`), with the head's
        orientation where the record has it (:mod:`oddehd.data.loaders`).
    frame : {"auto", "body", "lab"}
        ``"auto"`` detects the frame (:func:`frame_evidence`); ``"body"`` takes the
        record as it is; ``"lab"`` transforms it.
    path : str
        Named in errors.

    Returns
    -------
    xarray.Dataset
        The record in the cell's frame (the head variables dropped once used); the
        attributes ``frame`` (``"body"`` or ``"lab"``), ``frame_axis_source``,
        ``frame_roll_source``, the evidence (``frame_junction_travel_um`` ...) and, for a
        roll from the beat, ``frame_roll_rate_hz``.

    Raises
    ------
    FrameError
        A laboratory-frame record whose roll cannot be found.
    """
    if frame not in FRAMES:
        raise ValueError(f"frame must be one of {FRAMES}, got {frame!r}")
    if "x" not in data:
        if frame == "lab":
            raise FrameError(f"{path}: a tangent-angle record cannot be brought to the cell's "
                             "frame (it has no points); give centrelines")
        return data
    evidence = frame_evidence(data)
    kind = evidence["kind"] if frame == "auto" else frame
    if frame == "body" and evidence["kind"] == "lab":
        warnings.warn(f"{path}: the record looks like a laboratory frame (junction travel "
                      f"{evidence['junction_travel_um']:.3g} um, axis turn "
                      f"{evidence['axis_turn_deg']:.3g} deg, roll {evidence['roll_turns']:.3g} "
                      "turns) but is taken as the cell's frame (--frame body): its modulus "
                      "mixes the roll into the beat", WaveformWarning, stacklevel=2)
    if (frame == "auto" and kind == "body" and len(coordinates(data)) == 3
            and np.isnan(evidence["roll_turns"])):
        warnings.warn(f"{path}: taken as the cell's frame (its junction and axis are fixed) "
                      "although whether it rolls cannot be read off its beat (no triplet or "
                      "+-f pair in the spectrum of the perpendicular displacement); if the "
                      "cell rolls in it, give head_roll_angle, or head_tangent with "
                      "head_normal, and --frame lab", WaveformWarning, stacklevel=2)
    attrs = dict(data.attrs) | {"frame": kind} | {
        f"frame_{k}": v for k, v in evidence.items() if k != "kind"}
    if kind == "body":
        out = data.copy()
        out.attrs = attrs | {"frame_axis_source": "the record's", "frame_roll_source":
                             "the record's"}
        return out
    from .tracking import length_scale_um

    if len(coordinates(data)) != 3:
        raise FrameError(f"{path}: a planar record in a laboratory frame cannot be rolled "
                         "back: give x, y and z")
    scale = length_scale_um(data, path)
    points = _points(data)
    time = data.time.values
    if "head_tangent" in data:
        axis = data.head_tangent.transpose("time", "component").values
        attrs["frame_axis_source"] = "head_tangent"
    else:
        axis = _proximal_axis(points, scale)
        attrs["frame_axis_source"] = f"the proximal flagellum (chord over {PROXIMAL_UM:g} um)"
    if "head_normal" in data:
        normal = data.head_normal.transpose("time", "component").values
        normal = normal - np.sum(normal * axis, axis=1, keepdims=True) * axis
        normal /= np.linalg.norm(normal, axis=1, keepdims=True)
        attrs["frame_roll_source"] = "head_normal"
    else:
        if "head_roll_angle" in data:
            ref, second = _reference(axis, np.array([0.0, 0.0, 1.0]))
            roll = np.radians(data.head_roll_angle.values)
            attrs["frame_roll_source"] = "head_roll_angle"
        else:
            found = roll_from_beat(points, axis, time)
            if found is None:
                raise FrameError(
                    f"{path}: the record is in a laboratory frame (junction travel "
                    f"{evidence.get('junction_travel_um', np.nan):.3g} um, axis turn "
                    f"{evidence.get('axis_turn_deg', np.nan):.3g} deg) and its roll about "
                    "the head's axis cannot be found from the beat (no triplet in the "
                    "spectrum of the perpendicular displacement); give the head's "
                    "orientation: head_tangent with head_normal, or head_roll_angle "
                    "(docs/waveform_formats.md)")
            ref = found["reference"]
            second = np.cross(axis, ref)
            roll = 2 * np.pi * found["rate_hz"] * (time - time[0])
            attrs |= {"frame_roll_source": "the beat (constant rate from the spectrum's "
                      "triplet)", "frame_roll_rate_hz": found["rate_hz"],
                      "frame_roll_beat_hz": found["beat_hz"],
                      "frame_roll_peak_ratio": found["peak_ratio"]}
        normal = np.cos(roll)[:, None] * ref + np.sin(roll)[:, None] * second
    binormal = np.cross(axis, normal)
    rel = points - points[:, :1]
    body = np.stack([np.einsum("tpi,ti->tp", rel, v) for v in (axis, normal, binormal)],
                    axis=-1)
    if "head_roll_angle" in data:  # the roll's rate over the record, for the record
        attrs["frame_roll_rate_hz"] = float(np.polyfit(time, data.head_roll_angle.values, 1)[0]
                                            / 360.0)
    out = data.drop_vars([k for k in ("head_tangent", "head_normal", "head_binormal",
                                      "head_roll_angle", "component") if k in data.variables])
    for c, name in enumerate(("x", "y", "z")):
        out[name] = (("time", "point"), body[..., c], dict(data[name].attrs))
    out.attrs = attrs
    return out
