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
from oei_advisor.perf.validation import MANUAL_ROWS, ManualRow, model_specific_range_nmpkg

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


def calibrate(variant: str = "corrected", aircraft: Aircraft | None = None,
              rows: tuple[ManualRow, ...] = AEO_ROWS) -> Calibration:
    """The three constants fitted on ``rows`` (default: the four AEO rows)."""
    aircraft = aircraft or load_aircraft()

    def residuals(x: np.ndarray) -> np.ndarray:
        values = dict(zip(PARAMETERS, map(float, x), strict=True))
        model = with_parameters(aircraft, variant, values)
        return np.array([np.log(model_specific_range_nmpkg(model, r) / r.specific_range_nmpkg)
                         for r in rows])

    start = PerformanceModel(aircraft, variant).variant
    x0 = [start.sfc_correction_factor, start.drag_divergence_mach,
          start.sfc_theta_exponent if np.isfinite(start.sfc_theta_exponent) else 0.606]
    sol = least_squares(residuals, x0, bounds=(LOWER, UPPER), x_scale=SCALE)
    return Calibration(*map(float, sol.x), residuals=tuple(map(float, sol.fun)))


@dataclass(frozen=True)
class LeaveOneOut:
    row: ManualRow                   # the row left out
    calibration: Calibration         # fitted on the other three
    predicted_nmpkg: float           # the left-out row as that fit predicts it

    @property
    def deviation(self) -> float:
        return self.predicted_nmpkg / self.row.specific_range_nmpkg - 1.0


def leave_one_out(variant: str = "corrected", aircraft: Aircraft | None = None
                  ) -> list[LeaveOneOut]:
    """Each AEO row predicted by the constants fitted on the other three (three constants on
    three rows: an exact fit, so the fourth is a true prediction). What the fitted rows'
    own residuals cannot show."""
    aircraft = aircraft or load_aircraft()
    out = []
    for i, row in enumerate(AEO_ROWS):
        cal = calibrate(variant, aircraft, AEO_ROWS[:i] + AEO_ROWS[i + 1:])
        values = {name: getattr(cal, name) for name in PARAMETERS}
        model = with_parameters(aircraft, variant, values)
        out.append(LeaveOneOut(row, cal, model_specific_range_nmpkg(model, row)))
    return out


# Flight planning manual, OEI long-range-cruise altitude capability (thesis §5.7.4, Table 39):
# 12,300 ft at 60,000 kg with maximum continuous thrust, 100 ft/min residual climb, ISA+10 °C.
# This is the altitude-capability chart, not the Table 22 cruise rows.
OEI_CAPABILITY_ALTITUDE_FT = 12_300.0
OEI_CAPABILITY_MASS_KG = 60_000.0
OEI_CAPABILITY_RESIDUAL_CLIMB_FPM = 100.0
OEI_CAPABILITY_DELTA_ISA_K = 10.0


def calibrate_max_continuous(variant: str = "corrected", aircraft: Aircraft | None = None) -> float:
    """Max-continuous over max-cruise thrust ratio that reproduces the manual's OEI altitude
    capability (used by variants whose OEI rating is max continuous)."""
    from scipy.optimize import brentq

    from oei_advisor.perf.atmosphere import FT_TO_M
    from oei_advisor.perf.envelope import ceiling_m
    from oei_advisor.perf.model import EngineOut

    aircraft = aircraft or load_aircraft()

    def error(ratio: float) -> float:
        tuned = replace(aircraft, propulsion=replace(aircraft.propulsion,
                                                     max_continuous_over_cruise=ratio))
        model = PerformanceModel(tuned, variant)
        h = ceiling_m(model, OEI_CAPABILITY_MASS_KG, EngineOut.RIGHT,
                      OEI_CAPABILITY_RESIDUAL_CLIMB_FPM * FT_TO_M / 60.0,
                      OEI_CAPABILITY_DELTA_ISA_K)
        return h / FT_TO_M - OEI_CAPABILITY_ALTITUDE_FT

    return float(brentq(error, 1.0, 1.3, xtol=1e-4)) if error(1.0) < 0 else \
        float(brentq(error, 0.7, 1.0, xtol=1e-4))
