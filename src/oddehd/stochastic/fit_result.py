"""The result of fitting the stochastic normal form to a trajectory: a typed object
whose parts a caller reads by name (the constants of one noise model and estimator as
a :class:`~oddehd.stochastic.normal_form.NormalForm`, their covariance, the noise
strengths), and ``to_dataset()`` for the labelled, CF-attributed form written to files.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
import xarray as xr

from .fit_statistics import ELASTIC, fit_variables
from .noise_models import NOISE_MODEL_REGISTRY
from .normal_form import NormalForm
from .sfi import COMPLEMENT_TERMS, NORMAL_FORM_TERMS

__all__ = ["NormalFormFit"]


@dataclass(frozen=True)
class NormalFormFit:
    """The stochastic normal form fitted to one trajectory
    (:func:`oddehd.stochastic.inference.fit_normal_form`).

    Attributes
    ----------
    noise, estimator : tuple of str
        The noise models and SFI estimator families fitted (the labels of the axes).
    elastic, elastic_stderr : mapping of str to numpy.ndarray, shape (noise, estimator)
        ``ke, ko, kn, kno`` and their standard errors.
    elastic_cov : numpy.ndarray, shape (noise, estimator, 4, 4)
        The covariance of (ke, ko, kn, kno).
    strengths : mapping of str to (numpy.ndarray, numpy.ndarray), each (estimator,)
        Each noise strength (``D``; ``D_r, D_theta``) and its standard error.
    closed_forms, closed_forms_stderr : mapping of str to numpy.ndarray
        ``entropy_production_normal_form`` and ``J_normal_form`` at the fitted
        constants, on (noise, estimator).
    entropy_sfi : mapping or None
        SFI's entropy production of the linear fit (``Sdot_debiased``,
        ``Sdot_error``), None without the linear estimator.
    J, J_stderr : float
        The data's areal velocity and its standard error.
    noise_robust_drift : numpy.ndarray of bool, shape (estimator,)
        Whether each estimator used SFI's measurement-noise-robust variant.
    pastis_kept : numpy.ndarray of bool or None
        The terms of the general cubic drift PASTIS kept (None: no selection).
    rate_units, time_units : str
    sampling_interval, samples_per_period : float
    n_samples : int
    recommended_estimator : str
    measurement_noise_variance, measurement_noise_ratio : float
        ``tr Lambda / 2`` and ``tr Lambda / (tr(D) dt)``.
    drift_noise : numpy.ndarray, shape (estimator, 2, 2, 2)
        The (D, Lambda) of each parametric drift solve (SFI's own profile; NaN for the
        linear family): what a refit of a resample holds fixed
        (:func:`oddehd.stochastic.inference.fit_constants`).
    drift_coefficients : numpy.ndarray, shape (estimator, 4)
        SFI's coefficients of each parametric drift solve (NaN for the linear family):
        where the solve of a resample's refit starts.
    """

    noise: tuple[str, ...]
    estimator: tuple[str, ...]
    elastic: Mapping[str, np.ndarray]
    elastic_stderr: Mapping[str, np.ndarray]
    elastic_cov: np.ndarray
    strengths: Mapping[str, tuple[np.ndarray, np.ndarray]]
    closed_forms: Mapping[str, np.ndarray]
    closed_forms_stderr: Mapping[str, np.ndarray]
    entropy_sfi: Mapping[str, float] | None
    J: float
    J_stderr: float
    noise_robust_drift: np.ndarray
    pastis_kept: np.ndarray | None
    rate_units: str
    time_units: str
    sampling_interval: float
    samples_per_period: float
    n_samples: int
    recommended_estimator: str
    measurement_noise_variance: float
    measurement_noise_ratio: float
    drift_noise: np.ndarray
    drift_coefficients: np.ndarray

    def _index(self, noise: str | None, estimator: str | None) -> tuple[int, int]:
        """Positions of a noise model and an estimator (default: the first fitted)."""
        for name, value, fitted in (("noise", noise, self.noise),
                                    ("estimator", estimator, self.estimator)):
            if value is not None and value not in fitted:
                raise ValueError(f"{name} {value!r} was not fitted (fitted: {fitted})")
        return (0 if noise is None else self.noise.index(noise),
                0 if estimator is None else self.estimator.index(estimator))

    def values(self, noise: str | None = None, estimator: str | None = None) -> np.ndarray:
        """(ke, ko, kn, kno) of one noise model and estimator, shape (4,)."""
        i, j = self._index(noise, estimator)
        return np.array([float(self.elastic[k][i, j]) for k in ELASTIC])

    def covariance(self, noise: str | None = None, estimator: str | None = None) -> np.ndarray:
        """The covariance of (ke, ko, kn, kno) of one noise model and estimator, (4, 4)."""
        i, j = self._index(noise, estimator)
        return np.asarray(self.elastic_cov[i, j])

    def noise_strengths(self, noise: str | None = None,
                        estimator: str | None = None) -> np.ndarray:
        """One noise model's strengths (in the order of its ``strengths``) from one
        estimator."""
        i, j = self._index(noise, estimator)
        names = NOISE_MODEL_REGISTRY[self.noise[i]].strengths
        return np.array([float(self.strengths[name][0][j]) for name in names])

    def drift_noise_matrices(self, estimator: str | None = None) -> np.ndarray:
        """The (D, Lambda) of one estimator's drift solve, shape (2, 2, 2) (NaN for the
        linear family)."""
        return np.asarray(self.drift_noise[self._index(None, estimator)[1]])

    def drift_start(self, estimator: str | None = None) -> np.ndarray:
        """SFI's coefficients of one estimator's drift solve, shape (4,) (NaN for the
        linear family): the start of a resample's refit."""
        return np.asarray(self.drift_coefficients[self._index(None, estimator)[1]])

    def normal_form(self, noise: str | None = None, estimator: str | None = None,
                    kd: float = 0.0) -> NormalForm:
        """The fitted constants of one noise model and estimator, as a normal form."""
        ke, ko, kn, kno = self.values(noise, estimator)
        return NormalForm(ke=ke, ko=ko, kn=kn, kno=kno, kd=kd)

    def to_dataset(self) -> xr.Dataset:
        """The fit as a Dataset.

        Returns
        -------
        xarray.Dataset
            ``ke, ko, kn, kno`` on (``noise``, ``estimator``); ``D`` (additive) and
            ``D_r, D_theta`` (multiplicative) on ``estimator``; each with
            ``<name>_stderr``.  ``J`` (the data's areal velocity) and
            ``entropy_production_sfi`` (SFI's estimate from the linear normal-form fit,
            debiased, with the constant average diffusion), with standard errors;
            ``pastis_kept`` on ``term`` and ``n_terms_beyond_normal_form``;
            ``elastic_cov`` on (``noise``, ``estimator``, ``parameter``,
            ``parameter_prime``), and ``noise_robust_drift`` on ``estimator``.
            Attributes: ``samples_per_period``, ``sampling_interval``, ``time_units``,
            ``n_samples``, ``recommended_estimator``, ``measurement_noise_variance``,
            ``measurement_noise_ratio``.
        """
        data = fit_variables(self.elastic, self.elastic_stderr, self.closed_forms,
                             self.closed_forms_stderr, self.strengths, self.entropy_sfi,
                             self.rate_units, self.J, self.J_stderr)
        data["elastic_cov"] = (
            ("noise", "estimator", "parameter", "parameter_prime"), self.elastic_cov,
            {"long_name": "covariance of the fitted (ke, ko, kn, kno)",
             "units": f"({self.rate_units})2"})
        data["noise_robust_drift"] = ("estimator", self.noise_robust_drift.astype(np.int8), {
            "long_name": "drift fitted with SFI's measurement-noise-robust variant",
            "units": "1"})
        coords = {"noise": ("noise", list(self.noise), {"long_name": "noise model"}),
                  "estimator": ("estimator", list(self.estimator),
                                {"long_name": "SFI estimator family"}),
                  "parameter": ("parameter", list(ELASTIC)),
                  "parameter_prime": ("parameter_prime", list(ELASTIC))}
        if self.pastis_kept is not None:
            kept = self.pastis_kept
            data["pastis_kept"] = ("term", kept.astype(np.int8), {
                "long_name": "term of the general cubic drift kept by PASTIS", "units": "1"})
            data["n_terms_beyond_normal_form"] = ((), int(kept[len(NORMAL_FORM_TERMS):].sum()), {
                "long_name": "cubic drift terms outside the normal form kept by PASTIS",
                "units": "1"})
            coords["term"] = ("term", list(NORMAL_FORM_TERMS + COMPLEMENT_TERMS),
                              {"long_name": "drift term (vector field)"})
        ds = xr.Dataset(data, coords=coords)
        ds.attrs = {"samples_per_period": self.samples_per_period,
                    "sampling_interval": self.sampling_interval,
                    "time_units": self.time_units, "n_samples": self.n_samples,
                    "recommended_estimator": self.recommended_estimator,
                    "measurement_noise_variance": self.measurement_noise_variance,
                    "measurement_noise_ratio": self.measurement_noise_ratio}
        return ds
