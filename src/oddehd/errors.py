"""The package's errors and warnings, in one place at the bottom of the layers: every
layer raises them and the command (:mod:`oddehd.cli`) and the workflow's scripts
(:mod:`oddehd.script`) turn each into one line.  Only the standard library: every layer may use it.
"""

from __future__ import annotations

import os

__all__ = ["WaveformError", "MissingVariableError", "FrameError", "WaveformWarning",
           "DenoiseWarning", "GeometryWarning", "SparseCircleWarning", "InferenceError",
           "InferenceWarning", "BudgetError", "WorkWarning", "UnreadableFileError"]


class WaveformError(ValueError):
    """A waveform or trajectory that cannot be used, with its source and the reason."""


class MissingVariableError(WaveformError):
    """A file without the variables a waveform needs."""


class FrameError(WaveformError):
    """A record whose frame cannot be brought to the cell's (the reason says which
    variables would make it possible)."""


class WaveformWarning(UserWarning):
    """A waveform that can be used, but whose results need care (the reason says why)."""


class DenoiseWarning(UserWarning):
    """A record denoised with a caveat (outliers, dropped frames, a weak noise estimate)."""


class GeometryWarning(UserWarning):
    """Phase samples left out of an average because the shape is outside the model."""


class SparseCircleWarning(UserWarning):
    """A circle's modulus is NaN: too few of its phase samples are inside the model."""


class InferenceError(ValueError):
    """SFI or JAX failed on a trajectory: the step and the cause, in one line."""


class InferenceWarning(UserWarning):
    """An estimate that cannot be formed from this trajectory (it is NaN)."""


class BudgetError(ValueError):
    """A job would need more memory than the machine has."""


class WorkWarning(UserWarning):
    """A job will take very long (it still runs; Ctrl-C stops it)."""


class UnreadableFileError(OSError):
    """A file that is missing or not readable NetCDF; ``path`` names it (so that the
    workflow's scripts can say how to rebuild it)."""

    def __init__(self, path: str | os.PathLike[str], err: BaseException | str) -> None:
        self.path = str(path)
        super().__init__(f"{path}: not a readable NetCDF file ({' '.join(str(err).split())})")
