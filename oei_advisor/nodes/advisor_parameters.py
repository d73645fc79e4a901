"""The advisor node's parameters: their defaults, descriptions and ranges (the node declares
them from this table), and the core's settings made from their values, each checked."""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

from rcl_interfaces.msg import FloatingPointRange

from oei_advisor.advisor.config import AdvisorConfig
from oei_advisor.advisor.perf_factor import MODES as PERF_FACTOR_MODES
from oei_advisor.aircraft.loader import variant_names
from oei_advisor.enums import Objective, Schedule

OBJECTIVES = {"range": Objective.RANGE, "endurance": Objective.ENDURANCE}
SCHEDULES = {"constant_altitude_constant_speed": Schedule.CONSTANT_ALTITUDE_CONSTANT_SPEED,
             "constant_lift_constant_speed": Schedule.CONSTANT_LIFT_CONSTANT_SPEED,
             "constant_altitude_constant_lift": Schedule.CONSTANT_ALTITUDE_CONSTANT_LIFT}


def _float_range(lo: float, hi: float) -> list[FloatingPointRange]:
    return [FloatingPointRange(from_value=lo, to_value=hi, step=0.0)]


# name -> (default, description, extra descriptor fields)
PARAMETERS: dict[str, tuple[Any, str, dict]] = {
    "aircraft_file": ("", "aircraft YAML; empty = the bundled B737-300", {"read_only": True}),
    "model_variant": ("corrected", "performance model variant, one the aircraft file defines "
                      f"(the bundled one: {', '.join(variant_names())})",
                      {"read_only": True}),
    "objective": ("endurance", "advised objective: range | endurance (applies at the next "
                  "advisory)", {}),
    "schedule": ("constant_altitude_constant_speed", "flight schedule: " + ", ".join(SCHEDULES),
                 {}),
    "advisory_rate_hz": (1.0, "advisory publication rate", {"floating_point_range":
                                                             _float_range(0.1, 50.0)}),
    "staleness_timeout_s": (1.0, "inputs older than this make the advisory invalid",
                            {"floating_point_range": _float_range(0.05, 60.0)}),
    "future_stamp_tolerance_s": (1.0, "inputs stamped further than this ahead of the node's "
                                 "clock are invalid", {"floating_point_range":
                                                       _float_range(0.0, 10.0)}),
    "bank_toward_live_engine_deg": (0.0, "bank held toward the live engine for the trim advice; "
                                    "0 = zero-sideslip trim", {"floating_point_range":
                                                               _float_range(0.0, 10.0)}),
    "reserve_fuel_fraction": (0.10, "fraction of tank capacity kept as reserve",
                              {"floating_point_range": _float_range(0.0, 0.5)}),
    "turn_bank_deg": (20.0, "bank at which the turn margins are computed",
                      {"floating_point_range": _float_range(5.0, 45.0)}),
    "perf_factor_mode": ("estimate", "perf factor: estimate | frozen | fixed", {}),
    "perf_factor_value": (1.0, "perf factor used in 'fixed' mode",
                          {"floating_point_range": _float_range(0.7, 1.6)}),
    "perf_factor_time_constant_s": (30.0, "perf factor filter time constant (input time)",
                                    {"floating_point_range": _float_range(1.0, 3600.0)}),
    "ceiling_residual_climb_mps": (0.508, "climb the published ceiling and drift-down level "
                                   "leave at the best-climb speed (flight manual: 100 ft/min = "
                                   "0.508 m/s; 0 = the absolute ceiling)",
                                   {"floating_point_range": _float_range(0.0, 5.0)}),
    "publish_on_input": (False, "also compute and publish on every engine_state sample (lowest "
                         "latency; the timer is then a heartbeat, skipped while input "
                         "advisories flow)", {}),
    "frame_id": ("base_link", "frame_id of the advisories' headers", {"read_only": True}),
    "alternates": ([], "ICAO codes of the diversion alternates, e.g. [YSSY, YWLM] (airportsdata); "
                   "with none (and no alternates_file) there is no advisor/diversion topic",
                   {"read_only": True, "dynamic_typing": True}),
    "alternates_file": ("", "YAML of alternates with their minimum fuel at arrival "
                        "(config/alternates.yaml); empty: none", {"read_only": True}),
}


def config_from(value: Callable[[str], Any]) -> AdvisorConfig:
    """The core's settings from the parameters' values (``value(name)``); ValueError, with
    the rule, on a value the core cannot take."""
    objective, schedule, mode = value("objective"), value("schedule"), value("perf_factor_mode")
    if objective not in OBJECTIVES:
        raise ValueError(f"objective must be one of {sorted(OBJECTIVES)}, not {objective!r}")
    if schedule not in SCHEDULES:
        raise ValueError(f"schedule must be one of {sorted(SCHEDULES)}, not {schedule!r}")
    if mode not in PERF_FACTOR_MODES:
        raise ValueError(f"perf_factor_mode must be one of {PERF_FACTOR_MODES}")
    return AdvisorConfig(
        objective=OBJECTIVES[objective], schedule=SCHEDULES[schedule],
        staleness_timeout_s=float(value("staleness_timeout_s")),
        future_stamp_tolerance_s=float(value("future_stamp_tolerance_s")),
        bank_toward_live_engine_rad=math.radians(float(value("bank_toward_live_engine_deg"))),
        reserve_fuel_fraction=float(value("reserve_fuel_fraction")),
        turn_bank_rad=math.radians(float(value("turn_bank_deg"))),
        perf_factor_mode=mode, perf_factor_value=float(value("perf_factor_value")),
        perf_factor_tau_s=float(value("perf_factor_time_constant_s")),
        ceiling_residual_climb_mps=float(value("ceiling_residual_climb_mps")))
