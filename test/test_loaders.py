"""Issue 12: scenario and aircraft files are checked for type and physical range, and every
error is one line naming the key and the bad value (no traceback, nothing accepted silently)."""

from __future__ import annotations

import copy
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from oei_advisor.aircraft.loader import AircraftDataError, load_aircraft
from oei_advisor.sim.scenario import ScenarioError, load_scenario, parse_scenario

ROOT = Path(__file__).resolve().parents[1]
GOOD_INITIAL = {"altitude_ft": 10000, "mach": 0.45, "heading_deg": 90,
                "gross_mass_kg": 60000, "fuel_mass_kg": 10000}


def scenario(initial=None, events=None) -> dict:
    return {"name": "t", "initial": GOOD_INITIAL if initial is None else initial,
            "events": [{"t_s": 10, "end": True}] if events is None else events}


@pytest.mark.parametrize("data,words", [
    (scenario(initial=[1, 2]), "initial: expected a mapping"),              # AttributeError
    (scenario(events=5), "events: expected a list"),                         # TypeError
    (scenario(events=[{"t_s": [1], "end": True}]), "events[0].t_s: expected a number"),
    (scenario(initial={**GOOD_INITIAL, "altitude_ft": -50000}), "initial.altitude_m"),
    (scenario(initial={**GOOD_INITIAL, "mach": -0.4}), "initial.mach"),
    (scenario(initial={**GOOD_INITIAL, "altitude_ft": float("nan")}), "finite"),
    (scenario(initial={**GOOD_INITIAL, "fuel_mass_kg": 70000}), "initial.fuel_mass_kg"),
    (scenario(events=[{"t_s": 5, "turn": {"heading_change_deg": float("inf"),
                                          "bank_deg": 20}},
                      {"t_s": 10, "end": True}]), "finite"),
    (scenario(events=[{"t_s": 5, "inject_fault": {"kind": "nan_mach", "duration_s": -3}},
                      {"t_s": 10, "end": True}]), "duration_s"),
    (scenario(events=[{"t_s": 5, "fail_engine": True}, {"t_s": 10, "end": True}]),
     "engine must be left, right"),
    (scenario(events=[{"t_s": 1e12, "end": True}]), "events[0].t_s"),       # ran forever
    (scenario(events=[{"t_s": 5, "set_speed": {"tas_kt": 5000}}, {"t_s": 10, "end": True}]),
     "tas_mps"),
    (scenario(events=[{"t_s": 5, "follow_advisor": "yes"}, {"t_s": 10, "end": True}]),
     "expected true or false"),
    (scenario(events=[{"t_s": 10, "end": False}]), "end: true"),
])
def test_bad_scenarios_give_one_line(data: dict, words: str) -> None:
    with pytest.raises(ScenarioError) as err:
        parse_scenario(data, "s.yaml")
    text = str(err.value)
    assert words in text and "\n" not in text, text


def test_bundled_scenarios_load() -> None:
    for path in sorted((ROOT / "scenarios").glob("*.yaml")):
        assert load_scenario(path).events, path


def test_scenario_that_is_not_a_file(tmp_path: Path) -> None:
    with pytest.raises(ScenarioError, match="not a regular file"):
        load_scenario(tmp_path)


def _aircraft_yaml(tmp_path: Path, change) -> Path:
    raw = yaml.safe_load((ROOT / "oei_advisor" / "aircraft" / "b737_300.yaml").read_text())
    raw = copy.deepcopy(raw)
    change(raw)
    path = tmp_path / "ac.yaml"
    path.write_text(yaml.safe_dump(raw))
    return path


@pytest.mark.parametrize("make,words", [
    (lambda p: p / "missing.yaml", "no such file"),
    (lambda p: p, "not a regular file"),
    (lambda p: Path("/dev/zero"), "not a regular file"),
    (lambda p: _aircraft_yaml(p, lambda r: r.__setitem__("variants", [1, 2])), "variants"),
    (lambda p: _aircraft_yaml(p, lambda r: r.__setitem__("geometry", [1])),
     "geometry: expected a mapping"),
    (lambda p: (p / "deep.yaml", (p / "deep.yaml").write_text("[" * 5000 + "]" * 5000))[0],
     "not valid YAML"),
    (lambda p: _aircraft_yaml(p, lambda r: r["mass"].__setitem__("operating_empty_kg", 1e9)),
     "mass.operating_empty_kg"),
    (lambda p: _aircraft_yaml(p, lambda r: r["speed_limits"].__setitem__("mmo", "fast")),
     "speed_limits.mmo: expected a number"),
    (lambda p: _aircraft_yaml(p, lambda r: r["propulsion"].__setitem__("engine_sides",
                                                                        ["left"])),
     "engine_sides"),
])
def test_bad_aircraft_files_give_one_line(tmp_path: Path, make, words: str) -> None:
    path = make(tmp_path)
    with pytest.raises(AircraftDataError) as err:
        load_aircraft(path)
    text = str(err.value)
    assert words in text and "\n" not in text, text


def test_cli_reports_a_bad_aircraft_file_in_one_line(tmp_path: Path) -> None:
    exe = Path(sys.executable).parent / "oei-perf"
    proc = subprocess.run([str(exe), "--aircraft", "/dev/zero", "point", "--alt-ft", "10000",
                           "--mass-kg", "60000"], capture_output=True, text=True, timeout=60)
    assert proc.returncode == 2
    assert len(proc.stderr.strip().splitlines()) == 1 and "Traceback" not in proc.stderr
