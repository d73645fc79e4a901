"""The advisor's one cache: the solved flight conditions and the point analyses read off them,
each under one key built by one function, least recently used out first.

A key is a bucket of the condition (5 m, 5 kg, 0.25 K, a Mach step of 0.005, 0.5 m/s of
headwind, the perf factor's thrust scales in 0.005 steps), and what is kept under it is
computed at the bucket's centre, never at the sample that happened to fill it: a cached figure
is then a function of its key alone, so the node (which drops samples while it computes) and
replay (which sees them all) reuse the same figures, the perf factor's feed and the advice
share the solutions, and with caching off (``size`` 0) every output is the same
(test_advisor_core.py). Reusing a bucket changes no prediction by more than ~0.05 %.
"""

from __future__ import annotations

from collections import OrderedDict
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from typing import TypeVar

from oei_advisor.advisor.config import AdvisorConfig
from oei_advisor.enums import Schedule
from oei_advisor.perf.model import EngineOut, PerformanceModel
from oei_advisor.perf.point import PointAnalysis, analyse_solution
from oei_advisor.perf.solution import ConditionSolution, FlightCondition, solve
from oei_advisor.perf.thrust_assurance import assured_thrust_scale, factor_thrust_scale
from oei_advisor.wind import quantised_headwind_mps

T = TypeVar("T")
ALTITUDE_STEP_M = 5.0
MASS_STEP_KG = 5.0
ISA_DEVIATION_STEP_K = 0.25   # 0.04 % of the TAS
MACH_STEP = 0.005             # the turn margins are at the present speed


def _centre(value: float, step: float) -> float:
    return round(value / step) * step


@dataclass(frozen=True)
class ConditionKey:
    """One flight condition's bucket; :meth:`condition` is its centre."""

    engine_out: EngineOut
    altitude_m: float
    mass_kg: float
    usable_fuel_kg: float
    turn_bank_rad: float
    bank_toward_live_engine_rad: float | None
    delta_isa_k: float
    residual_climb_mps: float

    @classmethod
    def of(cls, cfg: AdvisorConfig, engine_out: EngineOut, altitude_m: float, mass_kg: float,
           usable_fuel_kg: float, delta_isa_k: float) -> ConditionKey:
        return cls(engine_out, _centre(altitude_m, ALTITUDE_STEP_M),
                   _centre(mass_kg, MASS_STEP_KG), _centre(usable_fuel_kg, MASS_STEP_KG),
                   round(cfg.turn_bank_rad, 4), cfg.bank_toward_live_engine_rad,
                   _centre(delta_isa_k, ISA_DEVIATION_STEP_K), cfg.ceiling_residual_climb_mps)

    def condition(self) -> FlightCondition:
        return FlightCondition(self.altitude_m, self.mass_kg, self.engine_out,
                               self.usable_fuel_kg, self.bank_toward_live_engine_rad,
                               self.turn_bank_rad, self.residual_climb_mps, self.delta_isa_k)


@dataclass(frozen=True)
class AnalysisKey:
    """One point analysis's bucket: the condition, the Mach, the schedule, the headwind and
    the perf factor's two thrust scales (perf/thrust_assurance.py)."""

    condition: ConditionKey
    mach: float
    schedule: Schedule
    headwind_mps: float
    factor_thrust_scale: float
    assured_thrust_scale: float

    @classmethod
    def of(cls, condition: ConditionKey, mach: float, schedule: Schedule, headwind_mps: float,
           perf_factor: float) -> AnalysisKey:
        return cls(condition, _centre(mach, MACH_STEP), schedule,
                   quantised_headwind_mps(headwind_mps), factor_thrust_scale(perf_factor),
                   assured_thrust_scale(perf_factor))


@dataclass
class Analysis:
    """A point analysis, the one-engine-out one beside it (with all engines running: the
    shutdown question), and the figures readers derive from them, made once each."""

    point: PointAnalysis
    shutdown: PointAnalysis | None
    derived: dict[object, object] = field(default_factory=dict)

    def figure(self, key: object, make: Callable[[], T]) -> T:
        if key not in self.derived:
            self.derived[key] = make()
        return self.derived[key]    # type: ignore[return-value]


class AnalysisCache:
    """Solutions and analyses by key, least recently used out first (``size`` 0: none kept)."""

    def __init__(self, model: PerformanceModel, size: int = 64) -> None:
        self.model = model
        self.size = size
        self._entries: OrderedDict[ConditionKey | AnalysisKey, object] = OrderedDict()

    def _get(self, key, make: Callable[[], T]) -> T:
        hit = self._entries.get(key)
        if hit is not None:
            self._entries.move_to_end(key)
            return hit          # type: ignore[return-value]
        value = make()
        if self.size > 0:
            self._entries[key] = value
            while len(self._entries) > 2 * self.size:   # a solution and an analysis each
                self._entries.popitem(last=False)
        return value

    def solution(self, key: ConditionKey) -> ConditionSolution:
        """The condition's solution, solved at the key's centre."""
        return self._get(key, lambda: solve(self.model, key.condition()))

    def analysis(self, key: AnalysisKey) -> Analysis:
        """The point analysis read off the condition's solution at the key's Mach; with all
        engines running, the right-engine-out one beside it."""
        def make() -> Analysis:
            point = self._point(key, key.condition)
            shutdown = None
            if key.condition.engine_out is EngineOut.NONE:
                oei = replace(key.condition, engine_out=EngineOut.RIGHT)
                shutdown = self._point(key, oei)
            return Analysis(point, shutdown)
        return self._get(key, make)

    def _point(self, key: AnalysisKey, condition: ConditionKey) -> PointAnalysis:
        return analyse_solution(self.solution(condition), mach=key.mach, schedule=key.schedule,
                                headwind_mps=key.headwind_mps,
                                factor_thrust_scale=key.factor_thrust_scale,
                                assured_thrust_scale=key.assured_thrust_scale)
