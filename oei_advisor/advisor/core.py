"""The advisor core: latest inputs in, advisories and a status out. Pure and deterministic:
no ROS, no wall clock (the caller passes ``now_s`` and each input's ``received_s`` in the
inputs' time base).

Validity: an advisory is VALID only when every rule of :mod:`input_checks` holds for the
inputs it was computed from; DEGRADED when it was computed but something about it needs saying
(a shutdown in progress, a control or lift limit in the trim, no fuel above the reserve, the
present speed below stall); INVALID, with the reason, otherwise, including when the core itself
fails (an exception is an INVALID advisory, never silence).
"""

from __future__ import annotations

import enum
import math
from collections import OrderedDict
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from typing import TypeVar

from oei_advisor.advisor.engine_out import (
    EngineAssessment,
    EngineMemory,
    assess_engines,
    remember,
)
from oei_advisor.advisor.input_checks import (
    DEFAULT_FUTURE_TOLERANCE_S,
    MACH_RANGE,
    MAX_WIND_MPS,
    WIND_TIMEOUT_S,
    check_age,
    check_air_data,
    check_airspeed,
    check_engine_state,
    check_stamp,
    check_wind,
    headwind_mps,
    isa_deviation,
    quantised_headwind_mps,
)
from oei_advisor.advisor.inputs import AirDataInput, EngineStateInput, WindInput
from oei_advisor.advisor.perf_factor import FuelSample, PerfFactorEstimator
from oei_advisor.advisor.turn_advice import TurnRecommendation, recommend_turn
from oei_advisor.aircraft.loader import Aircraft, load_aircraft, usable_fuel_kg
from oei_advisor.perf.atmosphere import cas_from_mach, isa
from oei_advisor.perf.cruise import Objective, Optimum, Schedule
from oei_advisor.perf.driftdown import DriftDownProfile, drift_down_profile
from oei_advisor.perf.envelope import best_glide_tas_mps
from oei_advisor.perf.model import EngineOut, PerformanceModel
from oei_advisor.perf.point import PointAnalysis, TrimState, analyse_point, trim_of, trim_state
from oei_advisor.perf.solution import ConditionSolution, FlightCondition, lateral_policy, solve
from oei_advisor.perf.thrust_assurance import (
    UNSEEN_THRUST_DEFICIT_FRACTION,
    assured_thrust_scale,
    factor_thrust_scale,
)
from oei_advisor.perf.turning import TurnSide

T = TypeVar("T")
DEFAULT_WHAT_IF_MACH = 0.45   # a what-if "at the advised speed" is first computed here
# The flight manual's altitude-capability convention (thesis §5.7.4): the ceiling and the
# drift-down level-off altitude leave 100 ft/min of climb at the best-climb speed.
DEFAULT_CEILING_RESIDUAL_CLIMB_MPS = 0.508
ISA_DEVIATION_STEP_K = 0.25   # the solve-cache bucket of the temperature: 0.04 % of the TAS


class Validity(enum.IntEnum):
    VALID = 0
    DEGRADED = 1
    INVALID = 2


@dataclass(frozen=True)
class Status:
    validity: Validity
    reason: str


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


def _no_optimum(objective: Objective) -> Optimum:
    """What an optimum reads as when there is none (no sustainable speed, or no inputs)."""
    nan = float("nan")
    return Optimum(objective, nan, nan, nan, nan, nan, nan, False, "")


@dataclass(frozen=True)
class SpeedAdvice:
    stamp_s: float
    status: Status
    objective: Objective
    schedule: Schedule
    engine_operative: tuple[bool, ...]
    perf_factor: float
    target_mach: float = float("nan")
    target_tas_mps: float = float("nan")
    target_cas_mps: float = float("nan")
    best_range: Optimum = field(default_factory=lambda: _no_optimum(Objective.RANGE))
    best_endurance: Optimum = field(default_factory=lambda: _no_optimum(Objective.ENDURANCE))
    stall_tas_mps: float = float("nan")
    vmca_tas_mps: float = float("nan")
    min_level_tas_mps: float = float("nan")
    max_level_tas_mps: float = float("nan")       # the lower of thrust = drag (the perf factor
                                                  # as drag) and Vmo/Mmo
    max_operating_tas_mps: float = float("nan")   # Vmo/Mmo at the present altitude
    ceiling_m: float = float("nan")
    altitude_holdable: bool = False
    driftdown_altitude_m: float = float("nan")
    driftdown_tas_mps: float = float("nan")
    one_engine_out_best_endurance_s: float = float("nan")
    shutdown_endurance_gain_fraction: float = float("nan")
    shutdown_altitude_holdable: bool = False
    best_glide_tas_mps: float = float("nan")
    headwind_mps: float = float("nan")           # the headwind best range used (NaN: still air)
    wind_stamp_s: float = float("nan")           # the wind sample it came from (NaN: none)
    wind_received_s: float = float("nan")        # the advisor's clock when it arrived
    delta_isa_k: float = float("nan")            # the day's ISA deviation every figure used
    absolute_ceiling_m: float = float("nan")     # thrust = drag, no residual climb
    ceiling_residual_climb_mps: float = float("nan")   # the climb ceiling_m leaves
    # the assured limits (perf/thrust_assurance.py): thrust available x this scale = drag
    assured_thrust_scale: float = float("nan")
    assured_max_level_tas_mps: float = float("nan")   # NaN: no level flight at that thrust
    assured_ceiling_m: float = float("nan")
    driftdown: DriftDownProfile = field(default_factory=DriftDownProfile)


