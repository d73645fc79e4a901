"""The what-if probe: the advisories for a condition the caller describes (the evaluate
service), by the same model and rules, on an advisor of its own, so that the live inputs,
engine memory, perf factor estimate and caches are never touched."""

from __future__ import annotations

import math
from dataclasses import replace
from typing import TYPE_CHECKING

from oei_advisor.advisor.advisories import Advisories
from oei_advisor.advisor.config import DEFAULT_WHAT_IF_MACH, AdvisorConfig
from oei_advisor.advisor.input_checks import MACH_RANGE, MAX_WIND_MPS
from oei_advisor.advisor.inputs import (
    SIDE_LEFT,
    SIDE_RIGHT,
    AirDataInput,
    EngineInput,
    EngineStateInput,
)
from oei_advisor.enums import Objective
from oei_advisor.perf.atmosphere import isa_temperature_k
from oei_advisor.units import kt

if TYPE_CHECKING:
    from oei_advisor.advisor.advisor import Advisor


def request_problem(air: AirDataInput, headwind: float) -> str:
    """Why a what-if request is not a condition ("" when it is): the headwind (rule W2), the
    Mach (rule A1; exactly 0 is "at the advised speed", a NaN, an infinity or a negative
    number is a bad request, never that)."""
    if not (math.isfinite(headwind) and abs(headwind) <= MAX_WIND_MPS):
        return f"what-if headwind {kt(headwind)} is beyond ±{kt(MAX_WIND_MPS)}"
    if air.mach != 0.0 and not (math.isfinite(air.mach) and
                                MACH_RANGE[0] < air.mach <= MACH_RANGE[1]):
        return (f"what-if Mach {air.mach:.4g} is outside (0, {MACH_RANGE[1]}] (0 = at the "
                f"advised speed)")
    return ""


def evaluate_on(probe: Advisor, live_config: AdvisorConfig, live_perf_factor: float,
                air: AirDataInput, eng: EngineStateInput, objective: Objective,
                headwind: float = 0.0) -> Advisories:
    """The what-if on ``probe`` (reset first), with the live settings and the live perf factor
    (held inside the estimator's bounds). ``air.mach`` exactly 0: computed at
    DEFAULT_WHAT_IF_MACH first, then evaluated again at the speed that advises."""
    probe.reset_inputs()
    now = max(air.stamp_s, eng.stamp_s)
    problem = request_problem(air, headwind)
    if problem:
        return probe.invalid_advisories(now, problem)
    pf = min(max(live_perf_factor, probe.perf.min_factor), probe.perf.max_factor)
    probe.config = live_config
    probe.reconfigure(objective=objective, perf_factor_mode="fixed", perf_factor_value=pf)
    probe.headwind_override_mps = headwind
    at_advised = air.mach == 0.0
    first = replace(air, mach=DEFAULT_WHAT_IF_MACH) if at_advised else air
    now = max(first.stamp_s, eng.stamp_s)
    probe.update_engine_state(eng)
    probe.update_air_data(first)
    result = probe.compute(now)
    target = result.speed.target_mach
    if at_advised and math.isfinite(target) and target > 0:
        later = replace(first, stamp_s=first.stamp_s + 1e-3, mach=target)
        probe.update_air_data(later)
        result = probe.compute(max(later.stamp_s, now))
    return result


SIDE_INDEX = {"left": SIDE_LEFT, "right": SIDE_RIGHT}
WHAT_IF_RUNNING_N1 = 0.85           # a running engine as the what-if describes it: plausible
WHAT_IF_RUNNING_FUEL_FLOW_KGPS = 0.5  # N1 and fuel flow, so the running-flag cross-check holds
WHAT_IF_STOPPED_N1 = 0.10


def what_if_inputs(req, stamp_s: float, sides: tuple[str, ...]
                   ) -> tuple[AirDataInput, EngineStateInput]:
    """A what-if request (EvaluateCondition's fields: pressure_altitude_m, mach, delta_isa_k,
    engine_operative, fuel_mass_kg, gross_mass_kg) as the two input samples the core judges
    (ISA plus the day, level, wings level; the running flags with a plausible N1 and fuel
    flow each)."""
    h, dt = float(req.pressure_altitude_m), float(req.delta_isa_k)
    temperature = isa_temperature_k(h) + dt if math.isfinite(h) else math.nan
    air = AirDataInput(stamp_s, h, float(req.mach), static_temperature_k=temperature)
    engines = tuple(
        EngineInput(i, SIDE_INDEX[sides[i]] if i < len(sides) else i, bool(on),
                    WHAT_IF_RUNNING_N1 if on else WHAT_IF_STOPPED_N1,
                    WHAT_IF_RUNNING_FUEL_FLOW_KGPS if on else 0.0, windmilling=not on)
        for i, on in enumerate(req.engine_operative))
    eng = EngineStateInput(stamp_s, engines, float(req.fuel_mass_kg), float(req.gross_mass_kg))
    return air, eng
