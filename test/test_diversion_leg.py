"""Issue 27, the demo's last item: after a divert the sim flies to the advisor's best alternate
and the summary holds the plan to what the sim then burns, within 3 %.

The pure parts (the steering, the scenario event, the leg's verdict) on data built here from
first principles; then the whole chain over DDS: the bridge, the advisor and the recorder fly
scenarios/divert_short.yaml and the bag's summary says AGREE."""

from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path
from types import SimpleNamespace as Msg

import pytest
from pyproj import Geod

from oei_advisor.report.diversion_leg import LEG_TOLERANCE, diversion_leg
from oei_advisor.sim.diversion_steering import DiversionSteering, PlannedOption
from oei_advisor.sim.scenario import ScenarioError, parse_scenario

ROOT = Path(__file__).resolve().parents[1]
EPOCH = 1_800_000_000.0
WGS84 = Geod(ellps="WGS84")          # the reference geodesic (pyproj, Karney)


def _stamp(t: float) -> Msg:
    sec = int(EPOCH + t)
    return Msg(sec=sec, nanosec=round((EPOCH + t - sec) * 1e9))


def _option(icao: str, course_deg: float, verdict: int = 0) -> PlannedOption:
    return PlannedOption(icao, math.radians(course_deg), verdict)


# -- the steering -----------------------------------------------------------------------------
BANK = math.radians(20.0)


def test_the_divert_takes_the_best_reachable_alternate_and_then_keeps_to_it():
    s = DiversionSteering()
    # ranked by time: the first is NOT REACHABLE (an alternate's own minimum fuel), skip it
    s.on_plan(True, "", [_option("YSSY", 270.0, verdict=2), _option("YWLM", 297.0),
                         _option("YSCB", 248.0)])
    assert s.request(BANK) == "YWLM" and math.degrees(s.course_rad) == pytest.approx(297.0)
    assert s.active and not s.waiting and s.bank_rad == BANK
    # later plans: another alternate ranked first, the chosen one's course moves a little
    assert not s.on_plan(True, "", [_option("YSCB", 249.0), _option("YWLM", 296.5)])
    assert s.icao == "YWLM" and math.degrees(s.course_rad) == pytest.approx(296.5)
    # a plan without it (or INVALID) keeps the last course rather than steering nowhere
    s.on_plan(True, "", [_option("YSCB", 250.0)])
    s.on_plan(False, "position jumped", [])
    assert math.degrees(s.course_rad) == pytest.approx(296.5)
    assert s.request(BANK) == "YWLM"                 # a second divert event changes nothing


def test_a_divert_waits_for_a_usable_plan_and_says_why():
    """At 10x sim time on a loaded machine the plan at the event can be INVALID for a moment
    (the position 1.08 s old against a 1 s timeout, in a CI run): the divert waits and the
    first usable plan begins it."""
    s = DiversionSteering()
    assert s.request(BANK) == "" and "no diversion plan" in s.why_not() and s.waiting
    assert not s.on_plan(False, "position is stale", [])
    assert "INVALID: position is stale" in s.why_not() and s.waiting
    assert not s.on_plan(True, "", [_option("YSSY", 270.0, verdict=2)])
    assert "reachable" in s.why_not() and s.waiting and not s.active
    assert s.on_plan(True, "", [_option("YSSY", 270.0)])          # begins it
    assert s.icao == "YSSY" and s.active and not s.waiting
    assert not s.on_plan(True, "", [_option("YSSY", 270.5)])      # once
    # no divert asked: a plan begins nothing
    idle = DiversionSteering()
    assert not idle.on_plan(True, "", [_option("YSSY", 270.0)]) and not idle.active


@pytest.mark.parametrize("value, message", [
    ({"bank_deg": 0}, "(0, 35]"), ({"bank_deg": 40}, "(0, 35]"), (True, "mapping"),
    ({"bank_deg": float("nan")}, "finite"), ({"bank_deg": 1e300}, "(0, 35]"),
    ({"bank_deg": -20}, "(0, 35]"), ({"bank_deg": "20"}, "number"),
    ({"bank_deg": 20, "icao": "YSSY"}, "divert.icao"), ({"heading_deg": 9}, "bank_deg"),
    ({}, "bank_deg")])
