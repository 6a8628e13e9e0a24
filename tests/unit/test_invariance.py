"""An answer must not depend on how the data are held: a mirror image, the wave's
direction of travel, a moving or rotating frame, a translation, the units.  The modulus
of a record (``oddehd modulus``'s function, the paper's constants on the data's orbit)
of the public record's synthetic twin, each way."""

import numpy as np
import pytest

from oddehd.data.synthetic import LabMotion, TrackerErrors, public_record_twin
from oddehd.analysis.records import modulus_from_file

SMALL = dict(n_links=30, n_phase=16, n_nu_hat=81)
CLEAN = dict(tracking_noise_um=0.0, errors=TrackerErrors())


def modulus(record, tmp_path, name, **kwargs):
    path = tmp_path / f"{name}.nc"
    record.drop_vars([v for v in ("q_true",) if v in record]).to_netcdf(path)
    return modulus_from_file(path, **SMALL, **kwargs)


def same(a, b, rtol):
    scale = float(np.abs(a.modulus_imag).max())
    for part in ("modulus_real", "modulus_imag"):
        assert np.abs(a[part].values - b[part].values).max() < rtol * scale, part


@pytest.fixture(scope="module")
def twin():
    return public_record_twin(7)


@pytest.fixture(scope="module")
def reference(twin, tmp_path_factory):
    return modulus(twin, tmp_path_factory.mktemp("reference"), "twin")


def test_a_mirror_image_has_the_same_modulus(twin, reference, tmp_path):
    mirrored = twin.assign(y=-twin.y)
    same(reference, modulus(mirrored, tmp_path, "mirror"), 1e-9)


def test_the_wave_the_other_way_turns_the_odd_elasticity_over(twin, reference, tmp_path):
    """Time reversed, the wave travels from the tip to the base and the phase turns the
    other way: on the limit cycle (where the even elasticity ke + kn r^2 vanishes) the
    odd elasticity's whole modulus changes sign, exactly (kd = 0); the damping kd of
    the other modes is reciprocal and stays (kd = 0.1: the odd peak turns over, its
    height within 0.5 %)."""
    backwards = twin.isel(time=slice(None, None, -1)).assign_coords(time=twin.time)
    out = modulus(backwards, tmp_path, "backwards")
    assert out.attrs["wave_direction"] == "tip_to_base"
    assert reference.attrs["wave_direction"] == "base_to_tip"
    forward_odd = modulus(twin, tmp_path, "forward_odd", kd=0.0)
    backward_odd = modulus(backwards, tmp_path, "backward_odd", kd=0.0)
    scale = float(np.abs(forward_odd.modulus_imag).max())
    for part in ("modulus_real", "modulus_imag"):
        assert np.abs(backward_odd[part] + forward_odd[part]).max() < 1e-9 * scale, part
    from oddehd.analysis.peaks import modulus_extremum

    h_forward, p_forward = modulus_extremum(reference.nu_hat.values,
                                            reference.modulus_imag.values[0])
    h_back, p_back = modulus_extremum(out.nu_hat.values, out.modulus_imag.values[0])
    assert h_forward[0] > 0 > h_back[0]
    assert -h_back[0] == pytest.approx(h_forward[0], rel=5e-3)
    assert p_back[0] == pytest.approx(p_forward[0], abs=0.01)


def test_a_rotated_shifted_record_in_metres_has_the_same_modulus(twin, tmp_path):
    """A 3-D record turned about the head's axis by 23 degrees (on the projection's grid),
    shifted and in metres: the denoiser commutes with rotations, the projection finds
    the beat's plane turned by as much, and the modulus is the same to rounding."""
    rng = np.random.default_rng(9)
    z = 0.1 * rng.standard_normal(twin.x.shape)
    held = twin.assign(z=(("time", "point"), z, {"units": "um"}))
    c, s = np.cos(np.radians(23.0)), np.sin(np.radians(23.0))
    rotation = np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])
    points = np.stack([held[k].values for k in "xyz"], axis=-1)
    moved = points @ rotation.T + np.array([3.0, -2.0, 7.0])
    turned = held.copy()
    for k, name in enumerate("xyz"):
        turned[name] = (("time", "point"), 1e-6 * moved[..., k], {"units": "m"})
    a = modulus(held, tmp_path, "held", frame="body")
    b = modulus(turned, tmp_path, "turned", frame="body")
    assert b.attrs["waveform_projection_angle_deg"] == pytest.approx(
        (a.attrs["waveform_projection_angle_deg"] + 23.0) % 180.0, abs=1e-9)
    same(a, b, 1e-8)


def test_a_swimming_rolling_laboratory_record_has_the_cell_frames_modulus(tmp_path):
    """The same beat seen from the laboratory (swimming, turning, rolling; the head's
    vectors recorded exactly) and in the cell's frame: the same modulus to rounding."""
    body = public_record_twin(8, **CLEAN)
    lab = public_record_twin(8, lab=LabMotion(head="vectors"), **CLEAN)
    a, b = modulus(body, tmp_path, "body"), modulus(lab, tmp_path, "lab")
    assert b.attrs["waveform_frame"] == "lab"
    same(a, b, 1e-3)
