"""Scenario files: YAML timelines that fly the simulated aircraft.

    name: oei_loiter
    initial: {altitude_ft: 10000, mach: 0.45, heading_deg: 90,
              gross_mass_kg: 60000, fuel_mass_kg: 10000}
    events:
      - {t_s: 60, fail_engine: right}
      - {t_s: 120, set_objective: endurance}
      - {t_s: 200, turn: {heading_change_deg: -180, bank_deg: 20}}
      - {t_s: 900, end: true}

Keys carry their unit; ``_ft``, ``_deg`` and ``_kt`` are converted to SI on load (these files
are written by people). Event kinds: fail_engine, restore_engine (left | right | index),
set_objective (range | endurance), turn, set_speed (tas_mps or tas_kt), set_altitude (m or ft),
follow_advisor (bool), inject_fault ({kind: nan_mach | dropout | stale_air_data | inf_mass |
engine_contradiction, duration_s}), end.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from oei_advisor.sim.jsbsim_model import InitialConditions

FT_TO_M = 0.3048
KT_TO_MPS = 1852.0 / 3600.0
EVENT_KINDS = ("fail_engine", "restore_engine", "set_objective", "turn", "set_speed",
               "set_altitude", "follow_advisor", "inject_fault", "end")
# sensor faults the bridge can inject into what it publishes (the aircraft flies on)
FAULT_KINDS = ("nan_mach", "dropout", "stale_air_data", "inf_mass", "engine_contradiction")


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


def _si(raw: dict[str, Any], where: str) -> dict[str, float]:
    out: dict[str, float] = {}
    for key, value in raw.items():
        try:
            number = float(value)
        except (TypeError, ValueError):
            raise ScenarioError(f"{where}.{key}: expected a number, got {value!r}") from None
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
    if value in ("left", 0):
        return 0
    if value in ("right", 1):
        return 1
    raise ScenarioError(f"{where}: engine must be left, right, 0 or 1, not {value!r}")


def _event(raw: Any, i: int) -> Event:
    where = f"events[{i}]"
    if not isinstance(raw, dict) or "t_s" not in raw:
        raise ScenarioError(f"{where}: each event needs t_s and one kind")
    kinds = [k for k in raw if k != "t_s"]
    if len(kinds) != 1 or kinds[0] not in EVENT_KINDS:
        raise ScenarioError(f"{where}: exactly one of {EVENT_KINDS}, got {kinds}")
    kind = kinds[0]
    t = float(raw["t_s"])
    if not math.isfinite(t) or t < 0:
        raise ScenarioError(f"{where}: t_s must be a non-negative number")
    value = raw[kind]
    if kind in ("fail_engine", "restore_engine"):
        value = _engine(value, where)
    elif kind == "set_objective":
        if value not in ("range", "endurance"):
            raise ScenarioError(f"{where}: set_objective must be range or endurance")
    elif kind == "turn":
        value = _si(value if isinstance(value, dict) else {}, where)
        if set(value) != {"heading_change_rad", "bank_rad"}:
            raise ScenarioError(f"{where}: turn needs heading_change_deg and bank_deg")
        if not 0 < abs(value["bank_rad"]) <= math.radians(35):
            raise ScenarioError(f"{where}: turn bank must be within (0, 35] deg")
    elif kind == "set_speed":
        value = _si(value, where).get("tas_mps") if isinstance(value, dict) else None
        if value is None or value <= 0:
            raise ScenarioError(f"{where}: set_speed needs tas_mps or tas_kt > 0")
    elif kind == "set_altitude":
        value = _si(value, where).get("altitude_m") if isinstance(value, dict) else None
        if value is None:
            raise ScenarioError(f"{where}: set_altitude needs altitude_m or altitude_ft")
    elif kind == "inject_fault":
        if not isinstance(value, dict) or value.get("kind") not in FAULT_KINDS:
            raise ScenarioError(f"{where}: inject_fault needs kind in {FAULT_KINDS}")
        value = {"kind": value["kind"], "duration_s": float(value.get("duration_s", 5.0))}
    elif kind in ("follow_advisor", "end"):
        value = bool(value)
    return Event(t, kind, value)


def parse_scenario(data: Any, source: str = "<scenario>") -> Scenario:
    if not isinstance(data, dict):
        raise ScenarioError(f"{source}: top level must be a mapping")
    init = _si(data.get("initial", {}), "initial")
    allowed = {"altitude_m", "mach", "cas_mps", "heading_rad", "gross_mass_kg", "fuel_mass_kg"}
    unknown = set(init) - allowed
    if unknown:
        raise ScenarioError(f"{source}: unknown initial key(s) {sorted(unknown)}")
    ic = InitialConditions(**init)
    events = tuple(sorted((_event(e, i) for i, e in enumerate(data.get("events", []))),
                          key=lambda e: e.t_s))
    if not any(e.kind == "end" for e in events):
        raise ScenarioError(f"{source}: a scenario needs an 'end' event")
    return Scenario(str(data.get("name", Path(source).stem)), ic, events)


def load_scenario(path: str | Path) -> Scenario:
    try:
        data = yaml.safe_load(Path(path).read_text())
    except (OSError, yaml.YAMLError) as exc:
        raise ScenarioError(f"{path}: {exc}") from exc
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
