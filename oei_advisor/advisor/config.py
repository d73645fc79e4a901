"""The advisor core's settings (the node's parameters map onto them) and its defaults."""

from __future__ import annotations

import math
from dataclasses import dataclass

from oei_advisor.advisor.input_checks import DEFAULT_FUTURE_TOLERANCE_S
from oei_advisor.enums import Objective, Schedule

DEFAULT_WHAT_IF_MACH = 0.45   # a what-if "at the advised speed" is first computed here
# The flight manual's altitude-capability convention (thesis §5.7.4): the ceiling and the
# drift-down level-off altitude leave 100 ft/min of climb at the best-climb speed.
DEFAULT_CEILING_RESIDUAL_CLIMB_MPS = 0.508


@dataclass(frozen=True)
class AdvisorConfig:
    objective: Objective = Objective.ENDURANCE
    schedule: Schedule = Schedule.CONSTANT_ALTITUDE_CONSTANT_SPEED
    staleness_timeout_s: float = 1.0
    # the bank held toward the live engine in the trim advice; 0: zero-sideslip trim; None:
    # the model variant's choice (thesis: the aircraft file's bank, corrected: zero sideslip)
    bank_toward_live_engine_rad: float | None = 0.0
    reserve_fuel_fraction: float | None = None    # of tank capacity; None: the aircraft file's
    future_stamp_tolerance_s: float = DEFAULT_FUTURE_TOLERANCE_S
    turn_bank_rad: float = math.radians(20.0)
    perf_factor_mode: str = "estimate"
    perf_factor_value: float = 1.0
    perf_factor_tau_s: float = 30.0
    ceiling_residual_climb_mps: float = DEFAULT_CEILING_RESIDUAL_CLIMB_MPS
