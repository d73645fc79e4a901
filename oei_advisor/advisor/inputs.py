"""Plain-data inputs of the advisor core, mirroring oei_advisor_msgs/AirData and EngineState.
SI throughout; ``stamp_s`` is the source timestamp in seconds (ROS time or sim time)."""

from __future__ import annotations

from dataclasses import dataclass, field

SIDE_LEFT = 0
SIDE_RIGHT = 1


@dataclass(frozen=True)
class AirDataInput:
    stamp_s: float
    pressure_altitude_m: float
    mach: float
    true_airspeed_mps: float = float("nan")
    calibrated_airspeed_mps: float = float("nan")
    static_pressure_pa: float = float("nan")
    static_temperature_k: float = float("nan")
    density_kgpm3: float = float("nan")
    angle_of_attack_rad: float = float("nan")
    sideslip_rad: float = float("nan")
    roll_rad: float = 0.0
    pitch_rad: float = float("nan")
    heading_rad: float = float("nan")
    vertical_speed_mps: float = 0.0


@dataclass(frozen=True)
class EngineInput:
    index: int
    side: int                   # SIDE_LEFT / SIDE_RIGHT
    running: bool
    n1_fraction: float
    fuel_flow_kgps: float
    thrust_n: float = float("nan")
    windmilling: bool = False


@dataclass(frozen=True)
class EngineStateInput:
    stamp_s: float
    engines: tuple[EngineInput, ...] = field(default_factory=tuple)
    fuel_mass_kg: float = float("nan")
    gross_mass_kg: float = float("nan")

    @property
    def total_fuel_flow_kgps(self) -> float:
        return sum(e.fuel_flow_kgps for e in self.engines)


@dataclass(frozen=True)
class WindInput:
    """The wind's velocity (where the air moves TO), m/s, in an ENU frame: x east, y north,
    z up (REP-103). Mirrors geometry_msgs/Vector3Stamped on the ``wind`` topic."""

    stamp_s: float
    east_mps: float
    north_mps: float
    up_mps: float = 0.0
