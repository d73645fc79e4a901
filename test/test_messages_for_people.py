"""Messages for people: one unit system per line of text (the aviation one: kt, ft, ft/min;
the messages' fields stay SI), no reason said twice, and JSBSim's banner and trim chatter out
of the tools' output unless --verbose. (A service answer in words, not Python's exception
text: test_mission_services.py, the objective 7 case.)"""

from __future__ import annotations

import os
import re
import subprocess
import sys
from dataclasses import replace

from advisor_inputs import air, engines

from oei_advisor.advisor import Advisor
from oei_advisor.advisor.inputs import WindInput
from oei_advisor.enums import Objective

SI_IN_TEXT = re.compile(r"\d m/s\b|\d m\b|m/s\)")


def _reasons() -> list[str]:
    """Reasons the core gives across conditions that need saying: a drift-down, a present
    speed above Vmax, below stall, a wind beyond any wind, both engines out, an airspeed below
    half the stall speed, a turn at the present speed."""
    out = []
    cases = [dict(alt_ft=25_000, mach=0.55), dict(mach=0.62), dict(mach=0.20),
             dict(mach=0.05)]
    for kw in cases:
        a = Advisor()
        a.update_air_data(air(100.0, heading_rad=1.0, **kw))
        a.update_engine_state(engines(100.0, mass=62_000.0))
        a.update_wind(WindInput(100.0, 200.0, 0.0))
        r = a.compute(100.1)
        out += [r.speed.status.reason, r.turn.status.reason]
    a = Advisor()
    a.update_air_data(air(100.0))
    a.update_engine_state(engines(100.0, "both"))
    out.append(a.compute(100.1).speed.status.reason)
    out.append(Advisor().evaluate(air(1.0, 10_000, 0.45), engines(1.0), Objective.RANGE,
                                  headwind=500.0).speed.status.reason)
    return [r for r in out if r]


def test_reasons_speak_knots_and_feet() -> None:
    reasons = _reasons()
    joined = "\n".join(reasons)
    # the cases above do say speeds and altitudes (the test would pass on silence otherwise)
    assert " kt" in joined and " ft" in joined, joined
    si = [r for r in reasons if SI_IN_TEXT.search(r)]
    assert not si, si


def test_a_breach_two_rules_find_is_said_once() -> None:
    """The engine count breaks the value rules (E2) and the engines' assessment: the reason
    said 'engine_state lists 1 engines, the aircraft has 2' twice."""
    a = Advisor()
    e = engines(100.0)
    a.update_air_data(air(100.0))
    a.update_engine_state(replace(e, engines=e.engines[:1]))
    reason = a.compute(100.1).speed.status.reason
    assert reason.count("lists 1 engine, the aircraft has 2") == 1, reason


def _load_jsbsim(verbose: bool) -> subprocess.CompletedProcess:
    env = dict(os.environ, OEI_JSBSIM_VERBOSE="1" if verbose else "0")
    return subprocess.run([sys.executable, "-c", "from oei_advisor.sim.jsbsim_model import "
                           "Jsbsim737; Jsbsim737(); print('loaded')"],
                          capture_output=True, text=True, timeout=120, env=env)


def test_jsbsim_chatter_only_with_verbose() -> None:
    quiet, loud = _load_jsbsim(False), _load_jsbsim(True)
    assert quiet.returncode == 0 and loud.returncode == 0, quiet.stderr + loud.stderr
    assert quiet.stdout.strip() == "loaded" and "JSBSim" not in quiet.stdout + quiet.stderr
    assert "JSBSim Flight Dynamics Model" in loud.stderr         # its banner, on stderr
    assert loud.stdout.strip() == "loaded"