@dataclass(frozen=True)
class TrimAdvice:
    stamp_s: float
    status: Status
    present: TrimState | None = None
    advised: TrimState | None = None


@dataclass(frozen=True)
class TurnAdvice:
    stamp_s: float
    status: Status
    recommendation: TurnRecommendation | None = None


@dataclass(frozen=True)
class DiagnosticEntry:
    name: str
    level: int              # 0 OK, 1 WARN, 2 ERROR (diagnostic_msgs/DiagnosticStatus)
    message: str
    values: tuple[tuple[str, str], ...] = ()


@dataclass(frozen=True)
class Advisories:
    computed_at_s: float
    speed: SpeedAdvice
    trim: TrimAdvice
    turn: TurnAdvice
    diagnostics: tuple[DiagnosticEntry, ...]
    engine_out: EngineOut | None
    air_data_stamp_s: float = float("nan")        # the inputs used (NaN: none)
    engine_state_stamp_s: float = float("nan")
    # the decision record: the advisor's clock when each arrived (NaN: unknown), for replay
    air_data_received_s: float = float("nan")
    engine_state_received_s: float = float("nan")


@dataclass
class _InputSlot:
    latest: AirDataInput | EngineStateInput | None = None
    received_s: float | None = None
    stamp_problem: str = ""
    last_good_stamp_s: float | None = None


