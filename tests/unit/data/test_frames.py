"""A laboratory-frame record brought into the cell's frame (oddehd.data.frames), against
the same beat recorded in the cell's frame."""

import warnings

import numpy as np
import pytest

from oddehd.data.centreline import data_waveform
from oddehd.data.frames import body_frame, frame_evidence, roll_from_beat
from oddehd.errors import FrameError
from oddehd.errors import WaveformWarning
from oddehd.data.synthetic import LabMotion, TrackerErrors, public_record_twin
from oddehd.data.record import checked_basis

CLEAN = dict(tracking_noise_um=0.0, errors=TrackerErrors())


def points(ds):
    return np.stack([ds[k].values for k in ("x", "y", "z") if k in ds], axis=-1)


def test_with_the_head_vectors_the_cell_frame_is_exact():
    """The beat in the cell's frame, seen from a swimming, turning, rolling laboratory
    frame with the head's vectors: transformed back, the points are the cell frame's
    (with z = 0) to rounding."""
    body = public_record_twin(3, **CLEAN)
    lab = public_record_twin(3, lab=LabMotion(head="vectors"), **CLEAN)
    out = body_frame(lab.drop_vars("q_true"))
    assert out.attrs["frame"] == "lab" and out.attrs["frame_roll_source"] == "head_normal"
    expected = np.concatenate([points(body), np.zeros(points(body).shape[:2] + (1,))], axis=2)
    expected -= expected[:, :1]
    assert np.abs(points(out) - expected).max() < 1e-9 * 46


@pytest.mark.parametrize("head", ["roll_angle", None])
def test_without_the_head_vectors_the_beat_is_the_same(head):
    """With the roll angle only, or nothing (the roll from the beat), the axis is the
    proximal flagellum's and the frame is not the cell's exactly; the beat's relative
    angles, frequency and direction are: within 1 % of the cell frame's."""
    body = public_record_twin(3, **CLEAN).drop_vars("q_true")
    lab = public_record_twin(3, lab=LabMotion(head=head, wobble_deg=0.0), **CLEAN)
    out = body_frame(lab.drop_vars("q_true"))
    assert out.attrs["frame"] == "lab"
    source = {"roll_angle": "head_roll_angle", None: "the beat"}[head]
    assert out.attrs["frame_roll_source"].startswith(source)
    a, b = (checked_basis(r, "r", 40, 5, None) for r in (body, out))
    assert b[1].attrs["beat_frequency"] == pytest.approx(a[1].attrs["beat_frequency"], rel=1e-3)
    assert b[1].attrs["wave_direction"] == a[1].attrs["wave_direction"]
    assert b[1].attrs["variance_two_modes"] == pytest.approx(a[1].attrs["variance_two_modes"],
                                                             abs=0.01)
    # The projection plane is found up to its mirror image (sigma -> -sigma).
    difference = min(np.abs(b[0].sigma.values - sign * a[0].sigma.values).max()
                     for sign in (1, -1))
    assert difference < 0.02 * np.abs(a[0].sigma.values).max()


def test_the_roll_is_found_from_the_beat():
    """The triplet of the perpendicular displacement's spectrum: its middle peak is the
    roll (within 0.2 %), its half span the beat."""
    lab = public_record_twin(4, lab=LabMotion(head=None, wobble_deg=0.0, roll_hz=-5.3),
                             **CLEAN)
    pts = points(lab)
    axis = pts[:, 5] - pts[:, 0]
    axis /= np.linalg.norm(axis, axis=1, keepdims=True)
    found = roll_from_beat(pts, axis, lab.time.values)
    assert found["rate_hz"] == pytest.approx(-5.3, rel=2e-3)
    phase = np.unwrap(np.arctan2(lab.q_true.values[:, 1], lab.q_true.values[:, 0]))
    beat = np.polyfit(lab.time.values, phase, 1)[0] / (2 * np.pi)
    assert found["beat_hz"] == pytest.approx(beat, rel=0.05)


def test_the_frame_is_detected():
    body = public_record_twin(1).drop_vars("q_true")
    lab = public_record_twin(1, lab=LabMotion()).drop_vars("q_true")
    assert frame_evidence(body)["kind"] == "body"
    evidence = frame_evidence(lab)
    assert evidence["kind"] == "lab"
    assert evidence["junction_travel_um"] == pytest.approx(21.7 * 3.0, rel=0.1)
    assert evidence["roll_turns"] == pytest.approx(-7.09 * 3.01, rel=0.01)
    assert body_frame(body).attrs["frame"] == "body"


def test_a_failed_frame_neither_warns_nor_moves_the_evidence():
    """A frame the denoiser dropped (NaN) has no axis: no 0/0 of a zeroed frame's
    chord (a RuntimeWarning, seen on the twins) and the evidence of the other frames."""
    lab = public_record_twin(1, lab=LabMotion()).drop_vars("q_true")
    failed = lab.copy(deep=True)
    for k in ("x", "y", "z"):
        failed[k][dict(time=100)] = np.nan
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        evidence = frame_evidence(failed)
    whole = frame_evidence(lab)
    assert evidence["kind"] == whole["kind"] == "lab"
    assert evidence["roll_turns"] == pytest.approx(whole["roll_turns"], rel=1e-2)
    assert evidence["junction_travel_um"] == pytest.approx(whole["junction_travel_um"],
                                                           rel=1e-2)



