"""Thrust available (Eq. 4 / App. C) and specific fuel consumption (Eq. 5 / App. D).

Both come from the bypass-ratio-6.5 engine charts of Jenkinson et al. that the thesis tabulates
(Tables 28 and 30). Two evaluations are offered, chosen by the model variant:

* ``fit``: the thesis's second-order fits in Mach (thrust) or thrust ratio (SFC) whose
  coefficients are the Figure 84 / Figure 87 trend lines (Eq. 4 / Eq. 5);
* ``table``: bilinear interpolation straight on Table 28 / Table 30, which removes the fits'
  residuals (up to 0.05 in thrust ratio at 25 kft).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike
from scipy.interpolate import RegularGridInterpolator

from oei_advisor.aircraft.loader import Propulsion as PropulsionData
from oei_advisor.aircraft.loader import Variant
from oei_advisor.perf.atmosphere import Atmosphere

SECONDS_PER_HOUR = 3600.0
# Table 30 covers thrust ratios 0.2-0.8; beyond that the bilinear/quadratic forms are
# extrapolated. Clip to a band where the extrapolation still behaves.
THRUST_RATIO_RANGE = (0.05, 1.1)


class Propulsion:
    """Per-engine thrust and SFC for one aircraft and model variant."""

    def __init__(self, data: PropulsionData, variant: Variant) -> None:
        self.data = data
        self.variant = variant
        self._thrust_table = RegularGridInterpolator(
            (data.cruise_thrust_sigma, data.cruise_thrust_mach), data.cruise_thrust_ratio,
            bounds_error=False, fill_value=None,
        )
        self._sfc_table = RegularGridInterpolator(
            (data.sfc_table_mach, data.sfc_table_thrust_ratio), data.sfc_table_per_h,
            bounds_error=False, fill_value=None,
        )

    # -- thrust ---------------------------------------------------------------------------
    def cruise_thrust_coefficients(self, sigma: ArrayLike) -> tuple[np.ndarray, ...]:
        """Eq. 4 coefficients A, B, C as functions of exp(-σ) (Figure 84 fits)."""
        x = np.exp(-np.asarray(sigma, dtype=float))
        d = self.data
        return np.polyval(d.thrust_fit_a, x), np.polyval(d.thrust_fit_b, x), np.polyval(
            d.thrust_fit_c, x
        )

    def cruise_thrust_ratio(self, mach: ArrayLike, sigma: ArrayLike) -> np.ndarray:
        """Max-cruise thrust per engine over sea-level static thrust, FN/FN* (Table 28)."""
        m = np.asarray(mach, dtype=float)
        s = np.asarray(sigma, dtype=float)
        if self.variant.thrust_model == "fit":
            a, b, c = self.cruise_thrust_coefficients(s)
            ratio = a * m**2 + b * m + c                              # Eq. 4
        else:
            m_b, s_b = np.broadcast_arrays(m, s)
            ratio = self._thrust_table(np.stack([s_b.ravel(), m_b.ravel()], -1)).reshape(m_b.shape)
        return np.maximum(ratio, 0.0)

    def available_thrust_n(
        self, mach: ArrayLike, atm: Atmosphere, one_engine_out: bool = False
    ) -> np.ndarray:
        """Thrust available from ONE engine at the rating the variant uses.

        All engines operating: maximum cruise thrust. One engine out: the variant's
        ``oei_thrust_rating`` (the thesis keeps max cruise; the corrected model lets the live
        engine go to maximum continuous thrust, as the OEI procedures do).
        """
        ratio = self.cruise_thrust_ratio(mach, atm.sigma)
        if one_engine_out and self.variant.oei_thrust_rating == "max_continuous":
            ratio = ratio * self.data.max_continuous_over_cruise
        return ratio * self.data.static_thrust_sea_level_n

    # -- fuel consumption -----------------------------------------------------------------
    def sfc_coefficients(self, mach: ArrayLike) -> tuple[np.ndarray, ...]:
        """Eq. 5 coefficients A, B, C as functions of Mach (Figure 87 fits)."""
        m = np.asarray(mach, dtype=float)
        d = self.data
        return np.polyval(d.sfc_fit_a, m), np.polyval(d.sfc_fit_b, m), np.polyval(d.sfc_fit_c, m)

    def thrust_ratio(self, thrust_per_engine_n: ArrayLike, atm: Atmosphere) -> np.ndarray:
        """FN/(δ·FN*), the corrected thrust ratio of Table 30's columns."""
        tau = np.asarray(thrust_per_engine_n) / (atm.delta * self.data.static_thrust_sea_level_n)
        return np.clip(tau, *THRUST_RATIO_RANGE)

    def sfc_per_h(
        self, mach: ArrayLike, atm: Atmosphere, thrust_per_engine_n: ArrayLike
    ) -> np.ndarray:
        """Thrust-specific fuel consumption (1/h, i.e. N/h of fuel weight per N) — Eq. 5.

        SFC = cf · θ^x · (A τ² + B τ + C), τ = FN/(δ FN*); x = 0.606 (App. D) unless the
        variant calibrates it; cf is the variant's calibration.
        """
        m = np.asarray(mach, dtype=float)
        tau = self.thrust_ratio(thrust_per_engine_n, atm)
        if self.variant.sfc_model == "fit":
            a, b, c = self.sfc_coefficients(m)
            base = a * tau**2 + b * tau + c
        else:
            m_b, t_b = np.broadcast_arrays(m, tau)
            base = self._sfc_table(np.stack([m_b.ravel(), t_b.ravel()], -1)).reshape(m_b.shape)
        exponent = self.variant.sfc_theta_exponent
        if not np.isfinite(exponent):
            exponent = self.data.sfc_theta_exponent
        theta_term = atm.theta**exponent
        return self.variant.sfc_correction_factor * theta_term * base

    def sfc_per_s(
        self, mach: ArrayLike, atm: Atmosphere, thrust_per_engine_n: ArrayLike
    ) -> np.ndarray:
        """SFC in 1/s (the c of the Breguet equations, Eq. 15-18)."""
        return self.sfc_per_h(mach, atm, thrust_per_engine_n) / SECONDS_PER_HOUR
