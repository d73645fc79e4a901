"""The advisor's inputs and their rules: the latest sample of each topic with its stamp
verdict (S1-S4), the value rules of each sample (A1-A3, E1-E4, T1-T3, found once per
sample), the engines' assessment and memory, and the wind the advice may use (W1-W3).
Every rule is in :mod:`input_checks`; this module keeps the samples they judge."""

from __future__ import annotations

import math
from dataclasses import dataclass

from oei_advisor.advisor.config import AdvisorConfig
from oei_advisor.advisor.engine_out import (
    EngineAssessment,
    EngineMemory,
    assess_engines,
    remember,
)
from oei_advisor.advisor.input_checks import (
    WIND_TIMEOUT_S,
    check_age,
    check_air_data,
    check_airspeed,
    check_engine_state,
    check_stamp,
    check_wind,
    isa_deviation,
)
from oei_advisor.advisor.inputs import AirDataInput, EngineStateInput, WindInput
from oei_advisor.aircraft.loader import Aircraft
from oei_advisor.perf.atmosphere import isa
from oei_advisor.perf.model import EngineOut, PerformanceModel
from oei_advisor.wind import headwind_mps

NAN = float("nan")


@dataclass
class InputSlot:
    """One topic's latest sample, when it arrived, and its stamp verdict."""

    latest: AirDataInput | EngineStateInput | WindInput | None = None
    received_s: float | None = None
    stamp_problem: str = ""
    last_good_stamp_s: float | None = None

    @property
    def received_or_nan(self) -> float:
        return self.received_s if self.latest is not None and self.received_s is not None \
            else NAN


@dataclass(frozen=True)
class WindUse:
    """What the advice does with the wind: the headwind, the wind sample's stamp (NaN: none
    used), a note for the reason, and whether it degrades the advice."""

    headwind_mps: float = 0.0
    stamp_s: float = NAN
    note: str = ""
    degrades: bool = False


