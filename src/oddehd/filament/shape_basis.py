"""The shape basis of the filament: ``sigma = sigma0 + W q``, the apparent shape
coordinates ``q`` of the relative angles ``sigma`` (paper Eq. I01).  Principal component
analysis of a waveform makes one (:func:`oddehd.data.shape_basis.pca_basis`); the
mechanics read ``sigma0`` and ``W`` from it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt
import xarray as xr

__all__ = ["ShapeBasis"]


@dataclass(frozen=True)
class ShapeBasis:
    """A shape basis: ``sigma = sigma0 + W q``.

    Parameters
    ----------
    sigma0 : xarray.DataArray
        The reference (time-averaged) shape on ``s``, in rad.
    W : xarray.DataArray
        The basis on (``s``, ``mode``); its columns are the modes (orthonormal from
        :func:`pca_basis`, the first two scaled by :meth:`scaled_to_mean_orbit`).
    explained_variance : xarray.DataArray, optional
        The fraction of the waveform's variance in each mode, on ``mode`` (a basis
        known in advance, such as a synthetic record's, has none).
    """

    sigma0: xr.DataArray
    W: xr.DataArray
    explained_variance: xr.DataArray | None = None

    @classmethod
    def from_dataset(cls, ds: xr.Dataset | ShapeBasis) -> ShapeBasis:
        """The basis held by a Dataset (a basis file: ``sigma0`` on ``s``, ``W`` on
        (``s``, ``mode``), optionally ``explained_variance`` on ``mode``); a ShapeBasis is
        itself."""
        if isinstance(ds, ShapeBasis):
            return ds
        for name, dims in (("sigma0", ("s",)), ("W", ("s", "mode")),
                           ("explained_variance", ("mode",))):
            if name not in ds:
                if name == "explained_variance":
                    continue
                raise ValueError(f"a shape basis needs the variable {name!r}; the dataset "
                                 f"has {sorted(map(str, ds.data_vars))}")
            if ds[name].dims != dims:
                raise ValueError(f"the shape basis' {name} must be on {dims}, "
                                 f"got {ds[name].dims}")
        return cls(ds.sigma0, ds.W, ds.get("explained_variance"))

    def to_dataset(self) -> xr.Dataset:
        """``sigma0``, ``W`` and ``explained_variance`` (where known) as one Dataset."""
        parts = {"sigma0": self.sigma0, "W": self.W}
        if self.explained_variance is not None:
            parts["explained_variance"] = self.explained_variance
        return xr.Dataset(parts)

    @property
    def s(self) -> xr.DataArray:
        """Arc length of the joints."""
        return self.sigma0.s

    @property
    def mode(self) -> xr.DataArray:
        """The modes' indices (1, 2, ...)."""
        return self.W.mode

    def project(self, sigma: xr.DataArray) -> xr.DataArray:
        """Apparent coordinates ``q = W^{-1} (sigma - sigma0)`` of each frame.

        ``W^{-1}`` (Eq. I01), not ``W^T``, so that a non-orthonormal basis works too.

        Returns
        -------
        xarray.DataArray
            ``q`` on dims (``time``, ``mode``).
        """
        dev = (sigma - self.sigma0).transpose("time", "s").values
        q = np.linalg.solve(self.W.values, dev.T).T
        return xr.DataArray(
            q,
            dims=("time", "mode"),
            coords={"time": sigma.time, "mode": self.mode},
            name="q",
            attrs={"long_name": "apparent shape coordinates", "units": "1"},
        )

    def circle_shapes(self, r: float, phi: npt.ArrayLike) -> np.ndarray:
        """Shapes ``sigma0 + W (r cos phi, r sin phi, 0, ...)`` on a circle in (q1, q2).

        Returns
        -------
        numpy.ndarray, shape (len(phi), n_joints)
        """
        phi = np.atleast_1d(np.asarray(phi, dtype=float))
        w2 = self.W.values[:, :2]
        q = r * np.stack([np.cos(phi), np.sin(phi)], axis=-1)
        return self.sigma0.values + q @ w2.T

    def scaled_to_mean_orbit(self, q: xr.DataArray) -> tuple[ShapeBasis, float]:
        """The first two modes scaled so that the data's mean orbit radius becomes 1.

        The basis is then not orthonormal (``W^{-1}`` is used throughout); the
        unit circle of the scaled coordinates is the data's mean orbit.

        Parameters
        ----------
        q : xarray.DataArray
            The data's coordinates in this basis (:meth:`project`).

        Returns
        -------
        (ShapeBasis, float)
            Scaled basis and the mean radius of the data in this basis.
        """
        radius = float(np.nanmean(np.hypot(q.sel(mode=1), q.sel(mode=2))))
        w = self.W.copy(deep=True)
        w[:, :2] = self.W[:, :2] * radius
        return ShapeBasis(self.sigma0, w, self.explained_variance), radius