@pytest.mark.parametrize("head", ["roll_angle", None])
def test_a_failed_frame_neither_warns_nor_moves_the_cell_frame(head):
    """Brought into the cell's frame with the axis from the proximal flagellum, a failed
    frame stays NaN without a RuntimeWarning (the chord of a zeroed frame was 0/0), and
    the other frames land where they land without it: to rounding along and about the
    axis, and within 2 degrees of roll about it (the roll read off the beat's spectrum
    moves by 1e-4 of its rate without the frame)."""
    lab = public_record_twin(1, lab=LabMotion(head=head)).drop_vars("q_true")
    failed = lab.copy(deep=True)
    for k in ("x", "y", "z"):
        failed[k][dict(time=100)] = np.nan
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", WaveformWarning)
        whole = points(body_frame(lab))
        warnings.simplefilter("error", RuntimeWarning)
        out = points(body_frame(failed))
    assert np.isnan(out[100]).all() and np.isfinite(np.delete(out, 100, axis=0)).all()
    out, whole = (np.delete(p, 100, axis=0) for p in (out, whole))
    np.testing.assert_allclose(out[..., 0], whole[..., 0], rtol=0, atol=1e-9 * 46)
    radius = np.hypot(whole[..., 1], whole[..., 2])
    np.testing.assert_allclose(np.hypot(out[..., 1], out[..., 2]), radius, rtol=0,
                               atol=1e-9 * 46)
    turn = np.angle((out[..., 1] + 1j * out[..., 2]) * (whole[..., 1] - 1j * whole[..., 2]))
    assert np.degrees(np.abs(turn[radius > 0.5])).max() < 2.0


def _chiral(roll_hz=0.0):
    """The 3-D twin's chiral beat (no mean shape, odd harmonics) in the cell's frame,
    rolled about x at ``roll_hz``."""
    from scipy.spatial.transform import Rotation

    from oddehd.data.synthetic_swimmer import SpatialBeat, swimmer_record

    rec = swimmer_record(SpatialBeat(), n_frames=272, frame_rate=90.0,
                         tracking_noise_um=0.0, seed=1)
    turn = Rotation.from_rotvec(np.outer(2 * np.pi * roll_hz * rec.time.values,
                                         [1.0, 0.0, 0.0])).as_matrix()
    moved = np.einsum("tij,tpj->tpi", turn, points(rec))
    return rec.assign({k: (("time", "point"), moved[..., c]) for c, k in enumerate("xyz")})


def test_a_chiral_beat_in_the_cells_frame_is_not_read_as_a_roll():
    """Its lines at +-f (the strongest, 10.26 Hz) are a beat that does not roll.  Before,
    a strong line's sidelobes (f +- 0.45 Hz) passed for a triplet, then its harmonics
    (-3f, -f, f): a roll at the beat frequency, taken for a laboratory frame."""
    record = _chiral()
    pts = points(record)
    axis = pts[:, 5] - pts[:, 0]
    axis /= np.linalg.norm(axis, axis=1, keepdims=True)
    found = roll_from_beat(pts, axis, record.time.values)
    assert found["rate_hz"] == 0.0
    assert found["beat_hz"] == pytest.approx(10.26, rel=0.01)
    evidence = frame_evidence(record)
    assert evidence["kind"] == "body" and evidence["roll_turns"] == 0.0


def test_a_rolling_beat_whose_roll_cannot_be_read_is_not_taken_silently():
    """The same beat rolled at -7 Hz has no mean shape to mark the roll (no triplet) and
    its lines at -7 +- 10.26 Hz are no +-f pair: no roll is read, and a record whose
    junction and axis are fixed is then taken as the cell's frame with a warning that
    names what would tell."""
    record = _chiral(-7.0)
    assert np.isnan(frame_evidence(record)["roll_turns"])
    with pytest.warns(WaveformWarning, match="whether it rolls cannot be read"):
        assert body_frame(record, path="rolled.nc").attrs["frame"] == "body"


def test_a_record_whose_roll_cannot_be_found_is_refused_naming_what_would_do():
    """A flagellum that swims without a beat to see (straight, translating): no triplet
    in the spectrum, no roll."""
    rec = public_record_twin(2, lab=LabMotion(head=None), **CLEAN).drop_vars("q_true")
    t = rec.time.values[:, None]
    s = np.linspace(0.0, 46.0, rec.sizes["point"])[None, :]
    noise = np.random.default_rng(0).standard_normal((3,) + rec.x.shape) * 1e-3
    straight = rec.assign(x=(("time", "point"), s + 20.0 * t + noise[0]),
                          y=(("time", "point"), 0.1 * s + noise[1]),
                          z=(("time", "point"), 0.0 * s + noise[2]))
    with pytest.raises(FrameError, match="head_tangent with head_normal, or head_roll_angle"):
        body_frame(straight, path="lab.nc")


def test_a_laboratory_record_taken_as_the_cells_is_not_silent():
    lab = public_record_twin(1, lab=LabMotion()).drop_vars("q_true")
    with pytest.warns(WaveformWarning, match="looks like a laboratory frame"):
        out = body_frame(lab, "body", path="lab.nc")
    assert out.attrs["frame"] == "body"


def test_a_tangent_angle_record_has_no_frame_to_move():
    angles = data_waveform(public_record_twin(1).drop_vars("q_true"), 20).rename(
        sigma="tangent_angle")
    assert body_frame(angles) is angles
    with pytest.raises(FrameError, match="no points"):
        body_frame(angles, "lab")
