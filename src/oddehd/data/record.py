"""A record on its way to the pipeline: as read, denoised along the flagellum
(:mod:`oddehd.data.denoise`), and in the cell's frame (:mod:`oddehd.data.frames`)."""

from __future__ import annotations

from typing import NamedTuple

import xarray as xr

from .denoise import denoise_centrelines
from .frames import body_frame

__all__ = ["PreparedRecord", "prepare_record"]


class PreparedRecord(NamedTuple):
    """A record on its way to the pipeline: as read, denoised (in its own frame), and in
    the cell's frame (what the pipeline uses)."""

    data: xr.Dataset
    denoised: xr.Dataset
    record: xr.Dataset


def prepare_record(data, *, denoise="spline", frame="auto", path="waveform"):
    """A record as read, denoised and in the cell's frame.

    Parameters
    ----------
    data : xarray.Dataset
        As :func:`oddehd.data.loaders.load_waveform` reads it.
    denoise : {"spline", "none"}
        :func:`oddehd.data.denoise.denoise_centrelines`.
    frame : {"auto", "body", "lab"}
        :func:`oddehd.data.frames.body_frame`.
    path : str
        Named in warnings and errors.

    Returns
    -------
    PreparedRecord
    """
    denoised = denoise_centrelines(data, denoise, path)
    return PreparedRecord(data, denoised, body_frame(denoised, frame, path))
