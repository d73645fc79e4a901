"""The thesis's tables, reproduced by the model: each value beside the thesis's, with the
deviation. Used by ``oei-perf tables``. (The tests carry their own copies of the thesis values,
so a slip here cannot make a test pass.)"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

from oei_advisor.enums import Objective
from oei_advisor.perf.atmosphere import FT_TO_M, NM_TO_M
from oei_advisor.perf.cruise import breguet, optimum, step_integration
from oei_advisor.perf.envelope import ceiling_m, speed_envelope
from oei_advisor.perf.model import EngineOut, PerformanceModel
from oei_advisor.perf.turning import sustained_turn
from oei_advisor.perf.validation import validate

MTOW_KG = 62_820.0
FUEL_KG = 14_410.0
RESERVE = 0.10
M_FINAL_KG = MTOW_KG - (1 - RESERVE) * FUEL_KG
HOURS = 3600.0


@dataclass(frozen=True)
class Row:
    table: str
    condition: str
    quantity: str
    unit: str
    model: float
    thesis: float
    fitted: str = ""        # "fitted": the constants were fitted on this figure; "predicted":
                            # leave-one-out; "": an independent check

    @property
    def deviation_pct(self) -> float:
        if not (np.isfinite(self.model) and np.isfinite(self.thesis)) or self.thesis == 0:
            return float("nan")
        return 100.0 * (self.model / self.thesis - 1.0)

    def as_dict(self) -> dict:
        return {**asdict(self), "deviation_pct": self.deviation_pct}


# Thesis values: Table 11 (AEO envelope), 12 (AEO optima), 13/14 (OEI envelope),
# 15 (OEI optima), 17-20 (weight steps at 10 kft), 23 (turns at 10 kft AEO).
T11 = {0: (0.22, 0.13, 0.78), 5000: (0.24, 0.16, 0.79), 10000: (0.27, 0.19, 0.80),
       20000: (0.33, 0.27, 0.80), 30000: (0.42, 0.43, 0.80), 35000: (0.47, 0.69, 0.80)}
T12 = {0: (1288, 5.0, 0.45, 0.34), 5000: (1395, 5.01, 0.51, 0.36),
       10000: (1527, 5.06, 0.56, 0.41), 20000: (1894, 5.34, 0.67, 0.51),
       30000: (2372, 5.88, 0.74, 0.61), 35000: (2562, 5.99, 0.78, 0.69)}
T13 = {0: 0.196, 2000: 0.199, 4000: 0.20, 5000: 0.21, 8000: 0.21, 10000: 0.22}
T14 = {0: (0.21, 0.44), 5000: (0.25, 0.48), 10000: (0.31, 0.50)}
T15 = {0: (1318, 5.57, 0.44, 0.29), 5000: (1454, 5.69, 0.47, 0.34),
       10000: (1587, 5.76, 0.53, 0.40), 12000: (1634, 5.79, 0.54, 0.44)}
T17_18 = (1527.4, 5.08)       # 50 weight steps, AEO 10 kft: range nm, endurance h
T19_20 = (1616.2, 5.88)       # 50 weight steps, OEI 10 kft
T23 = {0.4: (1.8, 1192), 0.6: (2.0, 2196), 0.7: (1.97, 3265), 0.75: (1.78, 4048)}


def reproduce(model: PerformanceModel, delta_isa_k: float = 0.0) -> list[Row]:
    """Every reproduced thesis table row beside the thesis's value (the thesis's are ISA).
    ``delta_isa_k``: the envelope, optima and ceiling rows on that day instead (what the day
    does to them); the step, turn and manual rows stay ISA, as their references are."""
    rows = _envelope_rows(model, delta_isa_k) + _optima_rows(model, delta_isa_k)
    rows += _ratio_rows(rows)
    rows.append(Row("15", "OEI", "ceiling at MTOW", "ft",
                    ceiling_m(model, MTOW_KG, EngineOut.RIGHT, delta_isa_k=delta_isa_k)
                    / FT_TO_M, 12000,
                    # the MCT ratio is fitted on the manual's OEI altitude capability
                    "fitted" if model.variant.calibrated_on else ""))
    return rows + _step_rows(model) + _turn_rows(model) + _manual_rows(model)


def _envelope_rows(model: PerformanceModel, delta_isa_k: float = 0.0) -> list[Row]:
    """Tables 11 (AEO Vstall, Vmin, Vmax), 13 (Vmca) and 14 (OEI Vmin, Vmax)."""
    rows: list[Row] = []
    for ft, (vs, vmin, vmax) in T11.items():
        env = speed_envelope(model, ft * FT_TO_M, MTOW_KG, EngineOut.NONE, delta_isa_k)
        c = f"{ft} ft AEO"
        rows += [Row("11", c, "Vstall", "Mach", env.stall_mach, vs),
                 Row("11", c, "Vmin", "Mach", env.min_level_mach, vmin),
                 Row("11", c, "Vmax", "Mach", env.max_level_mach, vmax)]
    for ft, vmca in T13.items():
        env = speed_envelope(model, ft * FT_TO_M, MTOW_KG, EngineOut.RIGHT, delta_isa_k)
        rows.append(Row("13", f"{ft} ft OEI", "Vmca", "Mach", env.vmca_mach, vmca))
    for ft, (vmin, vmax) in T14.items():
        env = speed_envelope(model, ft * FT_TO_M, MTOW_KG, EngineOut.RIGHT, delta_isa_k)
        rows += [Row("14", f"{ft} ft OEI", "Vmin", "Mach", env.min_level_mach, vmin),
                 Row("14", f"{ft} ft OEI", "Vmax", "Mach", env.max_level_mach, vmax)]
    return rows


def _optima_rows(model: PerformanceModel, delta_isa_k: float = 0.0) -> list[Row]:
    """Tables 12 (AEO) and 15 (OEI): best range and endurance and their Mach numbers."""
    rows: list[Row] = []
    for table, eo, values in (("12", EngineOut.NONE, T12), ("15", EngineOut.RIGHT, T15)):
        for ft, (rng, end, m_r, m_e) in values.items():
            h = ft * FT_TO_M
            r = optimum(model, Objective.RANGE, h, MTOW_KG, M_FINAL_KG, eo,
                        delta_isa_k=delta_isa_k)
            e = optimum(model, Objective.ENDURANCE, h, MTOW_KG, M_FINAL_KG, eo,
                        delta_isa_k=delta_isa_k)
            c = f"{ft} ft {'AEO' if eo is EngineOut.NONE else 'OEI'}"
            rows += [Row(table, c, "best range", "nm", r.range_m / NM_TO_M, rng),
                     Row(table, c, "best endurance", "h", e.endurance_s / HOURS, end),
                     Row(table, c, "best-range Mach", "Mach", r.mach, m_r),
                     Row(table, c, "best-endurance Mach", "Mach", e.mach, m_e)]
    return rows


def _ratio_rows(rows: list[Row]) -> list[Row]:
    """Table 16: OEI over AEO best range and best endurance (the thesis: +2-5 %, +11-15 %)."""
    aeo = {(r.condition.split()[0], r.quantity): r.model for r in rows if r.table == "12"}
    oei = {(r.condition.split()[0], r.quantity): r.model for r in rows if r.table == "15"}
    out = []
    for ft in (0, 5000, 10000):
        for quantity, col in (("best range", 0), ("best endurance", 1)):
            key = (str(ft), quantity)
            out.append(Row("16", f"{ft} ft", f"OEI/AEO {quantity}", "-", oei[key] / aeo[key],
                           T15[ft][col] / T12[ft][col]))
    return out


def _step_rows(model: PerformanceModel) -> list[Row]:
    """Tables 17-20: the step integration (Eq. 32-35) at 10,000 ft, against the closed form."""
    rows: list[Row] = []
    h10 = 10000 * FT_TO_M
    for table, eo, (rng, end) in (("17/18", EngineOut.NONE, T17_18),
                                   ("19/20", EngineOut.RIGHT, T19_20)):
        r = optimum(model, Objective.RANGE, h10, MTOW_KG, M_FINAL_KG, eo)
        e = optimum(model, Objective.ENDURANCE, h10, MTOW_KG, M_FINAL_KG, eo)
        if not r.feasible:
            continue
        sr = step_integration(model, r.mach, h10, MTOW_KG, M_FINAL_KG, eo, steps=50)
        se = step_integration(model, e.mach, h10, MTOW_KG, M_FINAL_KG, eo, steps=50)
        c = f"10000 ft {eo.value}, 50 steps"
        rows += [Row(table, c, "range", "nm", float(sr.range_m) / NM_TO_M, rng),
                 Row(table, c, "endurance", "h", float(se.endurance_s) / HOURS, end)]
        closed = breguet(model, r.mach, h10, MTOW_KG, M_FINAL_KG, eo)
        rows.append(Row(table, c, "range, closed form (Eq. 17) vs steps", "nm",
                        float(closed.range_m) / NM_TO_M, float(sr.range_m) / NM_TO_M))
    return rows


def _turn_rows(model: PerformanceModel) -> list[Row]:
    """Table 23: sustained load factor and turn radius at 10,000 ft."""
    turns = sustained_turn(model, np.array(list(T23)), 10000 * FT_TO_M, MTOW_KG)
    rows: list[Row] = []
    for i, (mach, (n, radius)) in enumerate(T23.items()):
        rows += [Row("23", f"10000 ft AEO M{mach}", "load factor", "-",
                     float(turns.load_factor[i]), n),
                 Row("23", f"10000 ft AEO M{mach}", "turn radius", "m",
                     float(turns.radius_m[i]), radius)]
    return rows


def _manual_rows(model: PerformanceModel) -> list[Row]:
    """Tables 21/22: specific range against the flight manual (and the thesis's own), read at
    the rows' 60 t entry. The rows a variant was fitted on are marked, and each of them is also
    given leave-one-out: fitted without it, predicted."""
    rows: list[Row] = []
    calibrated = bool(model.variant.calibrated_on)
    for res in validate(model):
        r = res.row
        c = f"{r.altitude_ft:.0f} ft M{r.mach} {'OEI' if r.engine_out else 'AEO'}"
        fitted = "fitted" if calibrated else ""
        rows.append(Row(str(r.table), c, "specific range vs manual", "nm/kg", res.model_nmpkg,
                        r.specific_range_nmpkg, fitted))
        rows.append(Row(str(r.table), c, "thesis's own S.R vs manual", "nm/kg",
                        r.thesis_specific_range_nmpkg, r.specific_range_nmpkg))
    if calibrated:
        from oei_advisor.perf.refit import leave_one_out
        for loo in leave_one_out(model.variant.name, model.aircraft):
            r = loo.row
            rows.append(Row(str(r.table), f"{r.altitude_ft:.0f} ft M{r.mach} "
                            f"{'OEI' if r.engine_out else 'AEO'}",
                            "S.R, fit without this row", "nm/kg", loo.predicted_nmpkg,
                            r.specific_range_nmpkg, "predicted"))
    return rows
