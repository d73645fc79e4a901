"""The advisor core: latest inputs in, advisories and a status out. Pure and deterministic:
no ROS, no wall clock (the caller passes ``now_s`` in the inputs' time base)."""

from __future__ import annotations

import enum
import math
from collections import OrderedDict
from dataclasses import dataclass, field, replace

from oei_advisor.advisor.engine_health import EngineAssessment, assess_engines
from oei_advisor.advisor.input_checks import check_air_data, check_engine_state
from oei_advisor.advisor.inputs import AirDataInput, EngineStateInput
from oei_advisor.advisor.perf_factor import PerfFactorEstimator
from oei_advisor.aircraft.loader import Aircraft, load_aircraft
from oei_advisor.perf.atmosphere import cas_from_mach, isa
from oei_advisor.perf.cruise import Objective, Optimum, Schedule
from oei_advisor.perf.model import EngineOut, PerformanceModel
from oei_advisor.perf.point import PointAnalysis, TrimState, analyse_point, trim_state
from oei_advisor.perf.turning import TurnRecommendation, TurnSide


class Validity(enum.IntEnum):
    VALID = 0
    DEGRADED = 1
    INVALID = 2


@dataclass(frozen=True)
class Status:
    validity: Validity
    reason: str

    @staticmethod
    def ok(note: str = "") -> Status:
        return Status(Validity.VALID, note)


@dataclass(frozen=True)
class AdvisorConfig:
    objective: Objective = Objective.ENDURANCE
    schedule: Schedule = Schedule.CONSTANT_ALTITUDE_CONSTANT_SPEED
    staleness_timeout_s: float = 1.0
    bank_toward_live_engine_rad: float = 0.0      # 0: zero-sideslip trim advice
    reserve_fuel_fraction: float = 0.10           # of tank capacity, kept unburnt
    turn_bank_rad: float = math.radians(20.0)
    perf_factor_mode: str = "estimate"
    perf_factor_value: float = 1.0
    perf_factor_tau_s: float = 30.0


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
    max_level_tas_mps: float = float("nan")
    ceiling_m: float = float("nan")
    altitude_holdable: bool = False
    driftdown_altitude_m: float = float("nan")
    driftdown_tas_mps: float = float("nan")
    one_engine_out_best_endurance_s: float = float("nan")
    shutdown_endurance_gain_fraction: float = float("nan")
    shutdown_altitude_holdable: bool = False
    best_glide_tas_mps: float = float("nan")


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


@dataclass
class _InputSlot:
    latest: object | None = None
    backwards: str = ""


