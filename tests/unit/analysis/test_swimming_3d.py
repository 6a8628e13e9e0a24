"""A cell's 3-D swimming from its record (oddehd.analysis.swimming_3d, ``oddehd swim``):
the measures against closed forms, the synthetic twin (a known beat, its path by the same
solver at another discretisation) recovered from a record made like the public cell's
(90 fps, 272 frames, 100 points on 46 um, correlated tracking error and outliers; in the
cell's frame and in a moving, rolling laboratory frame), invariance under a mirror image
and the length unit; the coverage of the bands over many seeds in the validation tier."""

import numpy as np
import pytest
import xarray as xr
from helpers.cli import oddehd_cli

from oddehd.analysis.swimming_3d import cell_filament, cell_head, swimming_3d_dataset
from oddehd.analysis.swimming_measures import beat_measures, path_measures
from oddehd.data.record import prepare_record
from oddehd.data.synthetic_errors import TrackerErrors
from oddehd.data.synthetic_swimmer import SpatialBeat, swimmer_record
from oddehd.filament.swimming3d import integrate_path, periodic_twist

pytestmark = pytest.mark.xdist_group("test_swimming_3d")

BEAT = SpatialBeat()
N_FRAMES, FPS = 272, 90.0
#: The public raw record's kind of error (docs/raw_records.md): correlated along the
#: flagellum, growing to the tip, with outliers.
ERRORS = TrackerErrors(correlated_um=0.15, correlation_um=1.24, tip_factor=1.3,
                       outlier_fraction=0.002)
MEASURED = ("net_progress", "path_speed", "roll_rate")


def test_the_measures_of_a_helical_path_are_its_closed_forms():
    """A helix of radius R and pitch P per period, 9 frames a period: net progress over
    whole periods is P f, the one-period moving mean removes the helix (path speed P f
    too), and a roll at a constant rate is its slope; each beat alike."""
    f, pitch, radius = 10.0, 2.0, 1.5
    t = np.arange(9 * 20 + 1) / (9 * f)
    phase = 2 * np.pi * f * t
    path = np.column_stack([pitch * f * t, radius * np.cos(phase), radius * np.sin(phase)])
    net, speed = path_measures(t, path, 9)
    assert net == pytest.approx(pitch * f, rel=1e-12)
    assert speed == pytest.approx(pitch * f, rel=1e-12)
    beats = beat_measures(t, path, -2 * np.pi * 3.0 * t, f, 9)
    np.testing.assert_allclose(beats["roll_rate"], -3.0, rtol=1e-12)
    np.testing.assert_allclose(beats["net_progress"], pitch * f, rtol=1e-9)


@pytest.fixture(scope="module")
def truth():
    """The twin's path by the solver from the analytic beat at 300 points, its twist at
    64 phases, RK4 at 16 steps a frame (the records have 100 points, the command 32
    phases and 2 steps a frame): positions (um) and rotations at the frames, and the
    measures."""
    nodes = np.array([BEAT.centreline(0.0, 300)[0]])
    filament = cell_filament("rft_head", nodes, 0.25)
    swim = integrate_path(periodic_twist(filament, BEAT, cell_head(BEAT.length_um), 64), 0.0,
                          (N_FRAMES - 1) / FPS, 16 * (N_FRAMES - 1)
                          ).isel(time=slice(None, None, 16))
    t, omega = swim.time.values, swim.angular_velocity.values[:, 0]
    roll = np.concatenate([[0.0], np.cumsum(np.diff(t) * (omega[1:] + omega[:-1]) / 2)])
    position = swim.position.values * BEAT.length_um
    net, speed = path_measures(t, position, 9)
    return {"position": position, "rotation": swim.rotation.values,
            "net_progress": net, "path_speed": speed,
            "roll_rate": np.polyfit(t, roll, 1)[0] / (2 * np.pi)}


def twin(seed, truth=None, noise_um=0.1):
    """The twin's record: in the cell's frame, or (given the truth) in the laboratory."""
    lab = {} if truth is None else {"positions_um": truth["position"],
                                    "rotations": truth["rotation"]}
    return swimmer_record(BEAT, n_frames=N_FRAMES, frame_rate=FPS, tracking_noise_um=noise_um,
                          errors=ERRORS, seed=seed, **lab)


def recovered(seed, truth, n_blocks=4):
    lab = prepare_record(twin(seed, truth), frame="lab", path="lab twin")
    return swimming_3d_dataset(lab.record, lab.denoised, frame_rate=FPS, models=("rft_head",),
                               head_scales=(1.0,), n_blocks=n_blocks)


