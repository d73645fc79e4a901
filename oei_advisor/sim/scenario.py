"""Scenario files: YAML timelines that fly the simulated aircraft.

    name: oei_loiter
    initial: {altitude_ft: 10000, mach: 0.45, heading_deg: 90,
              gross_mass_kg: 60000, fuel_mass_kg: 10000, isa_deviation_k: 10}
    events:
      - {t_s: 60, fail_engine: right}
      - {t_s: 120, set_objective: endurance}
      - {t_s: 200, turn: {heading_change_deg: -180, bank_deg: 20}}
      - {t_s: 900, end: true}

Keys carry their unit; ``_ft``, ``_deg`` and ``_kt`` are converted to SI on load (these files
are written by people). ``isa_deviation_k`` is the day's temperature: JSBSim's atmosphere runs
that far from ISA (default 0). Event kinds: fail_engine, restore_engine (left | right | index),
set_objective (range | endurance), turn, set_speed (tas_mps or tas_kt), set_altitude (m or ft),
follow_advisor (bool), divert ({bank_deg}: turn onto the course to the advisor's best alternate at
that bank, then follow it), inject_fault ({kind: nan_mach | dropout | stale_air_data | inf_mass |
future_stamp | mass_below_empty | engine_contradiction, duration_s, engine (for
engine_contradiction; default right)}), end.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from oei_advisor.sim.jsbsim_model import InitialConditions
from oei_advisor.units import FT_TO_M, KT_TO_MPS

EVENT_KINDS = ("fail_engine", "restore_engine", "set_objective", "turn", "set_speed",
               "set_altitude", "follow_advisor", "divert", "inject_fault", "end")
# sensor faults the bridge can inject into what it publishes (the aircraft flies on)
FAULT_KINDS = ("nan_mach", "dropout", "stale_air_data", "inf_mass", "engine_contradiction",
               "future_stamp", "mass_below_empty")


class ScenarioError(ValueError):
    """A scenario file that cannot be flown, with the reason."""


@dataclass(frozen=True)
class Event:
    t_s: float
    kind: str
    value: Any = None

    def describe(self) -> str:
        return f"t={self.t_s:.0f} s {self.kind} {self.value if self.value is not None else ''}"


@dataclass(frozen=True)
class Scenario:
    name: str
    initial: InitialConditions
    events: tuple[Event, ...] = field(default_factory=tuple)

    @property
    def end_s(self) -> float:
        ends = [e.t_s for e in self.events if e.kind == "end"]
        return ends[0] if ends else (self.events[-1].t_s if self.events else 0.0)


# physical and practical ranges of what a scenario may ask for (the sim bridge's own parameter
# ranges, and JSBSim's 737 envelope); a value outside is a typo or a unit slip
INITIAL_RANGES = {"altitude_m": (0.0, 12_000.0), "mach": (0.15, 0.85),
                  "cas_mps": (50.0, 200.0), "heading_rad": (0.0, 2 * math.pi),
                  "gross_mass_kg": (40_000.0, 70_000.0), "fuel_mass_kg": (0.0, 16_000.0),
                  "isa_deviation_k": (-40.0, 40.0),
                  "latitude_rad": (-math.pi / 2, math.pi / 2),
                  "longitude_rad": (-math.pi, math.pi)}
MAX_SCENARIO_S = 86_400.0            # a day of sim time: a longer timeline is a typo
MAX_FAULT_S = 3_600.0
TAS_RANGE_MPS = (50.0, 300.0)
MAX_HEADING_CHANGE_RAD = 4 * math.pi


def _number(value: Any, where: str) -> float:
    """A finite number (a bool, a list, a string or NaN is not one)."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ScenarioError(f"{where}: expected a number, got {value!r}")
    try:
        number = float(value)
    except OverflowError:                 # an integer of hundreds of digits
        raise ScenarioError(f"{where}: {str(value)[:12]}... is too large to be a number here")\
            from None
    if not math.isfinite(number):
        raise ScenarioError(f"{where}: expected a finite number, got {value!r}")
    return number