class InputTracker:
    """The latest inputs and every rule's verdict on them."""

    def __init__(self, aircraft: Aircraft, model: PerformanceModel) -> None:
        self.aircraft = aircraft
        self.model = model
        self.reset()

    def reset(self) -> None:
        self.air, self.engines, self.wind = InputSlot(), InputSlot(), InputSlot()
        self.assessment: EngineAssessment | None = None
        self.engine_memory: dict[int, EngineMemory] = {}
        self.last_engine_out: EngineOut | None = None
        self._checked: dict[int, tuple[object, list[str]]] = {}
        self._day_memo: tuple[AirDataInput, tuple[float, str, str]] | None = None

    # -- samples in -----------------------------------------------------------------------
    def accept(self, slot: InputSlot, sample, topic: str, received_s: float | None,
               cfg: AdvisorConfig) -> bool:
        """Store the sample with its stamp verdict; True when the stamp is good (S1-S4)."""
        problem = check_stamp(topic, sample.stamp_s, received_s, slot.last_good_stamp_s)
        if not problem and received_s is not None:
            problem = check_age(topic, sample.stamp_s, received_s, received_s,
                                cfg.staleness_timeout_s, cfg.future_stamp_tolerance_s)
        slot.latest, slot.received_s, slot.stamp_problem = sample, received_s, problem
        if not problem:
            slot.last_good_stamp_s = sample.stamp_s
        return not problem

    def engine_state(self, state: EngineStateInput, received_s: float | None,
                     cfg: AdvisorConfig) -> tuple[bool, bool]:
        """Store an engine_state sample and assess the engines: (the engine configuration
        changed, the sample passes every rule and may feed the perf factor)."""
        stamp_ok = self.accept(self.engines, state, "engine_state", received_s, cfg)
        self.assessment = assess_engines(state, self.aircraft.propulsion.engine_count,
                                         self.engine_memory)
        good = stamp_ok and not self.sample_checks(state)
        if good:
            self.engine_memory = remember(state, self.engine_memory)
        changed = self.assessment.engine_out != self.last_engine_out
        self.last_engine_out = self.assessment.engine_out
        return changed, good

    # -- rules ----------------------------------------------------------------------------
    def day(self, air: AirDataInput) -> tuple[float, str, str]:
        """Rules T1-T3 of one air_data sample (:func:`isa_deviation`), found once per sample."""
        memo = self._day_memo
        if memo is None or memo[0] is not air:
            memo = self._day_memo = (air, isa_deviation(air))
        return memo[1]

    def sample_checks(self, sample: AirDataInput | EngineStateInput) -> list[str]:
        """The value rules (A1-A3, E1-E4) of one sample, found once per (immutable) sample."""
        key = id(sample)
        hit = self._checked.get(key)
        if hit is not None and hit[0] is sample:
            return hit[1]
        verdict = check_air_data(sample) if isinstance(sample, AirDataInput) else \
            check_engine_state(sample, self.aircraft)
        if len(self._checked) > 8:
            self._checked.clear()
        self._checked[key] = (sample, verdict)
        return verdict

    def problems(self, now_s: float, cfg: AdvisorConfig) -> list[str]:
        """Every validity rule that the latest inputs break at ``now_s``."""
        air, eng = self.air.latest, self.engines.latest
        problems = [f"waiting for {name}" for name, x in (("air_data", air),
                                                          ("engine_state", eng)) if x is None]
        for name, slot in (("air_data", self.air), ("engine_state", self.engines)):
            if slot.latest is None:
                continue
            problems += [slot.stamp_problem] if slot.stamp_problem else [
                p for p in [check_age(name, slot.latest.stamp_s, slot.received_s, now_s,
                                      cfg.staleness_timeout_s, cfg.future_stamp_tolerance_s)]
                if p]
        if isinstance(air, AirDataInput):
            problems += self.sample_checks(air)
            if not problems and self.day(air)[1]:
                problems.append(self.day(air)[1])
        if isinstance(eng, EngineStateInput):
            problems += self.sample_checks(eng)
            if self.assessment is not None:
                problems += list(self.assessment.problems)
        if not problems and isinstance(air, AirDataInput) and isinstance(eng, EngineStateInput):
            atm = isa(float(air.pressure_altitude_m), self.day(air)[0])
            problems += check_airspeed(air.mach * atm.speed_of_sound_mps,
                                       float(self.model.stall_tas_mps(atm.density_kgpm3,
                                                                      eng.gross_mass_kg)))
        # a breach two rules find (the engine count: the value rules and the assessment) is
        # said once
        return list(dict.fromkeys(problems))

    def wind_use(self, air: AirDataInput) -> WindUse:
        """Rules W1-W3 and the headwind along the heading. No wind input: still air, no note."""
        wind = self.wind.latest
        if not isinstance(wind, WindInput):
            return WindUse()
        if self.wind.stamp_problem:
            return WindUse(note=f"wind ignored ({self.wind.stamp_problem}): still air",
                           degrades=True)
        problems = check_wind(wind)
        if problems:
            return WindUse(note=f"wind ignored ({'; '.join(problems)}): still air",
                           degrades=True)
        age = air.stamp_s - wind.stamp_s
        if abs(age) > WIND_TIMEOUT_S:
            return WindUse(note=f"wind {age:.0f} s older than the air data (more than "
                                f"{WIND_TIMEOUT_S:.0f} s): still air")
        if not math.isfinite(air.heading_rad):
            return WindUse(note="wind not used: the air data has no heading to resolve it",
                           degrades=True)
        return WindUse(headwind_mps(wind.east_mps, wind.north_mps, air.heading_rad),
                       wind.stamp_s)

    # -- what an advisory records ---------------------------------------------------------
    def input_stamps(self) -> tuple[float, float, float, float]:
        """The stamps of the two inputs an advisory is computed from, then the advisor's clock
        when each arrived (NaN: none, unknown)."""
        return (self.air.latest.stamp_s if self.air.latest else NAN,
                self.engines.latest.stamp_s if self.engines.latest else NAN,
                self.air.received_or_nan, self.engines.received_or_nan)

    def stamp(self, now_s: float) -> float:
        """The advisory's stamp: the latest input's, or ``now_s`` without one."""
        samples = (self.air.latest, self.engines.latest)
        return max((x.stamp_s for x in samples if x is not None and math.isfinite(x.stamp_s)),
                   default=now_s)

    @property
    def has_both(self) -> bool:
        return self.air.latest is not None and self.engines.latest is not None
