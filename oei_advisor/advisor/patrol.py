"""The patrol question: how long can we stay on station, and still get home?

Transit and return at the wind-corrected best-range speed with all engines; the loiter at the
best-endurance speed, with all engines or with one shut down (restarted for the return). The
weight changes along every leg: each leg is the step integration of Eq. 32-35 over the mass
(specific ground range dx/dm = -(V - Vw)/ṁ_f, specific endurance dt/dm = -1/ṁ_f), with the
optimum speed re-found at each mass step (the instantaneous optimum, Eq. 33 and 35).

The return is integrated BACKWARD from the base, where the fuel left is the reserve: that gives
the mass at which the aircraft must leave the station (the bingo fuel) without iterating, and
the loiter runs from the mass on arrival down to it. Climb and descent between the cruise and
the station altitudes, the restart and the approach are not modelled (the README says so).
No ROS import: the advisor node serves it as ``advisor/plan_patrol``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from oei_advisor.advisor.input_checks import MAX_WIND_MPS, check_delta_isa
from oei_advisor.enums import Objective
from oei_advisor.perf.cruise import optimum_of
from oei_advisor.perf.envelope import drift_down_of, envelope_of
from oei_advisor.perf.model import EngineOut, PerformanceModel
from oei_advisor.perf.solution import FlightCondition, solve
from oei_advisor.units import ft, kt
from oei_advisor.wind import quantised_headwind_mps

MASS_STEP_KG = 500.0            # the step of the integration (Eq. 32-35)
MIN_GROUND_SPEED_MPS = 10.0     # slower over the ground is not a transit
CACHE = "patrol_legs"


@dataclass(frozen=True)
class PatrolRequest:
    gross_mass_kg: float
    fuel_mass_kg: float
    reserve_fuel_kg: float
    cruise_pressure_altitude_m: float
    station_pressure_altitude_m: float
    distance_to_station_m: float
    distance_station_to_base_m: float
    headwind_to_station_mps: float = 0.0
    headwind_to_base_mps: float = 0.0
    delta_isa_k: float = 0.0             # the day's ISA deviation on every leg


@dataclass(frozen=True)
class PatrolPlan:
    feasible: bool
    reason: str
    transit_fuel_kg: float = math.nan
    loiter_fuel_kg: float = math.nan          # of the recommended loiter
    return_fuel_kg: float = math.nan
    bingo_fuel_kg: float = math.nan           # fuel on board when leaving station
    time_on_station_all_engines_s: float = math.nan
    time_on_station_one_engine_shut_down_s: float = math.nan
    recommended_engines_on_station: int = 0


@dataclass(frozen=True)
class _Leg:
    """One flight regime tabulated against mass: the cumulative ground distance and time
    from the lightest mass up (the step integration), and where it can be flown."""

    mass_kg: np.ndarray
    distance_m: np.ndarray        # ∫ (V - Vw)/ṁ dm from mass_kg[0]
    time_s: np.ndarray            # ∫ 1/ṁ dm from mass_kg[0]
    flyable: np.ndarray           # the optimum exists and the altitude can be held

    def distance_between(self, heavy_kg: float, light_kg: float) -> float:
        return float(np.interp(heavy_kg, self.mass_kg, self.distance_m)
                     - np.interp(light_kg, self.mass_kg, self.distance_m))

    def time_between(self, heavy_kg: float, light_kg: float) -> float:
        return float(np.interp(heavy_kg, self.mass_kg, self.time_s)
                     - np.interp(light_kg, self.mass_kg, self.time_s))

    def mass_after(self, start_kg: float, distance_m: float) -> float:
        """Flying ``distance_m`` from ``start_kg``: the mass at the end."""
        target = float(np.interp(start_kg, self.mass_kg, self.distance_m)) - distance_m
        return float(np.interp(target, self.distance_m, self.mass_kg))

    def mass_before(self, end_kg: float, distance_m: float) -> float:
        """To arrive at ``end_kg`` after ``distance_m``: the mass at the start."""
        target = float(np.interp(end_kg, self.mass_kg, self.distance_m)) + distance_m
        return float(np.interp(target, self.distance_m, self.mass_kg))


def _leg(model: PerformanceModel, altitude_m: float, engine_out: EngineOut,
         objective: Objective, headwind_mps: float, delta_isa_k: float = 0.0) -> _Leg:
    """The regime tabulated on the mass grid (kept per model: the tables are pure functions)."""
    headwind = quantised_headwind_mps(headwind_mps)
    key = (round(altitude_m, 1), engine_out, objective, headwind, round(delta_isa_k, 2))
    cache = model.caches.setdefault(CACHE, {})
    if key in cache:
        return cache[key]
    m = model.aircraft.mass
    masses = np.arange(m.operating_empty_kg, m.max_takeoff_kg + MASS_STEP_KG, MASS_STEP_KG)
    ground = np.full(masses.shape, np.nan)
    flow = np.full(masses.shape, np.nan)
    flyable = np.zeros(masses.shape, dtype=bool)
    for i, mass in enumerate(masses):
        sol = solve(model, FlightCondition(altitude_m, float(mass), engine_out, 0.0,
                                           delta_isa_k=delta_isa_k))
        opt = optimum_of(sol, objective, envelope_of(sol), headwind_mps=headwind
                         if objective is Objective.RANGE else 0.0)
        # flyable: an optimum, the altitude held, and progress over the ground
        if not opt.feasible or not drift_down_of(sol).holdable or \
                opt.tas_mps - headwind < MIN_GROUND_SPEED_MPS:
            continue
        flyable[i] = True
        flow[i] = opt.fuel_flow_kgps
        ground[i] = opt.tas_mps - headwind
    # where not flyable, carry the nearest values so the integral stays defined; the plan
    # checks ``flyable`` over the masses it uses
    idx = np.flatnonzero(flyable)
    if idx.size:
        flow = np.interp(masses, masses[idx], flow[idx])
        ground = np.interp(masses, masses[idx], ground[idx])
    else:
        flow, ground = np.ones_like(masses), np.zeros_like(masses)
    dm = np.diff(masses)
    per_kg_distance = ground / flow                  # Eq. 33: ground range per kg
    per_kg_time = 1.0 / flow                         # Eq. 35: endurance per kg
    distance = np.concatenate(([0.0], np.cumsum(0.5 * (per_kg_distance[1:] +
                                                       per_kg_distance[:-1]) * dm)))
    time = np.concatenate(([0.0], np.cumsum(0.5 * (per_kg_time[1:] + per_kg_time[:-1]) * dm)))
    leg = _Leg(masses, distance, time, flyable)
    cache[key] = leg
    return leg


def request_problem(model: PerformanceModel, r: PatrolRequest) -> str:
    """Why the request is not a patrol ("" when it is): numbers, masses within empty + fuel
    ... MTOW, fuel within the tanks, the reserve within the fuel, distances, winds (rule W2),
    altitudes, the day."""
    m = model.aircraft.mass
    numbers = (r.gross_mass_kg, r.fuel_mass_kg, r.reserve_fuel_kg, r.cruise_pressure_altitude_m,
               r.station_pressure_altitude_m, r.distance_to_station_m,
               r.distance_station_to_base_m, r.headwind_to_station_mps, r.headwind_to_base_mps,
               r.delta_isa_k)
    if not all(math.isfinite(x) for x in numbers):
        return "a request field is not a finite number"
    if not (m.operating_empty_kg <= r.gross_mass_kg - r.fuel_mass_kg and
            r.gross_mass_kg <= m.max_takeoff_kg):
        return (f"gross mass {r.gross_mass_kg:.0f} kg with {r.fuel_mass_kg:.0f} kg of fuel is "
                f"outside empty ({m.operating_empty_kg:.0f}) + fuel … MTOW "
                f"({m.max_takeoff_kg:.0f})")
    if r.fuel_mass_kg > m.fuel_capacity_kg:
        return (f"fuel {r.fuel_mass_kg:.0f} kg is above the tank capacity "
                f"({m.fuel_capacity_kg:.0f} kg)")
    if r.fuel_mass_kg < 0 or r.reserve_fuel_kg < 0 or r.reserve_fuel_kg > r.fuel_mass_kg:
        return (f"fuel {r.fuel_mass_kg:.0f} kg, reserve {r.reserve_fuel_kg:.0f} kg: the reserve "
                f"must be within the fuel on board")
    if min(r.distance_to_station_m, r.distance_station_to_base_m) < 0:
        return "distances must not be negative"
    for hw in (r.headwind_to_station_mps, r.headwind_to_base_mps):
        if abs(hw) > MAX_WIND_MPS:
            return f"headwind {kt(hw)} is beyond {kt(MAX_WIND_MPS)}"
    for h in (r.cruise_pressure_altitude_m, r.station_pressure_altitude_m):
        if not -300.0 <= h <= 12_500.0:
            return f"altitude {ft(h)} is outside the model's range"
    return check_delta_isa(r.delta_isa_k)


def _loiter_times(model: PerformanceModel, r: PatrolRequest, on_station: float,
                  leave_station: float) -> tuple[float, float]:
    """Time on station with both engines and with one shut down (NaN: the station altitude
    is not held at every loiter mass)."""
    times = {}
    for engines, eo in ((2, EngineOut.NONE), (1, EngineOut.RIGHT)):
        leg = _leg(model, r.station_pressure_altitude_m, eo, Objective.ENDURANCE, 0.0,
                   r.delta_isa_k)
        usable = leg.flyable[(leg.mass_kg >= leave_station - MASS_STEP_KG) &
                             (leg.mass_kg <= on_station + MASS_STEP_KG)]
        times[engines] = leg.time_between(on_station, leave_station) if usable.all() \
            else math.nan
    return times[2], times[1]


def _recommendation(aeo: float, oei: float) -> tuple[int, str]:
    """The engines to loiter on (0: neither holds the station) and why."""
    if math.isfinite(oei) and (not math.isfinite(aeo) or oei > aeo):
        return 1, (f"one engine shut down on station: {oei / 3600:.2f} h against "
                   f"{aeo / 3600:.2f} h with both ({100 * (oei / aeo - 1):+.1f} %)"
                   if math.isfinite(aeo) else "only one-engine loiter holds the station "
                                              "altitude")
    if math.isfinite(aeo):
        return 2, ("both engines on station: " + (
            f"{aeo / 3600:.2f} h against {oei / 3600:.2f} h with one shut down"
            if math.isfinite(oei) else "one engine cannot hold the station altitude"))
    return 0, "the station altitude cannot be held at the loiter masses"


def plan_patrol(model: PerformanceModel, r: PatrolRequest) -> PatrolPlan:
    """The plan, or a clear no (``feasible`` False, with the reason)."""
    problem = request_problem(model, r)
    if problem:
        return PatrolPlan(False, problem)
    out = _leg(model, r.cruise_pressure_altitude_m, EngineOut.NONE, Objective.RANGE,
               r.headwind_to_station_mps, r.delta_isa_k)
    back = _leg(model, r.cruise_pressure_altitude_m, EngineOut.NONE, Objective.RANGE,
                r.headwind_to_base_mps, r.delta_isa_k)
    m0 = r.gross_mass_kg
    at_base = m0 - (r.fuel_mass_kg - r.reserve_fuel_kg)      # landing with the reserve
    for leg, hw, name in ((out, r.headwind_to_station_mps, "to the station"),
                          (back, r.headwind_to_base_mps, "home")):
        if not leg.flyable.any() or leg.distance_m[-1] <= 0:
            return PatrolPlan(False, f"no best-range speed at the cruise altitude {name} "
                                     f"(headwind {kt(hw)})")
    on_station = out.mass_after(m0, r.distance_to_station_m)
    leave_station = back.mass_before(at_base, r.distance_station_to_base_m)
    transit = m0 - on_station
    home = leave_station - at_base
    if on_station < at_base or not out.flyable[(out.mass_kg >= on_station - MASS_STEP_KG) &
                                              (out.mass_kg <= m0 + MASS_STEP_KG)].any():
        return PatrolPlan(False, f"the station cannot be reached: the transit needs more than "
                                 f"the {r.fuel_mass_kg - r.reserve_fuel_kg:.0f} kg above the "
                                 f"reserve", transit_fuel_kg=transit, return_fuel_kg=home)
    bingo = r.reserve_fuel_kg + home
    if on_station < leave_station:
        return PatrolPlan(False, f"the station can be reached but not left: arriving with "
                                 f"{r.fuel_mass_kg - transit:.0f} kg, the return needs "
                                 f"{bingo:.0f} kg (with the reserve)",
                          transit_fuel_kg=transit, return_fuel_kg=home, bingo_fuel_kg=bingo)
    aeo, oei = _loiter_times(model, r, on_station, leave_station)
    best, note = _recommendation(aeo, oei)
    if not best:
        return PatrolPlan(False, note, transit_fuel_kg=transit, return_fuel_kg=home,
                          bingo_fuel_kg=bingo)
    return PatrolPlan(True, note, transit_fuel_kg=transit,
                      loiter_fuel_kg=on_station - leave_station, return_fuel_kg=home,
                      bingo_fuel_kg=bingo, time_on_station_all_engines_s=aeo,
                      time_on_station_one_engine_shut_down_s=oei,
                      recommended_engines_on_station=best)