def _in_range(value: float, lo: float, hi: float, where: str, unit: str = "") -> float:
    if not lo <= value <= hi:
        raise ScenarioError(f"{where} = {value:g}{unit} is outside [{lo:g}, {hi:g}]{unit}")
    return value


def _mapping(value: Any, where: str) -> dict[str, Any]:
    if not isinstance(value, dict):
        raise ScenarioError(f"{where}: expected a mapping, got {type(value).__name__}")
    return value


def _si(raw: Any, where: str) -> dict[str, float]:
    out: dict[str, float] = {}
    for key, value in _mapping(raw, where).items():
        number = _number(value, f"{where}.{key}")
        key = str(key)
        if key.endswith("_ft"):
            out[key[:-3] + "_m"] = number * FT_TO_M
        elif key.endswith("_deg"):
            out[key[:-4] + "_rad"] = math.radians(number)
        elif key.endswith("_kt"):
            out[key[:-3] + "_mps"] = number * KT_TO_MPS
        else:
            out[key] = number
    return out


def _engine(value: Any, where: str) -> int:
    if isinstance(value, bool):
        raise ScenarioError(f"{where}: engine must be left, right, 0 or 1, not {value!r}")
    if value in ("left", 0):
        return 0
    if value in ("right", 1):
        return 1
    raise ScenarioError(f"{where}: engine must be left, right, 0 or 1, not {value!r}")


def _flag(value: Any, where: str) -> bool:
    if not isinstance(value, bool):
        raise ScenarioError(f"{where}: expected true or false, got {value!r}")
    return value


def _turn(value: Any, where: str) -> dict[str, float]:
    turn = _si(value, f"{where}.turn")
    if set(turn) != {"heading_change_rad", "bank_rad"}:
        raise ScenarioError(f"{where}: turn needs heading_change_deg and bank_deg")
    if not 0 < abs(turn["bank_rad"]) <= math.radians(35):
        raise ScenarioError(f"{where}: turn bank must be within (0, 35] deg")
    if not 0 < abs(turn["heading_change_rad"]) <= MAX_HEADING_CHANGE_RAD:
        raise ScenarioError(f"{where}: turn heading change must be within (0, 720] deg")
    return turn


def _divert(value: Any, where: str) -> dict[str, float]:
    divert = _si(value, f"{where}.divert")
    if set(divert) != {"bank_rad"}:
        raise ScenarioError(f"{where}: divert needs bank_deg")
    if not 0 < divert["bank_rad"] <= math.radians(35):
        raise ScenarioError(f"{where}: divert bank must be within (0, 35] deg")
    return divert


def _single(value: Any, where: str, key: str, lo: float, hi: float, unit: str) -> float:
    got = _si(value, where)
    if set(got) != {key}:
        raise ScenarioError(f"{where}: expected {key} (or its _ft/_kt form), got {sorted(got)}")
    return _in_range(got[key], lo, hi, f"{where}.{key}", unit)


def _fault(value: Any, where: str) -> dict[str, Any]:
    value = _mapping(value, f"{where}.inject_fault")
    if value.get("kind") not in FAULT_KINDS:
        raise ScenarioError(f"{where}: inject_fault needs kind in {FAULT_KINDS}")
    unknown = set(value) - {"kind", "duration_s", "engine"}
    if unknown:
        raise ScenarioError(f"{where}: inject_fault has unknown key(s) {sorted(unknown)}")
    duration = _number(value.get("duration_s", 5.0), f"{where}.inject_fault.duration_s")
    if not 0 < duration <= MAX_FAULT_S:
        raise ScenarioError(f"{where}: inject_fault duration_s = {duration:g} s is outside "
                            f"(0, {MAX_FAULT_S:g}] s")
    engine = _engine(value.get("engine", "right"), f"{where}.inject_fault.engine")
    return {"kind": value["kind"], "duration_s": duration, "engine": engine}


