"""A 3-D Stokeslet step of the public cell against its own limit: one Cholesky
factorisation of its point-mobility matrix.

    python benchmarks/bench_swimming_3d.py

The cell's centreline (100 points on 46 um, a frame of the shipped record) with
Stokeslets no further apart than the blob radius along it (0.25 um: 3 per segment, 296
outside the head) and the human head of 300 surface points: one force- and torque-free
solve (``rigid_velocity_3d``: assembly, factorisation, the twist) against ``cho_factor``
of the same 1788 x 1788 matrix, medians measured alternately in one process.  Goal: <= 3x.
Also: RFT with the head, and one whole Fig. 17 swim of the cell per model.
"""

import time

import numpy as np
from scipy.linalg import cho_factor

from bench_stokeslets import median_time

from oddehd.analysis.swimming_3d import (beat_phase, cell_filament, cell_head,
                                         predicted_swimming, record_nodes)
from oddehd.data.loaders import load_waveform
from oddehd.filament.head import HUMAN_HEAD_UM
from oddehd.filament.polyline import segment_points
from oddehd.filament.stokeslets import LINE_BLOB_PER_RADIUS, regularized_stokeslet
from oddehd.filament.swimming3d import rigid_velocity_3d

RECORD = "data/human_sperm/head_fixed_frame_smoothed.mat"


def main():
    record = load_waveform(RECORD, frame_rate=90.0)
    t, nodes = record_nodes(record)
    length = float(np.linalg.norm(np.diff(nodes, axis=1), axis=2).sum(axis=1).mean())
    x = nodes[100] / length
    rates = np.random.default_rng(0).normal(size=x.shape)
    head = cell_head(length, HUMAN_HEAD_UM)
    stokes = cell_filament("stokeslets_head", nodes, 0.25, head_points=300)
    k = stokes.points_per_link
    points, _ = segment_points(x, (np.arange(k) + 0.5) / k)
    keep = ~head.inside(points)
    surface, surface_eps = head.surface(300)
    all_points = np.concatenate([points[keep], surface])
    eps = np.concatenate([np.full(keep.sum(), LINE_BLOB_PER_RADIUS * stokes.filament_radius),
                          surface_eps])
    matrix = regularized_stokeslet(all_points, eps, stokes.viscosity)
    rigid_velocity_3d(stokes, x, rates, head)  # compile the numba kernel
    steps, limits = [], []
    for _ in range(7):  # alternately, so that the machine's load falls on both alike
        steps.append(median_time(lambda: rigid_velocity_3d(stokes, x, rates, head), 3))
        limits.append(median_time(lambda: cho_factor(matrix), 3))
    step, limit = float(np.median(steps)), float(np.median(limits))
    rft = cell_filament("rft_head", nodes, 0.25)
    rft_step = median_time(lambda: rigid_velocity_3d(rft, x, rates, head), 50)
    print(f"3-D Stokeslet step of the cell ({keep.sum()} flagellum + 300 head points, "
          f"{matrix.shape[0]} x {matrix.shape[0]}): {1e3 * step:.1f} ms; one Cholesky "
          f"factorisation: {1e3 * limit:.1f} ms; ratio {step / limit:.2f} (goal <= 3)")
    print(f"  RFT + head step: {1e3 * rft_step:.2f} ms")
    phase = beat_phase(record)
    for model in ("rft", "rft_head", "stokeslets_head"):
        start = time.perf_counter()
        predicted_swimming(record, phase, model, head_points=150)
        print(f"  one swim of the record ({model}, 32 phases, 150 head points): "
              f"{time.perf_counter() - start:.2f} s")


if __name__ == "__main__":
    main()