def test_one_seed_of_the_twin_recovers_its_speeds_and_roll(truth):
    """From the laboratory-frame twin (into the cell's frame by its head vectors): the
    predicted net progress, path speed and roll rate within 2 % of the truth, and the
    measured ones (its junction's path, its head's roll) within 0.5 %."""
    ds = recovered(0, truth)
    for name in MEASURED:
        assert float(ds[name].squeeze()) == pytest.approx(truth[name], rel=0.02), name
        assert float(ds[f"measured_{name}"]) == pytest.approx(truth[name], rel=0.005), name
    assert abs(truth["net_progress"]) > 10 and abs(truth["roll_rate"]) > 5  # it swims, rolls


@pytest.mark.validation
def test_the_bands_cover_the_twins_truth_over_twenty_seeds(truth):
    """Twenty seeds: every prediction within 2 % of the truth, and the 95 % bands (four
    blocks of the record, Student's t) cover it in at least 85 % of the 60 cases
    (measured 92 %: the tracking noise's bias, -0.3 % on the net progress, is of the
    bands' size)."""
    covered = []
    for seed in range(20):
        ds = recovered(seed, truth)
        for name in MEASURED:
            value = float(ds[name].squeeze())
            low, high = sorted((float(ds[f"{name}_low"].squeeze()),
                                float(ds[f"{name}_high"].squeeze())))
            assert value == pytest.approx(truth[name], rel=0.02), (seed, name)
            covered.append(low <= truth[name] <= high)
    assert np.mean(covered) >= 0.85, np.mean(covered)


def test_a_mirror_image_and_another_length_unit_swim_alike(tmp_path):
    """The record's mirror image (z -> -z) swims at the same speeds and rolls the other
    way; the same record in mm (``oddehd swim``) gives the same numbers.  The twin's
    chiral beat is found to be in the cell's frame (``--frame auto``)."""
    body = prepare_record(twin(1)).record
    assert body.attrs["frame"] == "body" and body.attrs["frame_roll_turns"] == 0.0
    mirror = body.assign(z=-body.z)
    kw = {"frame_rate": FPS, "models": ("rft_head",), "head_scales": (1.0,), "n_blocks": 2}
    a, b = swimming_3d_dataset(body, None, **kw), swimming_3d_dataset(mirror, None, **kw)
    for name in ("net_progress", "path_speed"):
        assert float(b[name].squeeze()) == pytest.approx(float(a[name].squeeze()), rel=1e-6)
    assert float(b.roll_rate.squeeze()) == pytest.approx(-float(a.roll_rate.squeeze()),
                                                         rel=1e-6)
    record = twin(1)
    um, mm = tmp_path / "um.nc", tmp_path / "mm.nc"
    record.to_netcdf(um)
    record.assign({k: (record[k] / 1000).assign_attrs(units="mm") for k in "xyz"}
                  ).to_netcdf(mm)
    outs = []
    for source in (um, mm):
        out = tmp_path / f"{source.stem}_swim.nc"
        run = oddehd_cli("swim", source, "-o", out, "--model", "rft_head", "--n-blocks", "2")
        assert run.returncode == 0, run.stderr
        outs.append(xr.load_dataset(out))
    for name in MEASURED:
        np.testing.assert_allclose(outs[1][name], outs[0][name], rtol=1e-9)


def test_oddehd_swim_recovers_the_laboratory_twin_and_refuses_in_one_line(truth, tmp_path):
    source, out, png = tmp_path / "lab.nc", tmp_path / "swim.nc", tmp_path / "swim.png"
    twin(2, truth).to_netcdf(source)
    run = oddehd_cli("swim", source, "-o", out, "--plot", png, "--model", "rft_head",
                     "--model", "rft")
    assert run.returncode == 0, run.stderr
    ds = xr.load_dataset(out)
    assert list(ds.model.values) == ["rft_head", "rft"]
    for name in MEASURED:
        assert float(ds[name].sel(model="rft_head", head_scale=1.0)) == pytest.approx(
            truth[name], rel=0.02), name
        assert ds[name].attrs["units"] in ("um s-1", "Hz")
    assert ds.attrs["frame"] == "lab" and png.read_bytes().startswith(b"\x89PNG")
    flat = twin(2).drop_vars("z")
    flat.to_netcdf(tmp_path / "flat.nc")
    bad = oddehd_cli("swim", tmp_path / "flat.nc", "-o", tmp_path / "no.nc")
    assert bad.returncode == 2 and "3-D swimming needs" in bad.stderr
    assert len(bad.stderr.strip().splitlines()) == 1 and not (tmp_path / "no.nc").exists()
    bad = oddehd_cli("swim", source, "-o", tmp_path / "no.nc", "--head-size", "0")
    assert bad.returncode == 2 and "--head-size must be positive" in bad.stderr
