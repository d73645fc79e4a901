"""Sensor faults a scenario can inject into what the sim bridge publishes (the aircraft flies
on): each is a rule applied to the plain input samples, pure and testable without ROS."""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

from oei_advisor.advisor.inputs import AirDataInput, EngineStateInput

FUTURE_STAMP_FAULT_S = 30.0            # a sensor whose clock runs 30 s ahead
BELOW_EMPTY_MASS_KG = 10_000.0          # a mass-estimate glitch far below any empty mass


@dataclass
class FaultInjector:
    """The faults in force, each until its end time (sim seconds)."""

    ends_s: dict[str, float] = field(default_factory=dict)
    engine_index: dict[str, int] = field(default_factory=dict)   # the engine a fault is on
    frozen_air: AirDataInput | None = None

    def start(self, kind: str, now_s: float, duration_s: float, engine: int = 1) -> None:
        self.ends_s[kind] = now_s + duration_s
        self.engine_index[kind] = engine

    def active(self, kind: str, now_s: float) -> bool:
        end = self.ends_s.get(kind)
        if end is None:
            return False
        if now_s >= end:
            del self.ends_s[kind]
            return False
        return True

    def apply(self, now_s: float, air: AirDataInput, eng: EngineStateInput
              ) -> tuple[AirDataInput | None, EngineStateInput | None]:
        """The samples as the faulty sensors report them; None = not published (dropout)."""
        if self.active("dropout", now_s):
            return None, None
        return self._air(now_s, air), self._engines(now_s, eng)

    def _air(self, now_s: float, air: AirDataInput) -> AirDataInput:
        if self.active("nan_mach", now_s):
            air = replace(air, mach=math.nan)
        if self.active("future_stamp", now_s):
            air = replace(air, stamp_s=air.stamp_s + FUTURE_STAMP_FAULT_S)
        if self.active("stale_air_data", now_s):         # the sensor repeats an old sample
            self.frozen_air = self.frozen_air or air
            return self.frozen_air
        self.frozen_air = None
        return air

    def _engines(self, now_s: float, eng: EngineStateInput) -> EngineStateInput:
        if self.active("inf_mass", now_s):
            eng = replace(eng, gross_mass_kg=math.inf)
        if self.active("mass_below_empty", now_s):
            eng = replace(eng, gross_mass_kg=BELOW_EMPTY_MASS_KG)
        if self.active("engine_contradiction", now_s):   # the running flag flipped
            i = self.engine_index.get("engine_contradiction", 1)
            eng = replace(eng, engines=tuple(
                replace(e, running=not e.running) if e.index == i else e for e in eng.engines))
        return eng
