"""What the simulated aircraft's sensors report: a :class:`SimState` as the advisor core's
plain input samples (the same dataclasses a real ADC / FADEC adapter would fill)."""

from __future__ import annotations

import math

from oei_advisor.advisor.inputs import (
    SIDE_LEFT,
    SIDE_RIGHT,
    AirDataInput,
    EngineInput,
    EngineStateInput,
)
from oei_advisor.diversion.position import PositionInput
from oei_advisor.sim.jsbsim_model import SimState

SIDE_CODES = {"left": SIDE_LEFT, "right": SIDE_RIGHT}


def air_data_sample(s: SimState, stamp_s: float) -> AirDataInput:
    return AirDataInput(
        stamp_s, s.pressure_altitude_m, s.mach, true_airspeed_mps=s.true_airspeed_mps,
        calibrated_airspeed_mps=s.calibrated_airspeed_mps, static_pressure_pa=s.static_pressure_pa,
        static_temperature_k=s.static_temperature_k, density_kgpm3=s.density_kgpm3,
        angle_of_attack_rad=s.angle_of_attack_rad, sideslip_rad=s.sideslip_rad,
        roll_rad=s.roll_rad, pitch_rad=s.pitch_rad, heading_rad=s.heading_rad,
        vertical_speed_mps=s.vertical_speed_mps)


def engine_state_sample(s: SimState, stamp_s: float, sides: tuple[str, ...]) -> EngineStateInput:
    """``sides``: each engine index's side, from the aircraft file."""
    engines = tuple(EngineInput(i, SIDE_CODES[sides[i]], e.running, e.n1_fraction,
                                e.fuel_flow_kgps, e.thrust_n, windmilling=not e.running)
                    for i, e in enumerate(s.engines))
    return EngineStateInput(stamp_s, engines, s.fuel_mass_kg, s.gross_mass_kg)


def position_sample(s: SimState, stamp_s: float) -> PositionInput | None:
    """The sim's own geodetic position as a GNSS fix (None before JSBSim has one)."""
    if not (math.isfinite(s.latitude_deg) and math.isfinite(s.longitude_deg)):
        return None
    return PositionInput(stamp_s, s.latitude_deg, s.longitude_deg, s.pressure_altitude_m, 0)
