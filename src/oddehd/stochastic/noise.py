"""Closed forms of the noisy limit cycle (paper Appendices A and B).

Two noise models act on the normal form ``q_dot = -K_hat(q) q`` in the (q1, q2)
plane (``r_dot = -(ke + kn r^2) r``, ``theta_dot = f_theta = ko + kno r^2``):

multiplicative (Ma et al.; Graham)
    noise on the parameters, ``ke -> ke + sqrt(2 D_r) zeta_r`` and
    ``ko -> ko + sqrt(2 D_theta) zeta_theta`` (Stratonovich).  In polar
    coordinates this is exactly Eq. A02a with ``g_r = r``, ``g_theta = 1``.
additive (Appendix B)
    ``q_dot = -K_hat q + sqrt(2 D) zeta`` in Cartesian coordinates.

Measures, stated for every density:

- ``radial`` densities are per ``dr`` (the marginal of r): ``int_0^inf p dr = 1``;
- ``areal`` densities are per ``dq1 dq2``: ``int int P dq1 dq2 = 1``,
  ``P = p / (2 pi r)``;
- the paper's Eq. N24b is per ``dr dtheta`` (``p / 2 pi``).

Multiplicative, ke < 0, with ``a = |ke| / D_r`` and ``b = kn / (2 D_r)``:
``p(r) = 2 b^(a/2) r^(a-1) exp(-b r^2) / Gamma(a/2)`` and
``<r^n> = Gamma((a+n)/2) / (b^(n/2) Gamma(a/2))``.  Additive: the areal density
``P = N exp(-ke r^2 / 2D - kn r^4 / 4D)`` with ``N`` of Eq. N07b, moments
from the recurrence ``m_{k+1} = (k m_{k-1} - alpha m_k) / (2 beta)`` for
``m_k = <r^(2k)>``, ``alpha = ke / 2D``, ``beta = kn / 4D``.

Steady current ``j = r f_theta P e_theta`` (Eq. E01) for both; areal velocity
``J = <r^2 f_theta> / 2``; entropy production ``<v D^-1 v>`` (Eq. E03) with
``v = r f_theta e_theta`` is ``<f_theta^2> / D_theta`` (multiplicative: the
angular diffusion is ``r^2 D_theta``) and ``<r^2 f_theta^2> / D`` (additive);
the work rate of the elastic force ``-<K_hat q . dq>`` is ``<r^2 f_theta^2>``
for both (docs/errata.md: the paper's Eq. E06 has ``<f_theta^2>``).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt
from scipy.special import gammaln

from .closed_forms import AdditiveForms, MultiplicativeForms
from .noise_models import NOISE_MODEL_REGISTRY
from .normal_form import NormalForm


#: The noise models of the (q1, q2) plane: the two of the paper, and Eq. A02's tensor
#: read literally (simulated only: no closed forms).
NOISE_MODELS = tuple(NOISE_MODEL_REGISTRY)


def check_noise(noise: str, D_r: float, D_theta: float,
                models: tuple[str, ...] = NOISE_MODELS) -> None:
    """The one check of a noise model and its strengths (closed forms, simulator, fit).

    Raises
    ------
    ValueError
        For an unknown model, a strength that is not positive and finite, or additive
        noise with two strengths.
    """
    if noise not in models:
        raise ValueError(f"noise must be one of {models}, got {noise!r}")
    if not (np.isfinite(D_r) and np.isfinite(D_theta) and D_r > 0 and D_theta > 0):
        raise ValueError(f"noise strengths must be positive and finite, got D_r={D_r!r}, "
                         f"D_theta={D_theta!r}")
    if len(NOISE_MODEL_REGISTRY[noise].strengths) == 1 and D_r != D_theta:
        raise ValueError(f"{noise} noise has one strength: D_r must equal D_theta")


@dataclass(frozen=True)
class NoisyLimitCycle:
    """The normal form in the (q1, q2) plane with one of the noise models.

    Parameters
    ----------
    normal_form : oddehd.stochastic.normal_form.NormalForm
        The elasticities of Eq. M11b (``kn > 0``).
    noise : {"multiplicative", "additive", "literal"}
        The noise model (:data:`NOISE_MODELS`); the closed forms are those of the first
        two, the literal tensor is simulated only (:mod:`oddehd.stochastic.sde`).
    D_r, D_theta : float
        Amplitude and phase diffusion; for additive noise ``D_r`` is ``D`` and
        ``D_theta`` must equal it.
    """

    normal_form: NormalForm
    noise: str
    D_r: float
    D_theta: float

    def __post_init__(self) -> None:
        check_noise(self.noise, self.D_r, self.D_theta)
        if not self.kn > 0:
            raise ValueError(f"kn must be positive, got {self.kn!r}")

    @classmethod
    def additive(cls, normal_form: NormalForm, D: float) -> NoisyLimitCycle:
        return cls(normal_form, "additive", D, D)

    @classmethod
    def multiplicative(cls, normal_form: NormalForm, D_r: float,
                       D_theta: float) -> NoisyLimitCycle:
        return cls(normal_form, "multiplicative", D_r, D_theta)

    ke = property(lambda self: self.normal_form.ke, doc="Even linear elasticity.")
    ko = property(lambda self: self.normal_form.ko, doc="Odd linear elasticity.")
    kn = property(lambda self: self.normal_form.kn, doc="Even nonlinear elasticity.")
    kno = property(lambda self: self.normal_form.kno, doc="Odd nonlinear elasticity.")

    @property
    def _forms(self) -> AdditiveForms | MultiplicativeForms:
        """The closed forms of this noise model (its registry entry's)."""
        forms = NOISE_MODEL_REGISTRY[self.noise].closed_forms
        if forms is None:
            raise ValueError(f"the {self.noise} A02 tensor has no closed forms here: "
                             "simulate it (oddehd.stochastic.sde)")
        return forms

    @property
    def collapses_to_origin(self) -> bool:
        """Multiplicative noise with ``ke >= 0``: the steady state is delta(r) (Eq. N24a)."""
        return self._forms.collapses_to_origin(self)

    @property
    def singular_at_origin(self) -> bool:
        """Radial density diverges at r = 0 (multiplicative, ``D_r > |ke|``, i.e. a < 1)."""
        return self._forms.singular_at_origin(self)

    # -- densities ---------------------------------------------------------------
    def radial_density(self, r: npt.ArrayLike) -> np.ndarray:
        """Steady density of r per dr, normalised on [0, inf).

        For multiplicative noise with ``D_r > |ke|`` it diverges at r = 0
        (integrably): ``inf`` is returned there, with a warning, never NaN.
        """
        return self._forms.radial_density(self, np.asarray(r, dtype=float))

    def areal_density(self, r: npt.ArrayLike) -> np.ndarray:
        """Steady density per dq1 dq2 at radius r (rotationally symmetric)."""
        return self._forms.areal_density(self, np.asarray(r, dtype=float))

    @property
    def normalisation(self) -> float:
        """Additive: ``N_st`` of Eq. N07b (areal density at the origin), overflow-safe."""
        return self._forms.normalisation(self)

    def paper_normalisation_n25b(self) -> float:
        """The paper's Eq. N25b as printed (for the errata; not a normalisation), from
        the multiplicative model's ``a, b``."""
        forms = self._forms
        if not isinstance(forms, MultiplicativeForms):
            raise ValueError("Eq. N25b is the multiplicative model's")
        a, b = forms.ab(self)
        return float(np.sqrt(2) / np.pi * np.sqrt(b) ** (a - 1) / np.exp(gammaln(a / 2)))

    def peak_radius(self, measure: str = "radial") -> float:
        """Radius of the density maximum, for the ``radial`` or ``areal`` measure.

        Multiplicative: ``sqrt((|ke| - D_r) / kn)`` (radial, the paper's r*) and
        ``sqrt((|ke| - 2 D_r) / kn)`` (areal); raises where the density is
        singular at the origin instead.  Additive: ``sqrt(|ke| / kn)`` for
        ke < 0 (areal), 0 otherwise.
        """
        forms = self._forms
        if measure not in ("radial", "areal"):
            raise ValueError(f"measure must be 'radial' or 'areal', got {measure!r}")
        return forms.peak_radius(self, measure)

    # -- moments and fluxes ----------------------------------------------------------
    def moment(self, n: int) -> float:
        """``<r^n>`` in the steady state (0 for the delta at the origin)."""
        forms = self._forms
        if self.collapses_to_origin:
            return 0.0
        return forms.moment(self, n)

    def _mean_poly(self, coeffs: list[float]) -> float:
        """``<sum_k c_k r^(2k)>``."""
        return sum(c * self.moment(2 * k) for k, c in enumerate(coeffs))

    @property
    def areal_velocity(self) -> float:
        """``J = <r^2 f_theta> / 2 = ko <r^2> / 2 + kno <r^4> / 2`` (Eqs. N26, N07c)."""
        return 0.5 * self._mean_poly([0.0, self.ko, self.kno])

    @property
    def J_o(self) -> float:
        return 0.5 * self.ko * self.moment(2)

    @property
    def J_no(self) -> float:
        return 0.5 * self.kno * self.moment(4)

    @property
    def work_rate(self) -> float:
        """``-<K_hat q . dq/dt> = <r^2 f_theta^2>`` (the elastic force's power)."""
        ko, kno = self.ko, self.kno
        return self._mean_poly([0.0, ko**2, 2 * ko * kno, kno**2])

    @property
    def entropy_production(self) -> float:
        """``<v D^-1 v>`` with ``v = r f_theta e_theta`` (Eqs. E03-E05)."""
        return self._forms.entropy_production(self)

    def current(self, q1: npt.ArrayLike, q2: npt.ArrayLike) -> tuple[np.ndarray, np.ndarray]:
        """Steady probability current ``j = r f_theta P e_theta`` (areal P), components."""
        q1, q2 = np.asarray(q1, float), np.asarray(q2, float)
        r = np.hypot(q1, q2)
        with np.errstate(invalid="ignore"):
            scale = (self.ko + self.kno * r**2) * self.areal_density(r)
        return -q2 * scale, q1 * scale


def small_noise_areal_velocity(ke: float, ko: float, kn: float, kno: float,
                               D: float) -> tuple[float, float]:
    """Small-D asymptotics of the additive model's ``(J_o, J_no)`` (our Eqs. N16c0-N16c3).

    ke > 0: ``J_o ~ ko D / ke`` and ``J_no ~ 4 kno D^2 / ke^2`` (the paper's N16c2
    has 2); ke < 0: ``J_o ~ ko |ke| / (2 kn)`` (the paper's N16c has kno |ke| / 2 ke)
    and ``J_no ~ kno (2 D / kn + (ke / kn)^2) / 2``, with exponentially small errors.
    """
    if ke > 0:
        return ko * D / ke, 4 * kno * D**2 / ke**2
    if ke < 0:
        return ko * -ke / (2 * kn), 0.5 * kno * (2 * D / kn + (ke / kn) ** 2)
    raise ValueError("the small-noise expansions need ke != 0")


def literal_tensor_radial_drift(r: npt.ArrayLike, g_r: Callable[[npt.ArrayLike], Any],
                                g_theta: Callable[[npt.ArrayLike], Any], D_r: float,
                                D_theta: float) -> np.ndarray:
    """Extra Ito radial drift of Eq. A02's tensor read literally in Cartesian coordinates.

    ``dq = f dt + G(q) o dW`` with ``G = g_r sqrt(2 D_r) e_r e_r + r g_theta
    sqrt(2 D_theta) e_theta e_theta`` gives, in polar coordinates, the Ito drift of
    Eq. A02a plus ``g_r g_theta sqrt(D_r D_theta)`` (from d e_r / d theta = e_theta);
    the phase equation is unchanged.  For Ma et al.'s ``g_r = r, g_theta = 1`` this
    shifts ``ke -> ke - sqrt(D_r D_theta)``; for additive noise (``g_r = 1``,
    ``g_theta = 1/r``) it is the familiar ``D / r``.
    """
    return g_r(r) * g_theta(r) * np.sqrt(D_r * D_theta)
