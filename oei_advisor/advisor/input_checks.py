"""Input validity: every reason an input must not be used, in words."""

from __future__ import annotations

import math

from oei_advisor.advisor.inputs import AirDataInput, EngineStateInput
from oei_advisor.aircraft.loader import Aircraft

# The model's altitude range: ISA is coded to 20 km, the thrust table ends at 45 kft; the
# engine charts and drag polar are for flight, so below -300 m is not an air-data value.
ALTITUDE_RANGE_M = (-300.0, 13_700.0)
MACH_RANGE = (0.0, 0.95)


def _bad_numbers(values: dict[str, float]) -> list[str]:
    return [f"{name} is {value}" for name, value in values.items() if not math.isfinite(value)]


def check_air_data(air: AirDataInput) -> list[str]:
    problems = _bad_numbers({"pressure altitude": air.pressure_altitude_m, "Mach": air.mach,
                             "stamp": air.stamp_s})
    if problems:
        return [f"air_data: {p}" for p in problems]
    lo, hi = ALTITUDE_RANGE_M
    if not lo <= air.pressure_altitude_m <= hi:
        problems.append(f"air_data: pressure altitude {air.pressure_altitude_m:.0f} m is outside "
                        f"the model's range [{lo:.0f}, {hi:.0f}] m")
    if not MACH_RANGE[0] < air.mach <= MACH_RANGE[1]:
        problems.append(f"air_data: Mach {air.mach:.3f} is outside (0, {MACH_RANGE[1]}]")
    for name in ("roll_rad", "vertical_speed_mps"):
        value = getattr(air, name)
        if not math.isfinite(value):
            problems.append(f"air_data: {name} is {value}")
    return problems


def check_engine_state(state: EngineStateInput, aircraft: Aircraft) -> list[str]:
    problems = [f"engine_state: {p}" for p in _bad_numbers(
        {"gross mass": state.gross_mass_kg, "fuel mass": state.fuel_mass_kg,
         "stamp": state.stamp_s})]
    if problems:
        return problems
    m = aircraft.mass
    if state.gross_mass_kg <= 0:
        problems.append(f"engine_state: gross mass {state.gross_mass_kg:.0f} kg is not positive")
    elif state.gross_mass_kg > m.max_takeoff_kg:
        problems.append(f"engine_state: gross mass {state.gross_mass_kg:.0f} kg is above MTOW "
                        f"{m.max_takeoff_kg:.0f} kg")
    if state.fuel_mass_kg < 0:
        problems.append(f"engine_state: fuel mass {state.fuel_mass_kg:.0f} kg is negative")
    elif state.fuel_mass_kg > m.fuel_capacity_kg * 1.001:
        problems.append(f"engine_state: fuel mass {state.fuel_mass_kg:.0f} kg is above the "
                        f"capacity {m.fuel_capacity_kg:.0f} kg")
    if state.gross_mass_kg > 0 and state.fuel_mass_kg > state.gross_mass_kg:
        problems.append("engine_state: fuel mass exceeds gross mass")
    return problems