def test_a_divert_event_needs_a_bank_within_35_degrees(value, message):
    data = {"events": [{"t_s": 10, "divert": value}, {"t_s": 20, "end": True}]}
    with pytest.raises(ScenarioError, match=message.replace("(", r"\(").replace("]", r"\]")):
        parse_scenario(data)
    ok = parse_scenario({"events": [{"t_s": 10, "divert": {"bank_deg": 20}},
                                    {"t_s": 20, "end": True}]})
    assert ok.events[0].value == {"bank_rad": pytest.approx(math.radians(20))}


# -- the leg's verdict ------------------------------------------------------------------------
TAS, FLOW, HEADWIND = 154.0, 0.80, 10.0        # m/s, kg/s, m/s: the plan's cruise figures


def _flight(burn_scale: float = 1.0, speed_scale: float = 1.0, course_deg: float = 272.0):
    """A straight leg at 10,000 ft flown for 300 s after a divert at 20 s: the GNSS fixes along
    the geodesic (pyproj) at the ground speed the plan expects (x speed_scale), the fuel falling
    at the plan's flow (x burn_scale). What the plan expects of it is worked here by hand:
    ground = (TAS - headwind) x time, fuel = flow x time."""
    gs = (TAS - HEADWIND) * speed_scale
    air, eng, pos, div = [], [], [], []
    for i in range(0, 3201):                    # 10 Hz over 320 s
        t = 0.1 * i
        header = Msg(stamp=_stamp(t))
        air.append(Msg(header=header, roll_rad=0.0, true_airspeed_mps=gs + HEADWIND,
                      pressure_altitude_m=3048.0))
        eng.append(Msg(header=header, fuel_mass_kg=9000.0 - FLOW * burn_scale * t))
        if i % 2 == 0 and t >= 20.0:
            lon, lat, _ = WGS84.fwd(152.0, -33.9, course_deg, gs * (t - 20.0))
            pos.append(Msg(header=header, latitude=lat, longitude=lon))
        if i % 10 == 0:
            option = Msg(icao="YSSY", initial_course_rad=math.radians(272.0),
                        cruise_tas_mps=TAS, headwind_mps=HEADWIND, cruise_fuel_flow_kgps=FLOW)
            div.append(Msg(header=header, status=Msg(validity=0), options=[option]))
    start = [Msg(stamp=_stamp(20.0), frame_id="YSSY")]
    return air, eng, pos, div, start


def test_the_leg_agrees_when_the_flight_burns_and_flies_as_planned():
    leg = diversion_leg(*_flight(), t0_s=EPOCH)
    assert leg is not None and leg.compared, leg.why_not
    assert leg.icao == "YSSY" and leg.divert_s == pytest.approx(20.0, abs=1e-6)
    # the steady part starts at the divert (no turn): the fixes from there to the end
    assert leg.flown_time_s == pytest.approx(300.0, abs=0.3)
    assert leg.ground_m == pytest.approx((TAS - HEADWIND) * leg.flown_time_s, rel=1e-6)
    assert leg.planned_fuel_kg == pytest.approx(FLOW * leg.flown_time_s, rel=1e-6)
    assert leg.flown_fuel_kg == pytest.approx(FLOW * leg.flown_time_s, rel=1e-6)
    assert math.degrees(leg.flown_course_rad) == pytest.approx(272.0, abs=0.1)
    assert leg.agree and "AGREE" in leg.verdict() and "DISAGREE" not in leg.verdict()


@pytest.mark.parametrize("fault", [{"burn_scale": 1.05}, {"burn_scale": 0.95},
                                   {"speed_scale": 0.95}, {"speed_scale": 1.05}])
def test_the_leg_disagrees_on_a_planted_fault_beyond_3_percent(fault):
    """5 % more or less fuel than planned, or 5 % slower or faster over the ground: red."""
    leg = diversion_leg(*_flight(**fault), t0_s=EPOCH)
    assert leg is not None and leg.compared
    assert not leg.agree and "DISAGREE" in leg.verdict()
    inside = diversion_leg(*_flight(**{k: 1 + (v - 1) * 0.4 for k, v in fault.items()}),
                           t0_s=EPOCH)
    assert inside.agree, inside.verdict()          # 2 % is inside the 3 % band
    assert LEG_TOLERANCE == 0.03


