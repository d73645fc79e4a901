"""Range and endurance: the three Breguet schedules (Eq. 17/18, 28/29, 30/31), the
weight-step integration (Eq. 32-35) and the optimum range and endurance speeds, read off a
condition's solution (:func:`optimum_of`)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from oei_advisor.enums import Objective, Schedule
from oei_advisor.perf.atmosphere import G0_MPS2, dynamic_pressure_pa, isa
from oei_advisor.perf.envelope import SpeedEnvelope, envelope_of
from oei_advisor.perf.model import EngineOut, LevelFlight, PerformanceModel
from oei_advisor.perf.solution import (
    ConditionSolution,
    FlightCondition,
    quadratic_weights,
    solve,
)


@dataclass(frozen=True)
class CruiseResult:
    mach: np.ndarray
    tas_mps: np.ndarray
    range_m: np.ndarray
    endurance_s: np.ndarray
    specific_range_mpkg: np.ndarray        # at the initial mass
    fuel_flow_kgps: np.ndarray             # at the initial mass


def _breguet_terms(lf_mid: LevelFlight, model: PerformanceModel):
    """Constant c and an equivalent parabolic polar (CD0', K) at the mid-cruise weight.

    The thesis holds c constant (§5.6.1); the OEI windmilling and control drag are folded
    into CD0' so Eq. 17/18 keep their closed form.
    """
    k = model.aircraft.aero.k_induced_clean
    cd_total = lf_mid.drag_n / (lf_mid.dynamic_pressure_pa * model.wing_area_m2)
    cd0_eff = cd_total - k * lf_mid.cl**2
    thrust_specific = lf_mid.fuel_flow_kgps * G0_MPS2 / lf_mid.drag_n      # c, 1/s
    return cd0_eff, k, thrust_specific


def breguet(model: PerformanceModel, mach: ArrayLike, altitude_m: float, mass_initial_kg: float,
            mass_final_kg: float, engine_out: EngineOut = EngineOut.NONE,
            schedule: Schedule = Schedule.CONSTANT_ALTITUDE_CONSTANT_SPEED,
            delta_isa_k: float = 0.0) -> CruiseResult:
    """Closed-form range and endurance for the three schedules.

    Eq. 17: R = V/(c√(K CD0)) [atan(Wi/(qS)·√(K/CD0)) - atan(Wf/(qS)·√(K/CD0))]
    Eq. 18: E = R/V
    Eq. 28/29 (CL, V constant: cruise climb): R = (V/c)(L/D) ln(Wi/Wf), E = (1/c)(L/D) ln(Wi/Wf)
    Eq. 30 (h, CL constant): R = (2/c)·√(2/(ρS))·(√CL/CD)(√Wi - √Wf); Eq. 31 is printed with
    the same √W form; the endurance at constant CL is (1/c)(CL/CD) ln(Wi/Wf) whatever the
    altitude (integrating dE = -dW/(cD) with D = W CD/CL), which is what is computed.
    For the constant-lift schedules ``mach`` is the Mach at the initial weight.
    """
    atm = isa(altitude_m, delta_isa_k)
    m = np.asarray(mach, dtype=float)
    wi, wf = mass_initial_kg * G0_MPS2, mass_final_kg * G0_MPS2
    mass_mid = 0.5 * (mass_initial_kg + mass_final_kg)
    s = model.wing_area_m2
    lf_i = model.level_flight(m, altitude_m, mass_initial_kg, engine_out, atm=atm)
    if schedule is Schedule.CONSTANT_ALTITUDE_CONSTANT_SPEED:
        lf_mid = model.level_flight(m, altitude_m, mass_mid, engine_out, atm=atm)
        cd0, k, c = _breguet_terms(lf_mid, model)
        qs = dynamic_pressure_pa(m, atm.pressure_pa) * s
        root = np.sqrt(k / cd0)
        span = np.arctan(wi / qs * root) - np.arctan(wf / qs * root)
        v = lf_i.tas_mps
        endurance = span / (c * np.sqrt(k * cd0))
        range_m = v * endurance
    else:
        # constant CL: evaluate L/D and c where the initial-weight CL is flown at mid weight
        cl = lf_i.cl
        if schedule is Schedule.CONSTANT_LIFT_CONSTANT_SPEED:
            # cruise climb: same V and CL, so q falls with W; altitude rises
            delta_mid = lf_i.dynamic_pressure_pa * (mass_mid / mass_initial_kg) / \
                (0.7 * 101_325.0 * m**2)
            from oei_advisor.perf.atmosphere import pressure_altitude_from_pressure
            h_mid = pressure_altitude_from_pressure(delta_mid * 101_325.0)
            lf_mid = model.level_flight(m, h_mid, mass_mid, engine_out)
        else:
            m_mid = m * np.sqrt(mass_mid / mass_initial_kg)
            lf_mid = model.level_flight(m_mid, altitude_m, mass_mid, engine_out, atm=atm)
        cd = lf_mid.drag_n / (lf_mid.dynamic_pressure_pa * s)
        c = lf_mid.fuel_flow_kgps * G0_MPS2 / lf_mid.drag_n
        l_over_d = cl / cd
        endurance = l_over_d / c * np.log(wi / wf)                         # Eq. 29 / 31
        if schedule is Schedule.CONSTANT_LIFT_CONSTANT_SPEED:
            range_m = lf_i.tas_mps * endurance                             # Eq. 28
        else:
            rho = float(atm.density_kgpm3)
            range_m = 2.0 / c * np.sqrt(2.0 / (rho * s)) * np.sqrt(cl) / cd * (
                np.sqrt(wi) - np.sqrt(wf))                                 # Eq. 30
    return CruiseResult(m, lf_i.tas_mps, range_m, endurance, lf_i.specific_range_mpkg,
                        lf_i.fuel_flow_kgps)


def step_integration(model: PerformanceModel, mach: ArrayLike, altitude_m: float,
                     mass_initial_kg: float, mass_final_kg: float,
                     engine_out: EngineOut = EngineOut.NONE, steps: int = 5,
                     perf_factor: float = 1.0, delta_isa_k: float = 0.0) -> CruiseResult:
    """Eq. 32-35 at constant altitude and speed: R = Σ (S.R)_avg ΔW, E = Σ (S.E)_avg ΔW.

    Each step's average is the mean of S.R (= V/(c T_req), here V/fuel flow) at the step's
    end weights, the SFC recomputed at each weight. ``perf_factor`` scales the fuel flow.
    """
    atm = isa(altitude_m, delta_isa_k)
    m = np.asarray(mach, dtype=float)
    masses = np.linspace(mass_initial_kg, mass_final_kg, steps + 1)
    sr = []
    se = []
    for mass in masses:
        lf = model.level_flight(m, altitude_m, mass, engine_out, atm=atm)
        ff = lf.fuel_flow_kgps * perf_factor
        sr.append(lf.tas_mps / ff)
        se.append(1.0 / ff)
    sr_arr, se_arr = np.array(sr), np.array(se)
    dm = (mass_initial_kg - mass_final_kg) / steps
    range_m = np.sum(0.5 * (sr_arr[1:] + sr_arr[:-1]), axis=0) * dm
    endurance = np.sum(0.5 * (se_arr[1:] + se_arr[:-1]), axis=0) * dm
    lf0 = model.level_flight(m, altitude_m, mass_initial_kg, engine_out, atm=atm)
    return CruiseResult(m, lf0.tas_mps, range_m, endurance, sr_arr[0], lf0.fuel_flow_kgps *
                        perf_factor)


MIN_FUEL_FOR_BREGUET_KG = 1.0


@dataclass(frozen=True)
class Optimum:
    objective: Objective
    mach: float
    tas_mps: float
    range_m: float
    endurance_s: float
    specific_range_mpkg: float
    fuel_flow_kgps: float
    feasible: bool           # a sustainable speed range exists
    bound_limited: str       # "", "low" or "high": the optimum sits on an envelope bound


def _parabolic_vertex(x: np.ndarray, y: np.ndarray, i: int) -> float:
    """Vertex of the parabola through (x, y)[i-1:i+2], clamped to that bracket."""
    if i == 0 or i == len(x) - 1:
        return float(x[i])
    x0, x1, x2 = x[i - 1:i + 2].tolist()
    y0, y1, y2 = y[i - 1:i + 2].tolist()
    denom = (x0 - x1) * (x0 - x2) * (x1 - x2)
    a = (x2 * (y1 - y0) + x1 * (y0 - y2) + x0 * (y2 - y1)) / denom
    b = (x2**2 * (y0 - y1) + x1**2 * (y2 - y0) + x0**2 * (y1 - y2)) / denom
    if not a < 0:
        return float(x1)
    return min(max(-b / (2 * a), x0), x2)


def usable_speed_range(envelope: SpeedEnvelope, model: PerformanceModel) -> tuple[float, float]:
    """[lowest usable, highest sustainable] Mach; (nan, nan) when level flight is impossible.
    The top is Vmax, Vmo/Mmo and the assured Vmax (:attr:`SpeedEnvelope.advisable_max_mach`)."""
    if not envelope.level_flight_possible:
        return float("nan"), float("nan")
    lo = envelope.lowest_usable_mach
    hi = min(envelope.advisable_max_mach, model.variant.sweep_max_mach)
    if lo >= hi:
        return float("nan"), float("nan")
    return lo, hi


def _breguet_on_grid(sol: ConditionSolution, schedule: Schedule
                     ) -> tuple[CruiseResult, np.ndarray]:
    """Eq. 17/18 on the solution's Mach grid from its initial- and mid-mass rows (the other
    schedules fly other conditions along the cruise: they are solved by :func:`breguet`).
    Kept on the solution: both optima read the same arrays."""
    memo = sol.memo("breguet")
    if schedule not in memo:
        res = _breguet_arrays(sol, schedule)
        stacked = np.stack(np.broadcast_arrays(res.tas_mps, res.range_m, res.endurance_s,
                                               res.specific_range_mpkg, res.fuel_flow_kgps))
        memo[schedule] = (res, stacked)
    return memo[schedule]


def _breguet_arrays(sol: ConditionSolution, schedule: Schedule) -> CruiseResult:
    c = sol.condition
    if schedule is not Schedule.CONSTANT_ALTITUDE_CONSTANT_SPEED:
        return breguet(sol.model, sol.mach, c.altitude_m, c.mass_kg, c.final_mass_kg,
                       c.engine_out, schedule)
    lf = sol.cruise
    row = sol.row

    model = sol.model
    s = model.wing_area_m2
    k = model.aircraft.aero.k_induced_clean
    qs = row(lf.dynamic_pressure_pa, 0) * s
    drag_mid, ff_mid = row(lf.drag_n, 1), row(lf.fuel_flow_kgps, 1)
    cl_mid = row(lf.cl, 1)
    cd0 = drag_mid / qs - k * cl_mid**2
    thrust_specific = ff_mid * G0_MPS2 / drag_mid
    wi, wf = c.mass_kg * G0_MPS2, c.final_mass_kg * G0_MPS2
    with np.errstate(invalid="ignore", divide="ignore"):
        root = np.sqrt(k / cd0)
        span = np.arctan(wi / qs * root) - np.arctan(wf / qs * root)
        endurance = span / (thrust_specific * np.sqrt(k * cd0))
    v = row(lf.tas_mps, 0)
    ff = row(lf.fuel_flow_kgps, 0)
    return CruiseResult(sol.mach, v, v * endurance, endurance, v / ff, ff)


def optimum_of(sol: ConditionSolution, objective: Objective, envelope: SpeedEnvelope,
               schedule: Schedule = Schedule.CONSTANT_ALTITUDE_CONSTANT_SPEED,
               perf_factor: float = 1.0, headwind_mps: float = 0.0) -> Optimum:
    """Best-range or best-endurance Mach within the usable speed range, read off the
    solution's Mach grid: the best grid point inside the range, the vertex of the parabola
    through it and its neighbours, clamped to the range; the figures there by quadratic
    interpolation. With no fuel to burn the instantaneous optimum (Eq. 33 / Eq. 35).

    ``headwind_mps`` (+ against, - behind): best range maximises GROUND distance per kg, the
    air range (Eq. 17) times (V - Vw)/V at each speed, so it rises with a headwind and falls
    with a tailwind; its range and specific range are then ground figures. Endurance is time,
    which no wind changes."""
    model, c = sol.model, sol.condition
    lo, hi = usable_speed_range(envelope, model)
    if not np.isfinite(lo):
        nan = float("nan")
        return Optimum(objective, nan, nan, nan, nan, nan, nan, False, "")
    res, stacked = _breguet_on_grid(sol, schedule)
    # With no fuel to burn (mass_final = mass_initial) range and endurance are zero at every
    # speed; the optimum is then the limit of a vanishing burn: the best instantaneous specific
    # range (Eq. 33) or specific endurance (Eq. 35), not the lowest speed of a flat zero.
    instantaneous = c.mass_kg - c.final_mass_kg < MIN_FUEL_FOR_BREGUET_KG
    if instantaneous:
        values = res.specific_range_mpkg if objective is Objective.RANGE else \
            1.0 / res.fuel_flow_kgps
    else:
        values = res.range_m if objective is Objective.RANGE else res.endurance_s
    ground = objective is Objective.RANGE and headwind_mps != 0.0
    if ground:
        with np.errstate(invalid="ignore", divide="ignore"):
            values = values * np.maximum(1.0 - headwind_mps / stacked[0], 0.0)
    grid = sol.mach
    step = float(grid[1] - grid[0])
    i0 = max(math.ceil((lo - grid[0]) / step - 1e-9), 0)          # first grid point >= lo
    i1 = min(math.floor((hi - grid[0]) / step + 1e-9), grid.size - 1)
    window = values[i0:i1 + 1]
    i = i0 + int(np.argmax(window)) if window.size else -1
    if i >= 0 and math.isnan(values[i]):             # argmax stops at a NaN: skip them
        i = -1 if np.isnan(window).all() else i0 + int(np.nanargmax(window))
    if i < 0:
        i = int(min(max(round((0.5 * (lo + hi) - grid[0]) / step), 1), grid.size - 2))
    mach = min(max(_parabolic_vertex(grid, values, i), lo), hi)
    j, w = quadratic_weights(grid, mach)
    tas, rng, end, sr, ff = (stacked[:, j - 1:j + 2] @ w).tolist()
    if ground:
        over_ground = max(1.0 - headwind_mps / tas, 0.0)
        rng, sr = rng * over_ground, sr * over_ground
    tol = 2e-3
    limited = "low" if mach - lo < tol else ("high" if hi - mach < tol else "")
    return Optimum(objective, mach, tas, rng / perf_factor, end / perf_factor,
                   sr / perf_factor, ff * perf_factor, True, limited)


def optimum(model: PerformanceModel, objective: Objective, altitude_m: float,
            mass_initial_kg: float, mass_final_kg: float,
            engine_out: EngineOut = EngineOut.NONE,
            schedule: Schedule = Schedule.CONSTANT_ALTITUDE_CONSTANT_SPEED,
            envelope: SpeedEnvelope | None = None, perf_factor: float = 1.0,
            delta_isa_k: float = 0.0) -> Optimum:
    """Best-range or best-endurance Mach at one condition (solve, then :func:`optimum_of`)."""
    sol = solve(model, FlightCondition(altitude_m, mass_initial_kg, engine_out,
                                       usable_fuel_kg=mass_initial_kg - mass_final_kg,
                                       delta_isa_k=delta_isa_k))
    return optimum_of(sol, objective, envelope or envelope_of(sol), schedule, perf_factor)
