"""Calibration of a variant on the AEO manual rows only (thesis Table 21).

Fits the SFC correction factor cf and temperature exponent x of Eq. 5 (SFC = cf·θ^x·f(M, τ)) and
the drag-divergence Mach of the compressibility drag rise, by least squares on
log(model S.R / manual S.R) over the four Table 21 rows (10-35 kft, M 0.56-0.75). The OEI rows
(Table 22) are never used: they are the independent check of the one-engine-out model.
Run ``oei-perf calibrate`` and copy the figures into the variant in the aircraft YAML.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
from scipy.optimize import least_squares

from oei_advisor.aircraft.loader import Aircraft, load_aircraft
from oei_advisor.perf.model import PerformanceModel
from oei_advisor.perf.validation import MANUAL_ROWS, model_specific_range_nmpkg

AEO_ROWS = tuple(r for r in MANUAL_ROWS if not r.engine_out)
PARAMETERS = ("sfc_correction_factor", "drag_divergence_mach", "sfc_theta_exponent")
LOWER = (0.8, 0.70, 0.0)
UPPER = (2.5, 0.85, 1.5)
SCALE = (0.1, 0.01, 0.1)


@dataclass(frozen=True)
class Calibration:
    sfc_correction_factor: float
    drag_divergence_mach: float
    sfc_theta_exponent: float
    residuals: tuple[float, ...]        # log(model/manual) on the Table 21 rows

    @property
    def rms_log_error(self) -> float:
        return float(np.sqrt(np.mean(np.square(self.residuals))))


def with_parameters(aircraft: Aircraft, variant: str, values: dict[str, float]) -> PerformanceModel:
    """A model whose variant has the given calibration values."""
    model = PerformanceModel(aircraft, variant)
    tuned = replace(model.aircraft.variants[variant], **values)
    return PerformanceModel(replace(aircraft, variants={**aircraft.variants, variant: tuned}),
                            variant)


def calibrate(variant: str = "corrected", aircraft: Aircraft | None = None) -> Calibration:
    aircraft = aircraft or load_aircraft()

    def residuals(x: np.ndarray) -> np.ndarray:
        model = with_parameters(aircraft, variant, dict(zip(PARAMETERS, map(float, x))))
        return np.array([np.log(model_specific_range_nmpkg(model, r) / r.specific_range_nmpkg)
                         for r in AEO_ROWS])

    start = PerformanceModel(aircraft, variant).variant
    x0 = [start.sfc_correction_factor, start.drag_divergence_mach,
          start.sfc_theta_exponent if np.isfinite(start.sfc_theta_exponent) else 0.606]
    sol = least_squares(residuals, x0, bounds=(LOWER, UPPER), x_scale=SCALE)
    return Calibration(*map(float, sol.x), residuals=tuple(map(float, sol.fun)))