def test_a_leg_that_never_settles_or_has_no_plan_is_not_compared_and_says_why():
    air, eng, pos, div, start = _flight()
    for i, a in enumerate(air):                        # still accelerating at the end
        a.true_airspeed_mps += 0.02 * i
    leg = diversion_leg(air, eng, pos, div, start, t0_s=EPOCH)
    assert not leg.compared and "never settled" in leg.why_not and "not compared" in \
        leg.verdict()
    air, eng, pos, div, start = _flight()
    leg = diversion_leg(air, eng, pos, [], start, t0_s=EPOCH)
    assert not leg.compared and "no plan" in leg.why_not
    assert diversion_leg(air, eng, pos, div, [], t0_s=EPOCH) is None     # no divert


# -- the chain over DDS -----------------------------------------------------------------------
@pytest.fixture(scope="module")
def divert_bag(tmp_path_factory: pytest.TempPathFactory) -> Path:
    bag = tmp_path_factory.mktemp("divert") / "bag"
    proc = subprocess.run(
        [str(Path(sys.executable).parent / "oei-mission"), str(ROOT / "scenarios" /
         "divert_short.yaml"), "-o", str(bag), "--rtf", "10",
         "--param", "alternates:=[YSSY, YSNW, YWLM, YSCB]"],
        capture_output=True, text=True, timeout=240)
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    return bag


@pytest.mark.dds
def test_the_sim_flies_the_divert_and_the_plan_holds_on_the_leg(divert_bag: Path):
    from oei_advisor.report.mission_report import summary_rows
    from oei_advisor.ros.mission_loader import analyse

    s = analyse(divert_bag)
    leg = s.diversion_leg
    assert leg is not None and leg.compared, leg and leg.why_not
    # 100 km east of Sydney the nearest alternate is Sydney: 54 nm, against 72 nm to YWLM,
    # 105 to YSNW and 172 to YSCB (airportsdata's positions, pyproj's WGS-84 geodesic)
    assert leg.icao == "YSSY"
    # at the event (20 s), or with the first usable plan after it (a plan made INVALID for a
    # moment by a loaded machine at 10x: the divert waits; the plans come at 1 Hz)
    assert 20.0 - 0.05 <= leg.divert_s <= 40.0, leg.divert_s
    # the aircraft flew toward it: the track within 2° of the plan's course, a leg of 60 s+
    course_error = math.degrees(abs((leg.flown_course_rad - leg.planned_course_rad + math.pi)
                                    % (2 * math.pi) - math.pi))
    assert course_error < 2.0, course_error
    assert leg.flown_time_s >= 60.0
    assert abs(leg.fuel_error()) <= 0.03 and abs(leg.time_error()) <= 0.03, leg.verdict()
    rows = dict(summary_rows(s))
    assert rows["diversion leg to YSSY"].endswith("AGREE (within 3 %)")
    # the divert's turn is the leg's, not the turn advice's: no turn verdict from it
    assert s.turns == [] and s.turn_verdict == ""


def test_the_demo_panel_names_the_alternate_it_diverts_to():
    """The live panel: the ranked list, then the alternate the flight diverts to with the
    plan's distance, time and course for it (figures planted here, read back in the text)."""
    from rich.console import Console

    from oei_advisor.cli.demo import panel

    option = Msg(icao="YWLM", time_s=26.0 * 60, verdict=0, distance_m=131 * 1852.0,
                 initial_course_rad=math.radians(297.0))
    other = Msg(icao="YSSY", time_s=30.0 * 60, verdict=0, distance_m=148 * 1852.0,
                initial_course_rad=math.radians(266.0))
    latest = {"advisor/diversion": Msg(options=[option, other], status=Msg(reason="")),
              "sim/diversion_start": Msg(frame_id="YWLM", stamp=_stamp(1600.0))}
    console = Console(width=160, record=True, color_system=None)
    console.print(panel(latest, [], 2100.0))
    text = console.export_text()
    assert "YWLM 26 min REACHABLE  YSSY 30 min REACHABLE" in text
    row = next(line for line in text.splitlines() if "diverting to" in line)
    assert "YWLM (131 nm, 26 min, course 297°)" in row
    latest.pop("sim/diversion_start")
    console = Console(width=160, record=True, color_system=None)
    console.print(panel(latest, [], 2100.0))
    assert "diverting to" not in console.export_text()