@dataclass
class Advisor:
    """Holds the latest inputs and turns them into advisories on request."""

    config: AdvisorConfig = field(default_factory=AdvisorConfig)
    aircraft: Aircraft | None = None
    variant: str = "corrected"
    cache_size: int = 64

    def __post_init__(self) -> None:
        self.aircraft = self.aircraft or load_aircraft()
        self.model = PerformanceModel(self.aircraft, self.variant)
        self._air = _InputSlot()
        self._engines = _InputSlot()
        self._cache: OrderedDict[tuple, tuple[PointAnalysis, PointAnalysis | None]] = \
            OrderedDict()
        self.perf = PerfFactorEstimator(self.config.perf_factor_mode,
                                        self.config.perf_factor_value,
                                        self.config.perf_factor_tau_s)
        self.last_engine_out: EngineOut | None = None

    # -- configuration ---------------------------------------------------------------------
    def reconfigure(self, **changes: object) -> None:
        """Change settings at run time; they apply from the next advisory."""
        self.config = replace(self.config, **changes)
        self.perf.mode = self.config.perf_factor_mode
        self.perf.fixed_value = self.config.perf_factor_value
        self.perf.tau_s = self.config.perf_factor_tau_s

    # -- inputs ----------------------------------------------------------------------------
    @staticmethod
    def _accept(slot: _InputSlot, sample: AirDataInput | EngineStateInput, name: str) -> None:
        previous = slot.latest
        slot.backwards = ""
        if previous is not None and math.isfinite(sample.stamp_s) and \
                sample.stamp_s < previous.stamp_s:       # type: ignore[attr-defined]
            jump = previous.stamp_s - sample.stamp_s      # type: ignore[attr-defined]
            slot.backwards = f"{name} stamp went backwards by {jump:.3f} s (time reset?)"
        slot.latest = sample

    def update_air_data(self, air: AirDataInput) -> None:
        self._accept(self._air, air, "air_data")

    def update_engine_state(self, state: EngineStateInput) -> bool:
        """Store an engine_state sample; returns True when the engine configuration changed
        (the node then publishes at once)."""
        self._accept(self._engines, state, "engine_state")
        assessment = assess_engines(state, self.aircraft.propulsion.engine_count)
        changed = assessment.engine_out != self.last_engine_out
        self.last_engine_out = assessment.engine_out
        self._update_perf_factor(state, assessment)
        return changed

    def _update_perf_factor(self, state: EngineStateInput, assessment: EngineAssessment) -> None:
        air = self._air.latest
        if not isinstance(air, AirDataInput) or assessment.engine_out is None:
            return
        if check_air_data(air) or check_engine_state(state, self.aircraft):
            return
        if abs(state.stamp_s - air.stamp_s) > self.config.staleness_timeout_s:
            return
        if not self.perf.wants(air.stamp_s):
            return
        lf = self.model.level_flight(air.mach, air.pressure_altitude_m, state.gross_mass_kg,
                                     assessment.engine_out)
        # the air-data stamp times the sample: an engine_state that arrives with no newer
        # air_data brings no new (Mach, altitude) information and must not count as steady
        self.perf.update(air.stamp_s, state.total_fuel_flow_kgps, float(lf.fuel_flow_kgps),
                         mach=air.mach, vertical_speed_mps=air.vertical_speed_mps,
                         roll_rad=air.roll_rad)

    # -- advisories ------------------------------------------------------------------------
    def compute(self, now_s: float) -> Advisories:
        self._now_s = now_s
        air, eng = self._air.latest, self._engines.latest
        stamp = max((x.stamp_s for x in (air, eng) if x is not None
                     and math.isfinite(x.stamp_s)), default=now_s)
        problems: list[str] = []
        if air is None:
            problems.append("waiting for air_data")
        if eng is None:
            problems.append("waiting for engine_state")
        for slot in (self._air, self._engines):
            if slot.backwards:
                problems.append(slot.backwards)
        timeout = self.config.staleness_timeout_s
        for name, sample in (("air_data", air), ("engine_state", eng)):
            if sample is not None and math.isfinite(sample.stamp_s) and \
                    now_s - sample.stamp_s > timeout:
                problems.append(f"{name} is stale: {now_s - sample.stamp_s:.2f} s old "
                                f"(timeout {timeout:.2f} s)")
        if isinstance(air, AirDataInput):
            problems += check_air_data(air)
        if isinstance(eng, EngineStateInput):
            problems += check_engine_state(eng, self.aircraft)
        assessment = assess_engines(eng, self.aircraft.propulsion.engine_count) if \
            isinstance(eng, EngineStateInput) else None
        if assessment is not None:
            problems += list(assessment.problems)
        operative = assessment.operative if assessment else ()
        diagnostics = self._input_diagnostics(problems, assessment)
        if problems:
            return self._invalid(stamp, "; ".join(problems), operative, diagnostics, None)
        assert isinstance(air, AirDataInput) and isinstance(eng, EngineStateInput)
        if assessment.all_out:
            glide = self._best_glide_tas(air, eng)
            reason = (f"both engines out: no powered advisory; best glide {glide:.0f} m/s TAS "
                      f"(clean, both windmilling)")
            adv = self._invalid(stamp, reason, operative, diagnostics, None)
            return replace(adv, speed=replace(adv.speed, best_glide_tas_mps=glide))
        return self._advise(stamp, air, eng, assessment, diagnostics)

    def _input_diagnostics(self, problems: list[str],
                           assessment: EngineAssessment | None) -> tuple[DiagnosticEntry, ...]:
        inputs = DiagnosticEntry("oei_advisor: inputs", 2 if problems else 0,
                                 "; ".join(problems) if problems else "inputs valid")
        if assessment is None:
            engines = DiagnosticEntry("oei_advisor: engines", 1, "no engine_state yet")
        elif assessment.problems:
            engines = DiagnosticEntry("oei_advisor: engines", 2, "; ".join(assessment.problems))
        else:
            label = "both engines out" if assessment.all_out else \
                f"engine out: {assessment.engine_out.value}"
            engines = DiagnosticEntry("oei_advisor: engines", 2 if assessment.all_out else 0,
                                      label)
        perf = DiagnosticEntry("oei_advisor: perf factor", 0,
                               f"{self.perf.factor:.3f} ({self.perf.mode})",
                               (("perf_factor", f"{self.perf.factor:.4f}"),
                                ("samples", str(self.perf.samples))))
        return inputs, engines, perf

    def _invalid(self, stamp: float, reason: str, operative: tuple[bool, ...],
                 diagnostics: tuple[DiagnosticEntry, ...], engine_out: EngineOut | None
                 ) -> Advisories:
        status = Status(Validity.INVALID, reason)
        diagnostics = (*diagnostics, DiagnosticEntry("oei_advisor: advisory", 2, reason))
        return Advisories(
            self._now_s, SpeedAdvice(stamp, status, self.config.objective, self.config.schedule,
                        tuple(operative), self.perf.factor),
            TrimAdvice(stamp, status), TurnAdvice(stamp, status), diagnostics, engine_out)

    def _usable_fuel(self, eng: EngineStateInput) -> float:
        reserve = self.config.reserve_fuel_fraction * self.aircraft.mass.fuel_capacity_kg
        return max(eng.fuel_mass_kg - reserve, 0.0)

    def _analysis(self, air: AirDataInput, eng: EngineStateInput,
                  engine_out: EngineOut) -> tuple[PointAnalysis, PointAnalysis | None]:
        """Cached point analysis (and, with all engines running, the one-engine-out one)."""
        usable = self._usable_fuel(eng)
        # quantised so that a cache hit changes no prediction by more than ~0.05 %
        # The perf factor is not in the key: it scales every fuel flow alike, so the optima
        # do not move; _advise applies it to the cached (factor 1) figures.
        # The turn margins are evaluated at the present speed, hence the Mach in the key.
        key = (engine_out, round(air.pressure_altitude_m / 5.0), round(eng.gross_mass_kg / 5.0),
               round(usable / 5.0), round(air.mach / 0.005), self.config.schedule,
               round(self.config.turn_bank_rad, 4))
        hit = self._cache.get(key)
        if hit is not None:
            self._cache.move_to_end(key)
            return hit
        kwargs = dict(usable_fuel_kg=usable, turn_bank_rad=self.config.turn_bank_rad,
                      schedule=self.config.schedule, perf_factor=1.0)
        alt, mass = air.pressure_altitude_m, eng.gross_mass_kg
        point = analyse_point(self.model, alt, mass, engine_out, mach=air.mach, **kwargs)
        shutdown = None
        if engine_out is EngineOut.NONE:
            shutdown = analyse_point(self.model, alt, mass, EngineOut.RIGHT, mach=air.mach,
                                     **kwargs)
        self._cache[key] = (point, shutdown)
        if len(self._cache) > self.cache_size:
            self._cache.popitem(last=False)
        return point, shutdown

    def _trim_at(self, mach: float, air: AirDataInput, eng: EngineStateInput,
                 engine_out: EngineOut) -> TrimState | None:
        if not math.isfinite(mach):
            return None
        bank = self.config.bank_toward_live_engine_rad
        kw: dict = {"zero_sideslip": True} if bank <= 0 or engine_out is EngineOut.NONE else \
            {"bank_rad": engine_out.live_side_sign * bank}
        lf = self.model.level_flight(mach, air.pressure_altitude_m, eng.gross_mass_kg,
                                     engine_out, **kw)
        return trim_state(self.model, lf)

    def _best_glide_tas(self, air: AirDataInput, eng: EngineStateInput) -> float:
        a = self.aircraft.aero
        atm = isa(air.pressure_altitude_m)
        cd0 = a.cd0_clean + 2 * float(self.model.aero.windmilling_drag_coefficient(air.mach))
        cl = math.sqrt(cd0 / a.k_induced_clean)
        w = eng.gross_mass_kg * 9.80665
        return math.sqrt(2 * w / (float(atm.density_kgpm3) * self.model.wing_area_m2 * cl))

    def _advise(self, stamp: float, air: AirDataInput, eng: EngineStateInput,
                assessment: EngineAssessment,
                diagnostics: tuple[DiagnosticEntry, ...]) -> Advisories:
        engine_out = assessment.engine_out
        assert engine_out is not None
        point, shutdown = self._analysis(air, eng, engine_out)
        cfg = self.config
        a = point.envelope.speed_of_sound_mps
        notes: list[str] = list(assessment.notes)
        validity = Validity.VALID
        chosen = point.best_range if cfg.objective is Objective.RANGE else point.best_endurance
        if point.drift_down.holdable and chosen.feasible:
            target_mach = chosen.mach
        elif not point.drift_down.holdable:
            target_mach = point.drift_down.target_mach
            notes.append(f"altitude cannot be held on {assessment.operative.count(True)} "
                         f"engine(s): drift down to {point.drift_down.target_altitude_m:.0f} m "
                         f"at M{target_mach:.3f}")
        else:
            target_mach = float("nan")
            validity = Validity.DEGRADED
            notes.append("no sustainable speed at this altitude and mass")
        if self._usable_fuel(eng) <= 0:
            validity = Validity.DEGRADED
            notes.append("no usable fuel above the reserve")
        env = point.envelope
        v = air.mach * a
        if math.isfinite(env.vmca_mach) and air.mach < env.vmca_mach:
            notes.append(f"present speed {v:.0f} m/s is below Vmca {env.vmca_mach * a:.0f} m/s")
        if air.mach < env.stall_mach:
            notes.append(f"present speed {v:.0f} m/s is below the clean stall speed")
        p_pa = float(isa(air.pressure_altitude_m).pressure_pa)

        pf = self.perf.factor

        def advice(o: Optimum) -> Optimum:
            """The cached factor-1 optimum with the perf factor applied."""
            if not o.feasible:
                return _no_optimum(o.objective)
            return replace(o, range_m=o.range_m / pf, endurance_s=o.endurance_s / pf,
                           specific_range_mpkg=o.specific_range_mpkg / pf,
                           fuel_flow_kgps=o.fuel_flow_kgps * pf)

        gain, oei_end, oei_hold = float("nan"), float("nan"), False
        if shutdown is not None:
            oei_hold = shutdown.drift_down.holdable and shutdown.best_endurance.feasible
            if oei_hold:
                oei_end = shutdown.best_endurance.endurance_s / pf
                gain = shutdown.best_endurance.endurance_s / point.best_endurance.endurance_s - 1.0
        status = Status(validity, "; ".join(notes))
        speed = SpeedAdvice(
            stamp, status, cfg.objective, cfg.schedule, assessment.operative, self.perf.factor,
            target_mach=target_mach, target_tas_mps=target_mach * a,
            target_cas_mps=float(cas_from_mach(target_mach, p_pa)) if math.isfinite(target_mach)
            else float("nan"),
            best_range=advice(point.best_range), best_endurance=advice(point.best_endurance),
            stall_tas_mps=env.stall_mach * a, vmca_tas_mps=env.vmca_mach * a,
            min_level_tas_mps=env.min_level_mach * a, max_level_tas_mps=env.max_level_mach * a,
            ceiling_m=point.ceiling_m, altitude_holdable=point.drift_down.holdable,
            driftdown_altitude_m=point.drift_down.target_altitude_m,
            driftdown_tas_mps=point.drift_down.target_mach * a,
            one_engine_out_best_endurance_s=oei_end, shutdown_endurance_gain_fraction=gain,
            shutdown_altitude_holdable=oei_hold,
        )
        present = self._trim_at(air.mach, air, eng, engine_out)
        advised = self._trim_at(target_mach, air, eng, engine_out)
        limits = [t.limiting_surface for t in (present, advised) if t and t.limiting_surface]
        trim_status = Status(Validity.VALID, "") if not limits else Status(
            Validity.DEGRADED, "control limit exceeded: " + ", ".join(sorted(set(limits))))
        trim = TrimAdvice(stamp, trim_status, present, advised)
        rec = point.turn
        turn_status = Status(Validity.VALID, rec.reason) if rec.preferred is not TurnSide.NONE \
            else Status(Validity.DEGRADED, rec.reason)
        turn = TurnAdvice(stamp, turn_status, rec)
        result = DiagnosticEntry("oei_advisor: advisory", int(validity),
                                 status.reason or "advisories valid",
                                 (("target_mach", f"{target_mach:.4f}"),
                                  ("ceiling_m", f"{point.ceiling_m:.0f}")))
        return Advisories(self._now_s, speed, trim, turn, (*diagnostics, result), engine_out)

