"""The `corrected` variant against the Boeing 737-300 flight planning manual (thesis Tables 21
and 22, issue 3 item 6): within 5 % on every row. Calibration may use only the AEO rows."""

from __future__ import annotations

from dataclasses import replace

import pytest

import oei_advisor.perf.calibration as calibration
import oei_advisor.perf.validation as validation
from oei_advisor.perf.model import PerformanceModel

# (table, altitude ft, Mach, manual S.R nm/kg) as printed in Tables 21 (AEO) and 22 (OEI)
MANUAL = [(21, 35000, 0.75, 0.179), (21, 30000, 0.745, 0.174), (21, 20000, 0.66, 0.148),
          (21, 10000, 0.56, 0.121), (22, 12000, 0.54, 0.137), (22, 11000, 0.53, 0.134),
          (22, 10000, 0.52, 0.132), (22, 8000, 0.50, 0.128), (22, 6000, 0.49, 0.124)]


def test_manual_rows_are_the_thesis_values() -> None:
    rows = [(r.table, r.altitude_ft, r.mach, r.specific_range_nmpkg)
            for r in validation.MANUAL_ROWS]
    assert rows == MANUAL


@pytest.mark.parametrize("row", validation.MANUAL_ROWS, ids=lambda r: f"T{r.table}-{r.altitude_ft}")
def test_corrected_within_5_percent_of_manual(row: validation.ManualRow) -> None:
    model = PerformanceModel(variant="corrected")
    sr = validation.model_specific_range_nmpkg(model, row)
    assert sr == pytest.approx(row.specific_range_nmpkg, rel=0.05)               # ±5 %


def test_thesis_itself_was_further_off() -> None:
    # §5.7: the thesis's own S.R was up to 11 % off (Table 21 at 35 kft: 0.199 vs 0.179)
    worst = max(abs(r.thesis_specific_range_nmpkg / r.specific_range_nmpkg - 1)
                for r in validation.MANUAL_ROWS)
    assert worst > 0.10


def test_calibration_never_sees_the_oei_rows(monkeypatch: pytest.MonkeyPatch) -> None:
    before = calibration.calibrate("corrected")
    # scramble the OEI rows: a calibration that used them would move
    scrambled = tuple(replace(r, specific_range_nmpkg=r.specific_range_nmpkg * 1.3)
                      if r.engine_out else r for r in validation.MANUAL_ROWS)
    monkeypatch.setattr(calibration, "MANUAL_ROWS", scrambled)
    monkeypatch.setattr(calibration, "AEO_ROWS",
                        tuple(r for r in scrambled if not r.engine_out))
    after = calibration.calibrate("corrected")
    assert after.sfc_correction_factor == pytest.approx(before.sfc_correction_factor, rel=1e-9)
    assert after.drag_divergence_mach == pytest.approx(before.drag_divergence_mach, rel=1e-9)


def test_yaml_holds_the_fitted_calibration() -> None:
    # the values in b737_300.yaml are what `oei-perf calibrate` fits (to 3 significant figures)
    fitted = calibration.calibrate("corrected")
    v = PerformanceModel(variant="corrected").variant
    assert v.sfc_correction_factor == pytest.approx(fitted.sfc_correction_factor, rel=2e-3)
    assert v.drag_divergence_mach == pytest.approx(fitted.drag_divergence_mach, abs=2e-3)
    assert v.sfc_theta_exponent == pytest.approx(fitted.sfc_theta_exponent, abs=5e-3)
    assert fitted.rms_log_error < 0.01


# Issue 13, item 6: validation that is honest about what was fitted.
@pytest.mark.parametrize("altitude_ft,manual", [(12000, 0.137), (11000, 0.134), (10000, 0.132),
                                                (8000, 0.128), (6000, 0.124)])
def test_corrected_oei_rows_table_22_within_3_percent(altitude_ft: float, manual: float) -> None:
    """Table 22 (OEI, never fitted), 60 -> 50 t: within 3 % (was -4.1 % at 12 kft)."""
    row = next(r for r in validation.MANUAL_ROWS if r.table == 22 and r.altitude_ft == altitude_ft)
    assert row.specific_range_nmpkg == manual
    sr = validation.model_specific_range_nmpkg(PerformanceModel(variant="corrected"), row)
    assert sr == pytest.approx(manual, rel=0.03)


def test_aeo_rows_leave_one_out_within_3_percent() -> None:
    """Table 21 (AEO): each row predicted by the constants fitted on the other three. The
    in-sample residuals (±0.5 %) prove little with 3 constants on 4 rows; these do."""
    manual = {35000: 0.179, 30000: 0.174, 20000: 0.148, 10000: 0.121}      # Table 21
    loo = calibration.leave_one_out()
    assert sorted(r.row.altitude_ft for r in loo) == sorted(manual)
    for r in loo:
        assert r.row.specific_range_nmpkg == manual[r.row.altitude_ft]
        assert r.predicted_nmpkg == pytest.approx(manual[r.row.altitude_ft], rel=0.03)
    # the fits differ: the held-out row matters (a fit that ignored its rows would not)
    assert len({(round(r.calibration.sfc_theta_exponent, 3),
                 round(r.calibration.drag_divergence_mach, 4)) for r in loo}) == 4


def test_tables_mark_what_was_fitted() -> None:
    from oei_advisor.perf.tables import reproduce

    rows = reproduce(PerformanceModel(variant="corrected"))
    marks = {(r.table, r.condition, r.quantity): r.fitted for r in rows}
    sr = "specific range vs manual"
    assert marks[("21", "35000 ft M0.75 AEO", sr)] == "fitted"
    assert marks[("22", "12000 ft M0.54 OEI", sr)] == ""            # independent
    assert sum(1 for r in rows if r.fitted == "predicted") == 4       # leave-one-out rows
    assert marks[("15", "OEI", "ceiling at MTOW")] == "fitted"        # via the MCT ratio
    thesis = reproduce(PerformanceModel(variant="thesis"))
    assert not any(r.fitted for r in thesis)