@dataclass
class Advisor:
    """Holds the latest inputs and turns them into advisories on request."""

    config: AdvisorConfig = field(default_factory=AdvisorConfig)
    aircraft: Aircraft | None = None
    variant: str = "corrected"
    cache_size: int = 64
    model: PerformanceModel | None = None      # share another advisor's (the what-if probe)

    def __post_init__(self) -> None:
        self.aircraft = self.aircraft or load_aircraft()
        if self.model is None:
            self.model = PerformanceModel(self.aircraft, self.variant)
        self.reset_inputs()
        # a what-if's headwind (the evaluate service), instead of the wind input
        self.headwind_override_mps: float | None = None
        self._probe: Advisor | None = None           # the what-if advisor, made on first use
        self._solutions: OrderedDict[tuple, ConditionSolution] = OrderedDict()
        self._perf_solutions: OrderedDict[tuple, ConditionSolution] = OrderedDict()
        self._cache: OrderedDict[tuple, tuple[PointAnalysis, PointAnalysis | None]] = \
            OrderedDict()
        self.perf = PerfFactorEstimator(self.config.perf_factor_mode,
                                        self.config.perf_factor_value,
                                        self.config.perf_factor_tau_s)

    # -- what if ----------------------------------------------------------------------------
    def evaluate(self, air: AirDataInput, eng: EngineStateInput, objective: Objective,
                 headwind: float = 0.0) -> Advisories:
        """What if: the advisories for a condition the caller describes, by the same model and
        validity rules, on a probe advisor of its own: the live inputs, engine memory, perf
        factor estimate and caches are not touched (the probe has a model of its own: it may
        run on another thread). The live perf factor is applied.
        ``air.mach`` exactly 0: at the advised speed (computed, then evaluated there); any
        other Mach must be a Mach (rule A1), or the answer is INVALID: a NaN, an infinity or a
        negative number is a bad request, never "the advised speed"."""
        probe = self._probe_advisor()
        probe.reset_inputs()
        now = max(air.stamp_s, eng.stamp_s)
        if not (math.isfinite(headwind) and abs(headwind) <= MAX_WIND_MPS):     # rule W2
            return probe._invalid(now, now, f"what-if headwind {headwind:.4g} m/s is beyond "
                                  f"±{MAX_WIND_MPS:.0f} m/s", (), (), None)
        if air.mach != 0.0 and not (math.isfinite(air.mach) and
                                    MACH_RANGE[0] < air.mach <= MACH_RANGE[1]):   # rule A1
            return probe._invalid(now, now, f"what-if Mach {air.mach:.4g} is outside "
                                  f"(0, {MACH_RANGE[1]}] (0 = at the advised speed)", (), (),
                                  None)
        pf = min(max(self.perf.factor, probe.perf.min_factor), probe.perf.max_factor)
        probe.config = self.config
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

    def _probe_advisor(self) -> Advisor:
        """The what-if advisor, with a model of its own: the node runs what-if work on a
        thread of its own beside the live advice, and a model's solved caches are for one
        thread (made on first use, about 0.1 s)."""
        probe = self._probe
        if probe is None:
            probe = Advisor(self.config, self.aircraft, self.variant, self.cache_size)
            self._probe = probe
        return probe

    @property
    def what_if_model(self) -> PerformanceModel:
        """The model of the what-if work (:meth:`evaluate`, and the node's patrol plans): not
        the live advice's."""
        return self._probe_advisor().model

    def reset_inputs(self) -> None:
        """Forget every input and what was learnt from them (not the solved caches, not the
        perf factor): the state a new advisor starts in."""
        self._air, self._engines, self._wind = _InputSlot(), _InputSlot(), _InputSlot()
        self._assessment: EngineAssessment | None = None
        self._engine_memory: dict[int, EngineMemory] = {}
        self._checked: dict[int, tuple[object, list[str]]] = {}
        self._diagnostics_memo: tuple[tuple, tuple[DiagnosticEntry, ...]] | None = None
        self._entry_memo: tuple[tuple, DiagnosticEntry] | None = None
        self._day_memo: tuple[AirDataInput, tuple[float, str, str]] | None = None
        self.last_engine_out: EngineOut | None = None
        self._turn_side: tuple[EngineOut | None, TurnSide | None] = (None, None)

    # -- configuration ---------------------------------------------------------------------
    def reconfigure(self, **changes: object) -> None:
        """Change settings at run time; they apply from the next advisory."""
        self.config = replace(self.config, **changes)
        self.perf.configure(self.config.perf_factor_mode, self.config.perf_factor_value,
                            self.config.perf_factor_tau_s)

    @property
    def reserve_fraction(self) -> float:
        f = self.config.reserve_fuel_fraction
        return self.aircraft.mass.reserve_fuel_fraction if f is None else f

    # -- inputs ----------------------------------------------------------------------------
    def _accept(self, slot: _InputSlot, sample: AirDataInput | EngineStateInput, topic: str,
                received_s: float | None) -> bool:
        """Store the sample with its stamp verdict; True when the stamp is good (S1-S4)."""
        tol = self.config.future_stamp_tolerance_s
        problem = check_stamp(topic, sample.stamp_s, received_s, slot.last_good_stamp_s)
        if not problem and received_s is not None:
            problem = check_age(topic, sample.stamp_s, received_s, received_s,
                                self.config.staleness_timeout_s, tol)
        slot.latest, slot.received_s, slot.stamp_problem = sample, received_s, problem
        if not problem:
            slot.last_good_stamp_s = sample.stamp_s
        return not problem

    def update_air_data(self, air: AirDataInput, received_s: float | None = None) -> None:
        """Store an air_data sample; ``received_s``: the caller's clock when it arrived (None:
        unknown, e.g. offline, then only the stamp is judged)."""
        self._accept(self._air, air, "air_data", received_s)

    def update_engine_state(self, state: EngineStateInput, received_s: float | None = None
                            ) -> bool:
        """Store an engine_state sample; returns True when the engine configuration changed
        (the node then publishes at once)."""
        stamp_ok = self._accept(self._engines, state, "engine_state", received_s)
        assessment = assess_engines(state, self.aircraft.propulsion.engine_count,
                                    self._engine_memory)
        self._assessment = assessment
        checks_ok = not self._sample_checks(state)
        if stamp_ok and checks_ok:
            self._engine_memory = remember(state, self._engine_memory)
        changed = assessment.engine_out != self.last_engine_out
        self.last_engine_out = assessment.engine_out
        if stamp_ok and checks_ok:
            self._update_perf_factor(state, assessment)
        return changed

    def update_wind(self, wind: WindInput, received_s: float | None = None) -> None:
        """Store a wind sample (optional input; rules W1-W3 decide whether it is used)."""
        self._accept(self._wind, wind, "wind", received_s)

    def _headwind(self, air: AirDataInput) -> tuple[float, float, str, bool]:
        """(headwind m/s, the wind's stamp, a note, whether it degrades the advice). No wind
        input: still air, no note, as before the wind input existed."""
        nan = float("nan")
        if self.headwind_override_mps is not None:
            return self.headwind_override_mps, nan, "", False
        wind = self._wind.latest
        if not isinstance(wind, WindInput):
            return 0.0, nan, "", False
        if self._wind.stamp_problem:
            return 0.0, nan, f"wind ignored ({self._wind.stamp_problem}): still air", True
        problems = check_wind(wind)
        if problems:
            return 0.0, nan, f"wind ignored ({'; '.join(problems)}): still air", True
        age = air.stamp_s - wind.stamp_s
        if abs(age) > WIND_TIMEOUT_S:
            return 0.0, nan, (f"wind {age:.0f} s older than the air data (more than "
                              f"{WIND_TIMEOUT_S:.0f} s): still air"), False
        if not math.isfinite(air.heading_rad):
            return 0.0, nan, "wind not used: the air data has no heading to resolve it", True
        return headwind_mps(wind, air.heading_rad), wind.stamp_s, "", False

    def _day(self, air: AirDataInput) -> tuple[float, str, str]:
        """Rules T1-T3 of one air_data sample (:func:`isa_deviation`), found once per sample:
        the checks, the solve key, the perf factor and the advice all ask."""
        memo = self._day_memo
        if memo is None or memo[0] is not air:
            memo = self._day_memo = (air, isa_deviation(air))
        return memo[1]

    def _sample_checks(self, sample: AirDataInput | EngineStateInput) -> list[str]:
        """The value rules (A1-A3, E1-E4) of one sample: a sample is immutable, so its verdict
        is found once and kept with the latest samples."""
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

    def _update_perf_factor(self, state: EngineStateInput, assessment: EngineAssessment) -> None:
        """Feed the perf factor, from inputs that pass every rule only."""
        air = self._air.latest
        if not isinstance(air, AirDataInput) or self._air.stamp_problem or \
                assessment.engine_out is None or assessment.problems or assessment.transients:
            return
        if abs(state.stamp_s - air.stamp_s) > self.config.staleness_timeout_s:
            return
        if not self.perf.wants(air.stamp_s) or self._sample_checks(air):
            return
        delta_isa, temperature_problem, _ = self._day(air)
        if temperature_problem:
            return
        atm = isa(air.pressure_altitude_m, delta_isa)
        tas = air.mach * float(atm.speed_of_sound_mps)
        if check_airspeed(tas, float(self.model.stall_tas_mps(float(atm.density_kgpm3),
                                                              float(state.gross_mass_kg)))):
            return
        # the model's level-flight burn here: read off the condition's solution (the one the
        # advisories use), or solved at this point when the Mach is off its grid
        # (its own cache: which samples reach the estimator differs between a node and a
        # replay, and must not decide which solution the advisories reuse)
        sol = self._solution(air, state, assessment.engine_out, self._usable_fuel(state),
                             self._perf_solutions)
        modelled = sol.values_at(air.mach, ("fuel_flow_kgps", "drag_n"))
        if modelled is None:
            lf = self.model.level_flight(air.mach, air.pressure_altitude_m,
                                         state.gross_mass_kg, assessment.engine_out, atm=atm,
                                         **lateral_policy(self.model, sol.condition))
            modelled = [float(lf.fuel_flow_kgps), float(lf.drag_n)]
        # the air-data stamp times the sample: an engine_state that arrives with no newer
        # air_data brings no new (Mach, altitude) information and must not count as steady
        self.perf.update(FuelSample(
            air.stamp_s, state.total_fuel_flow_kgps, modelled[0], tas,
            air.vertical_speed_mps, air.roll_rad, state.gross_mass_kg, modelled[1]))

    # -- advisories ------------------------------------------------------------------------
    def compute(self, now_s: float, clock_problem: str = "",
                perf_factor_override: float | None = None) -> Advisories:
        """The advisories from the latest inputs at ``now_s``. ``clock_problem``: the caller's
        clock cannot be trusted (why, in words): INVALID. ``perf_factor_override``: use this
        factor instead of the estimator's (offline replay of what a node used)."""
        try:
            return self._compute(now_s, clock_problem, perf_factor_override)
        except Exception as exc:      # the safety boundary: a failure must be loud
            stamp = now_s if math.isfinite(now_s) else 0.0
            reason = f"advisor core failed: {type(exc).__name__}: {exc}"
            return self._invalid(now_s, stamp, reason, (), (), None)

    def _input_stamps(self) -> tuple[float, float, float, float]:
        """The stamps of the two inputs an advisory is computed from, then the advisor's clock
        when each arrived (NaN: none, unknown)."""
        nan = float("nan")

        def received(slot: _InputSlot) -> float:
            return slot.received_s if slot.latest is not None and slot.received_s is not None \
                else nan

        return (self._air.latest.stamp_s if self._air.latest else nan,
                self._engines.latest.stamp_s if self._engines.latest else nan,
                received(self._air), received(self._engines))

    def _stamp(self, now_s: float) -> float:
        samples = (self._air.latest, self._engines.latest)
        return max((x.stamp_s for x in samples if x is not None and math.isfinite(x.stamp_s)),
                   default=now_s)

    def _problems(self, now_s: float) -> list[str]:
        """Every validity rule that the latest inputs break at ``now_s``."""
        air, eng = self._air.latest, self._engines.latest
        problems: list[str] = []
        if air is None:
            problems.append("waiting for air_data")
        if eng is None:
            problems.append("waiting for engine_state")
        timeout, tol = self.config.staleness_timeout_s, self.config.future_stamp_tolerance_s
        for name, slot in (("air_data", self._air), ("engine_state", self._engines)):
            if slot.latest is None:
                continue
            if slot.stamp_problem:
                problems.append(slot.stamp_problem)
            else:
                age = check_age(name, slot.latest.stamp_s, slot.received_s, now_s, timeout, tol)
                if age:
                    problems.append(age)
        if isinstance(air, AirDataInput):
            problems += self._sample_checks(air)
            if not problems:
                temperature_problem = self._day(air)[1]
                if temperature_problem:
                    problems.append(temperature_problem)
        if isinstance(eng, EngineStateInput):
            problems += self._sample_checks(eng)
            if self._assessment is not None:
                problems += list(self._assessment.problems)
        if not problems and isinstance(air, AirDataInput) and isinstance(eng, EngineStateInput):
            atm = isa(float(air.pressure_altitude_m), self._day(air)[0])
            problems += check_airspeed(air.mach * atm.speed_of_sound_mps,
                                       float(self.model.stall_tas_mps(atm.density_kgpm3,
                                                                      eng.gross_mass_kg)))
        return problems

    def _compute(self, now_s: float, clock_problem: str,
                 perf_factor_override: float | None) -> Advisories:
        stamp = self._stamp(now_s)
        problems = ([clock_problem] if clock_problem else []) + self._problems(now_s)
        eng = self._engines.latest
        assessment = self._assessment if isinstance(eng, EngineStateInput) else None
        operative = assessment.operative if assessment else ()
        pf = self.perf.factor if perf_factor_override is None else perf_factor_override
        diagnostics = self._input_diagnostics(problems, assessment, pf)
        if problems:
            return self._invalid(now_s, stamp, "; ".join(problems), operative, diagnostics, None,
                                 pf)
        air = self._air.latest
        assert isinstance(air, AirDataInput) and isinstance(eng, EngineStateInput)
        assert assessment is not None
        if assessment.all_out:
            glide = best_glide_tas_mps(self.model, air.pressure_altitude_m, air.mach,
                                       eng.gross_mass_kg)
            reason = (f"both engines out: no powered advisory; best glide {glide:.0f} m/s TAS "
                      f"(clean, both windmilling)")
            adv = self._invalid(now_s, stamp, reason, operative, diagnostics, None, pf)
            return replace(adv, speed=replace(adv.speed, best_glide_tas_mps=glide))
        return self._advise(now_s, stamp, air, eng, assessment, diagnostics, pf)

    def _input_diagnostics(self, problems: list[str], assessment: EngineAssessment | None,
                           pf: float) -> tuple[DiagnosticEntry, ...]:
        key = (tuple(problems), assessment, pf, self.perf.mode, self.perf.samples,
               self.perf.rejected)
        memo = self._diagnostics_memo
        if memo is not None and memo[0] == key:
            return memo[1]
        entries = self._make_input_diagnostics(problems, assessment, pf)
        self._diagnostics_memo = (key, entries)
        return entries

    def _make_input_diagnostics(self, problems: list[str], assessment: EngineAssessment | None,
                                pf: float) -> tuple[DiagnosticEntry, ...]:
        inputs = DiagnosticEntry("oei_advisor: inputs", 2 if problems else 0,
                                 "; ".join(problems) if problems else "inputs valid")
        if assessment is None:
            engines = DiagnosticEntry("oei_advisor: engines", 1, "no engine_state yet")
        elif assessment.problems:
            engines = DiagnosticEntry("oei_advisor: engines", 2, "; ".join(assessment.problems))
        elif assessment.transients:
            engines = DiagnosticEntry("oei_advisor: engines", 1,
                                      "; ".join(assessment.transients))
        else:
            label = "both engines out" if assessment.all_out else \
                f"engine out: {assessment.engine_out.value}"
            engines = DiagnosticEntry("oei_advisor: engines", 2 if assessment.all_out else 0,
                                      label)
        perf = DiagnosticEntry("oei_advisor: perf factor", 0,
                               f"{pf:.3f} ({self.perf.mode})",
                               (("perf_factor", f"{pf:.4f}"),
                                ("samples", str(self.perf.samples)),
                                ("rejected", str(self.perf.rejected))))
        return inputs, engines, perf

    def _invalid(self, now_s: float, stamp: float, reason: str, operative: tuple[bool, ...],
                 diagnostics: tuple[DiagnosticEntry, ...], engine_out: EngineOut | None,
                 pf: float | None = None) -> Advisories:
        status = Status(Validity.INVALID, reason)
        diagnostics = (*diagnostics, DiagnosticEntry("oei_advisor: advisory", 2, reason))
        pf = self.perf.factor if pf is None else pf
        return Advisories(
            now_s, SpeedAdvice(stamp, status, self.config.objective, self.config.schedule,
                               tuple(operative), pf),
            TrimAdvice(stamp, status), TurnAdvice(stamp, status), diagnostics, engine_out,
            *self._input_stamps())

    def _usable_fuel(self, eng: EngineStateInput) -> float:
        return usable_fuel_kg(self.aircraft.mass, eng.fuel_mass_kg, self.reserve_fraction)

    def _solution(self, air: AirDataInput, eng: EngineStateInput, engine_out: EngineOut,
                  usable: float, cache: OrderedDict | None = None) -> ConditionSolution:
        """The flight condition's solution, solved once and kept while the condition holds.
        Quantised so that reusing it changes no prediction by more than ~0.05 % (5 m, 5 kg).
        The perf factor is not in the key: it scales every fuel flow alike, so the optima do
        not move; _advise applies it to the cached (factor 1) figures."""
        cfg = self.config
        delta_isa = round(self._day(air)[0] / ISA_DEVIATION_STEP_K) * ISA_DEVIATION_STEP_K
        key = (engine_out, round(air.pressure_altitude_m / 5.0), round(eng.gross_mass_kg / 5.0),
               round(usable / 5.0), round(cfg.turn_bank_rad, 4), cfg.bank_toward_live_engine_rad,
               delta_isa, cfg.ceiling_residual_climb_mps)
        cache = self._solutions if cache is None else cache
        hit = cache.get(key)
        if hit is not None:
            cache.move_to_end(key)
            return hit
        sol = solve(self.model, FlightCondition(
            air.pressure_altitude_m, eng.gross_mass_kg, engine_out, usable,
            cfg.bank_toward_live_engine_rad, cfg.turn_bank_rad,
            cfg.ceiling_residual_climb_mps, delta_isa))
        cache[key] = sol
        if len(cache) > self.cache_size:
            cache.popitem(last=False)
        return sol

    def _analysis(self, air: AirDataInput, eng: EngineStateInput, engine_out: EngineOut,
                  headwind: float = 0.0, pf: float = 1.0
                  ) -> tuple[PointAnalysis, PointAnalysis | None]:
        """The point analysis (and, with all engines running, the one-engine-out one), read off
        the condition's solution; kept per condition, Mach bucket (the turn margins are at the
        present speed), headwind bucket (0.5 m/s: best range over the ground) and the perf
        factor's two thrust scales (0.005 steps: the optima stay below the Vmax of the factor
        as drag; perf/thrust_assurance.py)."""
        usable = self._usable_fuel(eng)
        sol = self._solution(air, eng, engine_out, usable)
        headwind = quantised_headwind_mps(headwind)
        scales = {"factor_thrust_scale": factor_thrust_scale(pf),
                  "assured_thrust_scale": assured_thrust_scale(pf)}
        key = (id(sol), round(air.mach / 0.005), self.config.schedule, headwind,
               *scales.values())
        hit = self._cache.get(key)
        if hit is not None and hit[0].solution is sol:
            self._cache.move_to_end(key)
            return hit
        point = analyse_point(self.model, sol.condition.altitude_m, sol.condition.mass_kg,
                              engine_out, mach=air.mach, schedule=self.config.schedule,
                              solution=sol, headwind_mps=headwind, **scales)
        shutdown = None
        if engine_out is EngineOut.NONE:
            oei = self._solution(air, eng, EngineOut.RIGHT, usable)
            shutdown = analyse_point(self.model, oei.condition.altitude_m,
                                     oei.condition.mass_kg, EngineOut.RIGHT, mach=air.mach,
                                     schedule=self.config.schedule, solution=oei,
                                     headwind_mps=headwind, **scales)
        self._cache[key] = (point, shutdown)
        if len(self._cache) > self.cache_size:
            self._cache.popitem(last=False)
        return point, shutdown

    @staticmethod
    def _per_point(point: PointAnalysis, key: object, make: Callable[[], T]) -> T:
        """A figure that depends on the point analysis only, made once per analysis."""
        memo = point.__dict__.setdefault("_advisor_memo", {})
        if key not in memo:
            memo[key] = make()
        return memo[key]

    def _trim_at(self, mach: float, altitude_m: float, point: PointAnalysis
                 ) -> TrimState | None:
        """The trim at ``mach``: read off the condition's solution at its altitude; at another
        altitude (the level-off altitude of a drift-down) solved there, once per analysis."""
        if not math.isfinite(mach):
            return None
        sol = point.solution
        assert sol is not None
        if altitude_m == sol.condition.altitude_m:
            memo = sol.memo("trim_by_mach")
            trim = memo.get(mach)
            if trim is None:
                if len(memo) >= 16:
                    memo.pop(next(iter(memo)))      # the oldest Mach read
                trim = memo[mach] = trim_of(sol, mach)
            return trim
        memo = sol.memo("trim_elsewhere")
        key = (mach, altitude_m)
        if key not in memo:
            memo[key] = trim_state(self.model, self.model.level_flight(
                mach, altitude_m, sol.condition.mass_kg, sol.condition.engine_out,
                atm=isa(altitude_m, sol.condition.delta_isa_k),
                **lateral_policy(self.model, sol.condition)))
        return memo[key]

    def _target(self, point: PointAnalysis, assessment: EngineAssessment, notes: list[str]
                ) -> tuple[float, float, Validity]:
        """The advised Mach, the altitude it applies at, and the validity so far."""
        cfg = self.config
        chosen = point.best_range if cfg.objective is Objective.RANGE else point.best_endurance
        dd = point.drift_down
        if dd.holdable and chosen.feasible:
            return chosen.mach, point.altitude_m, Validity.VALID
        if not dd.holdable:
            notes.append(f"altitude cannot be held on {assessment.operative.count(True)} "
                         f"engine(s): drift down to {dd.target_altitude_m:.0f} m at "
                         f"M{dd.target_mach:.3f} ({dd.target_tas_mps:.0f} m/s TAS there)")
            return dd.target_mach, dd.target_altitude_m, Validity.VALID
        notes.append("no sustainable speed at this altitude and mass")
        return float("nan"), point.altitude_m, Validity.DEGRADED

    def _present_speed_notes(self, air: AirDataInput, env, holdable: bool = True
                             ) -> tuple[list[str], Validity]:
        a = env.speed_of_sound_mps
        v = air.mach * a
        notes: list[str] = []
        validity = Validity.VALID
        if holdable and math.isfinite(env.max_level_mach) and not env.max_level_capped and \
                air.mach > env.max_level_mach:
            notes.append(f"present speed M{air.mach:.3f} ({v:.0f} m/s) is above Vmax "
                         f"M{env.max_level_mach:.3f} ({env.max_level_mach * a:.0f} m/s), the "
                         f"thrust-limited level-flight speed: it cannot be held level")
            validity = Validity.DEGRADED
        if holdable and math.isfinite(env.min_level_mach) and air.mach < env.min_level_mach:
            notes.append(f"present speed M{air.mach:.3f} ({v:.0f} m/s) is below Vmin "
                         f"M{env.min_level_mach:.3f} ({env.min_level_mach * a:.0f} m/s), the "
                         f"thrust-limited level-flight speed: it cannot be held level")
            validity = Validity.DEGRADED
        if math.isfinite(env.vmca_mach) and air.mach < env.vmca_mach:
            notes.append(f"present speed {v:.0f} m/s is below Vmca {env.vmca_mach * a:.0f} m/s")
        if air.mach < env.stall_mach:
            notes.append(f"present speed {v:.0f} m/s is below the clean stall speed "
                         f"{env.stall_mach * a:.0f} m/s")
            validity = Validity.DEGRADED
        if air.mach > env.max_operating_mach:
            notes.append(f"present speed M{air.mach:.3f} is above Vmo/Mmo "
                         f"(M{env.max_operating_mach:.3f} here)")
        return notes, validity

    def _advise(self, now_s: float, stamp: float, air: AirDataInput, eng: EngineStateInput,
                assessment: EngineAssessment, diagnostics: tuple[DiagnosticEntry, ...],
                pf: float) -> Advisories:
        engine_out = assessment.engine_out
        assert engine_out is not None
        headwind, wind_stamp, wind_note, wind_degrades = self._headwind(air)
        point, shutdown = self._analysis(air, eng, engine_out, headwind, pf)
        notes: list[str] = list(assessment.transients) + list(assessment.notes)
        if wind_note:
            notes.append(wind_note)
        temperature_note = self._day(air)[2]
        if temperature_note:
            notes.append(temperature_note)
        target_mach, target_alt, validity = self._target(point, assessment, notes)
        if assessment.transients:
            validity = Validity.DEGRADED
        if self._usable_fuel(eng) <= 0:
            validity = Validity.DEGRADED
            notes.append("no usable fuel above the reserve")
        speed_notes, speed_validity = self._present_speed_notes(air, point.envelope,
                                                                point.drift_down.holdable)
        notes += speed_notes
        validity = max(validity, speed_validity)
        assurance_note = self._assurance_note(point, target_mach)
        if assurance_note:
            notes.append(assurance_note)
        if wind_degrades or temperature_note:
            validity = max(validity, Validity.DEGRADED)
        status = Status(validity, "; ".join(notes))
        speed = self._speed_advice(stamp, status, point, shutdown, assessment, target_mach,
                                   target_alt, pf)
        if math.isfinite(wind_stamp) or self.headwind_override_mps is not None:
            received = self._wind.received_s if math.isfinite(wind_stamp) else None
            speed = replace(speed, headwind_mps=headwind, wind_stamp_s=wind_stamp,
                            wind_received_s=float("nan") if received is None else received)
        trim = self._trim_advice(stamp, air, point, target_mach, target_alt)
        # the side advised last for this engine state: the decision's hysteresis
        previous = self._turn_side[1] if self._turn_side[0] is engine_out else None
        rec = recommend_turn(point.turn_margins, previous)
        self._turn_side = (engine_out, rec.preferred)
        turn_status = Status(Validity.VALID, rec.reason) if rec.preferred is not TurnSide.NONE \
            else Status(Validity.DEGRADED, rec.reason)
        turn = TurnAdvice(stamp, turn_status, rec)
        result = self._advisory_entry(validity, status.reason, target_mach, point.ceiling_m)
        margin = DiagnosticEntry(
            "oei_advisor: thrust margin", 1 if assurance_note else 0,
            assurance_note or "the altitude and the advised speed are within the assured "
            "limits",
            (("assured_thrust_scale", f"{point.assured_thrust_scale:.3f}"),
             ("assured_ceiling_m", f"{point.assured_ceiling_m:.0f}")))
        return Advisories(now_s, speed, trim, turn, (*diagnostics, margin, result), engine_out,
                          *self._input_stamps())

    @staticmethod
    def _assurance_note(point: PointAnalysis, target_mach: float) -> str:
        """Where the advice leans on thrust it cannot confirm (perf/thrust_assurance.py): the
        altitude, or the advised speed, is held by the model's thrust but not by the assured
        thrust. Said in the reason and as a WARN in /diagnostics; the validity stands (the
        speeds are the best the model knows; what is uncertain is whether they hold)."""
        if not point.drift_down.holdable:
            return ""
        cause = (f"the live engine {100 * UNSEEN_THRUST_DEFICIT_FRACTION:.0f} % weak, which "
                 f"no fuel-flow factor shows, and the perf factor as drag")
        if point.altitude_m > point.assured_ceiling_m:
            return (f"the altitude is above the assured ceiling {point.assured_ceiling_m:.0f} m "
                    f"({cause}); the model's ceiling is {point.ceiling_m:.0f} m")
        assured = point.envelope.assured_max_level_mach
        above = [f"{label} M{mach:.3f}" for label, mach in (
            ("the target", target_mach), ("best range", point.best_range.mach),
            ("best endurance", point.best_endurance.mach))
            if math.isfinite(mach) and mach > assured + 1e-4]
        if above:
            return (f"{', '.join(above)} above the assured Vmax M{assured:.3f} ({cause})")
        return ""

    def _advisory_entry(self, validity: Validity, reason: str, target_mach: float,
                        ceiling_m: float) -> DiagnosticEntry:
        """The advisory's /diagnostics entry: the same one while what it says is the same."""
        key = (validity, reason, target_mach, ceiling_m)
        memo = self._entry_memo
        if memo is not None and memo[0] == key:
            return memo[1]
        entry = DiagnosticEntry("oei_advisor: advisory", int(validity),
                                reason or "advisories valid",
                                (("target_mach", f"{target_mach:.4f}"),
                                 ("ceiling_m", f"{ceiling_m:.0f}")))
        self._entry_memo = (key, entry)
        return entry

    def _speed_advice(self, stamp: float, status: Status, point: PointAnalysis,
                      shutdown: PointAnalysis | None, assessment: EngineAssessment,
                      target_mach: float, target_alt: float, pf: float) -> SpeedAdvice:
        cfg = self.config
        env = point.envelope
        a = env.speed_of_sound_mps

        def target_speeds() -> tuple[float, float]:
            target_atm = isa(float(target_alt), point.solution.condition.delta_isa_k)
            tas = target_mach * float(target_atm.speed_of_sound_mps)
            cas = float(cas_from_mach(target_mach, target_atm.pressure_pa)) \
                if math.isfinite(target_mach) else float("nan")
            return tas, cas

        target_tas, target_cas = self._per_point(point, ("target", target_mach, target_alt),
                                                 target_speeds)

        def scaled(o: Optimum) -> Optimum:
            """The cached factor-1 optimum with the perf factor applied."""
            if not o.feasible:
                return _no_optimum(o.objective)
            return replace(o, range_m=o.range_m / pf, endurance_s=o.endurance_s / pf,
                           specific_range_mpkg=o.specific_range_mpkg / pf,
                           fuel_flow_kgps=o.fuel_flow_kgps * pf)

        def advice(o: Optimum) -> Optimum:
            return self._per_point(point, ("optimum", o.objective, pf), lambda: scaled(o))

        gain, oei_end, oei_hold = float("nan"), float("nan"), False
        if shutdown is not None:
            oei_hold = shutdown.drift_down.holdable and shutdown.best_endurance.feasible
            if oei_hold and point.best_endurance.endurance_s > 0:
                oei_end = shutdown.best_endurance.endurance_s / pf
                gain = shutdown.best_endurance.endurance_s / point.best_endurance.endurance_s - 1.0
        return SpeedAdvice(
            stamp, status, cfg.objective, cfg.schedule, assessment.operative, pf,
            target_mach=target_mach, target_tas_mps=target_tas, target_cas_mps=target_cas,
            best_range=advice(point.best_range), best_endurance=advice(point.best_endurance),
            stall_tas_mps=env.stall_mach * a, vmca_tas_mps=env.vmca_mach * a,
            min_level_tas_mps=env.min_level_mach * a, max_level_tas_mps=env.advisable_max_mach * a,
            max_operating_tas_mps=env.max_operating_mach * a,
            ceiling_m=point.ceiling_m, altitude_holdable=point.drift_down.holdable,
            delta_isa_k=point.solution.condition.delta_isa_k,
            absolute_ceiling_m=point.solution.absolute_ceiling_m,
            ceiling_residual_climb_mps=point.solution.condition.residual_climb_mps,
            driftdown=drift_down_profile(point.solution, point.drift_down.target_altitude_m),
            driftdown_altitude_m=point.drift_down.target_altitude_m,
            driftdown_tas_mps=point.drift_down.target_tas_mps,
            one_engine_out_best_endurance_s=oei_end, shutdown_endurance_gain_fraction=gain,
            shutdown_altitude_holdable=oei_hold,
            assured_thrust_scale=point.assured_thrust_scale,
            assured_max_level_tas_mps=(min(env.assured_max_level_mach, env.max_speed_mach) * a
                                       if not math.isnan(env.assured_max_level_mach)
                                       else float("nan")),
            assured_ceiling_m=point.assured_ceiling_m,
        )

    def _trim_advice(self, stamp: float, air: AirDataInput, point: PointAnalysis,
                     target_mach: float, target_alt: float) -> TrimAdvice:
        """Trim now, and at the advised speed where it is to be flown (the level-off altitude
        in a drift-down)."""
        present = self._trim_at(air.mach, point.altitude_m, point)
        advised = self._per_point(point, ("advised_trim", target_mach, target_alt),
                                  lambda: self._trim_at(target_mach, target_alt, point))
        limits = [t.limiting_surface for t in (present, advised) if t and t.limiting_surface]
        status = Status(Validity.VALID, "") if not limits else Status(
            Validity.DEGRADED, "beyond a hard limit in the trim: " +
            ", ".join(sorted(set(limits))))
        return TrimAdvice(stamp, status, present, advised)
