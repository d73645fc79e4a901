"""Validation against the Boeing 737-300 flight planning manual data (thesis Tables 21, 22).

The thesis's comparison (§5.7.1) uses a 60,000 kg aircraft with 11,111 kg of fuel, 10 % of it
reserve, so the cruise runs from 60,000 to 50,000 kg; the manual's specific range is the
average over that weight band at the tabulated altitude and Mach. The model's average specific
range is computed over the same band.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from oei_advisor.perf.atmosphere import FT_TO_M, NM_TO_M, isa
from oei_advisor.perf.model import EngineOut, PerformanceModel

VALIDATION_MASS_INITIAL_KG = 60_000.0
VALIDATION_FUEL_KG = 11_111.0
VALIDATION_RESERVE_FRACTION = 0.10


@dataclass(frozen=True)
class ManualRow:
    table: int
    altitude_ft: float
    mach: float
    fuel_flow_per_engine_kgph: float
    specific_range_nmpkg: float           # manual, as printed in the thesis
    thesis_specific_range_nmpkg: float    # the thesis model's value, as printed
    engine_out: bool


# Table 21 (AEO) and Table 22 (OEI), columns: altitude, FF/eng, Mach, manual S.R, thesis S.R.
MANUAL_ROWS: tuple[ManualRow, ...] = (
    ManualRow(21, 35000, 0.75, 1197, 0.179, 0.199, False),
    ManualRow(21, 30000, 0.745, 1261, 0.174, 0.184, False),
    ManualRow(21, 20000, 0.66, 1379, 0.148, 0.147, False),
    ManualRow(21, 10000, 0.56, 1491, 0.121, 0.1211, False),
    ManualRow(22, 12000, 0.54, 2511, 0.137, 0.128, True),
    ManualRow(22, 11000, 0.53, 2516, 0.134, 0.125, True),
    ManualRow(22, 10000, 0.52, 2521, 0.132, 0.123, True),
    ManualRow(22, 8000, 0.50, 2531, 0.128, 0.120, True),
    ManualRow(22, 6000, 0.49, 2543, 0.124, 0.113, True),
)


def model_specific_range_nmpkg(model: PerformanceModel, row: ManualRow, samples: int = 5) -> float:
    """Specific range over the 60 t -> 50 t cruise at the row's altitude and Mach, formed as
    the manual's is: true airspeed over the fuel flow averaged across the weight band."""
    h = row.altitude_ft * FT_TO_M
    m_final = VALIDATION_MASS_INITIAL_KG - (1 - VALIDATION_RESERVE_FRACTION) * VALIDATION_FUEL_KG
    masses = np.linspace(VALIDATION_MASS_INITIAL_KG, m_final, samples)
    eo = EngineOut.RIGHT if row.engine_out else EngineOut.NONE
    lf = model.level_flight(row.mach, h, masses, eo, atm=isa(h))
    return float(np.mean(lf.tas_mps) / np.mean(lf.fuel_flow_kgps) / NM_TO_M)


@dataclass(frozen=True)
class ValidationResult:
    row: ManualRow
    model_nmpkg: float

    @property
    def deviation(self) -> float:
        return self.model_nmpkg / self.row.specific_range_nmpkg - 1.0


def validate(model: PerformanceModel) -> list[ValidationResult]:
    return [ValidationResult(r, model_specific_range_nmpkg(model, r)) for r in MANUAL_ROWS]