def _event(raw: Any, i: int) -> Event:
    where = f"events[{i}]"
    if not isinstance(raw, dict) or "t_s" not in raw:
        raise ScenarioError(f"{where}: each event needs t_s and one kind")
    kinds = [k for k in raw if k != "t_s"]
    if len(kinds) != 1 or kinds[0] not in EVENT_KINDS:
        raise ScenarioError(f"{where}: exactly one of {EVENT_KINDS}, got {kinds}")
    kind = kinds[0]
    t = _in_range(_number(raw["t_s"], f"{where}.t_s"), 0.0, MAX_SCENARIO_S, f"{where}.t_s",
                  " s")
    value = raw[kind]
    if kind in ("fail_engine", "restore_engine"):
        value = _engine(value, f"{where}.{kind}")
    elif kind == "set_objective":
        if value not in ("range", "endurance"):
            raise ScenarioError(f"{where}: set_objective must be range or endurance")
    elif kind == "turn":
        value = _turn(value, where)
    elif kind == "divert":
        value = _divert(value, where)
    elif kind == "set_speed":
        value = _single(value, f"{where}.set_speed", "tas_mps", *TAS_RANGE_MPS, " m/s")
    elif kind == "set_altitude":
        value = _single(value, f"{where}.set_altitude", "altitude_m",
                        *INITIAL_RANGES["altitude_m"], " m")
    elif kind == "inject_fault":
        value = _fault(value, where)
    elif kind in ("follow_advisor", "end"):
        value = _flag(value, f"{where}.{kind}")
    return Event(t, kind, value)


def _initial(raw: Any) -> InitialConditions:
    init = _si(raw, "initial")
    unknown = set(init) - set(INITIAL_RANGES)
    if unknown:
        raise ScenarioError(f"initial: unknown key(s) {sorted(unknown)}")
    for key, (lo, hi) in INITIAL_RANGES.items():
        if key in init:
            _in_range(init[key], lo, hi, f"initial.{key}")
    gross = init.get("gross_mass_kg", InitialConditions.gross_mass_kg)
    fuel = init.get("fuel_mass_kg", InitialConditions.fuel_mass_kg)
    if fuel >= gross:
        raise ScenarioError(f"initial: fuel_mass_kg {fuel:g} must be below gross_mass_kg "
                            f"{gross:g}")
    return InitialConditions(**init)


def parse_scenario(data: Any, source: str = "<scenario>") -> Scenario:
    """Check a scenario's shape, types and ranges (one line naming the key and the value on
    any error) and build it."""
    if not isinstance(data, dict):
        raise ScenarioError(f"{source}: top level must be a mapping")
    try:
        ic = _initial(data.get("initial", {}))
        raw_events = data.get("events", [])
        if not isinstance(raw_events, list):
            raise ScenarioError(f"events: expected a list, got {type(raw_events).__name__}")
        events = tuple(sorted((_event(e, i) for i, e in enumerate(raw_events)),
                              key=lambda e: e.t_s))
    except ScenarioError as exc:
        raise ScenarioError(f"{source}: {exc}") from None
    if not any(e.kind == "end" and e.value for e in events):
        raise ScenarioError(f"{source}: a scenario needs an 'end: true' event")
    return Scenario(str(data.get("name", Path(source).stem)), ic, events)


def load_scenario(path: str | Path) -> Scenario:
    p = Path(path)
    if not p.is_file():
        raise ScenarioError(f"{path}: not a regular file")
    try:
        data = yaml.safe_load(p.read_text())
    except (OSError, UnicodeDecodeError, yaml.YAMLError, RecursionError) as exc:
        raise ScenarioError(f"{path}: cannot read it as YAML: {type(exc).__name__}") from None
    return parse_scenario(data, str(path))


@dataclass
class ScenarioClock:
    """Hands out the events that are due, each once, in time order."""

    scenario: Scenario
    _next: int = 0

    def due(self, t_s: float) -> list[Event]:
        events = self.scenario.events
        out = []
        while self._next < len(events) and events[self._next].t_s <= t_s:
            out.append(events[self._next])
            self._next += 1
        return out
