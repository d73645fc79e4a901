"""A mission bag, decoded into :class:`oei_advisor.report.mission_report.MissionData` (the
report itself imports no ROS)."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

from oei_advisor_msgs.msg import (
    AirData,
    ControlSurfaces,
    Diversion,
    EngineState,
    SpeedAdvisory,
    TrimAdvisory,
    TurnAdvisory,
)
from sensor_msgs.msg import NavSatFix
from std_msgs.msg import Header

from oei_advisor.advisor.advisor import Advisor
from oei_advisor.advisor.config import AdvisorConfig
from oei_advisor.report.mission_report import MissionData, MissionSummary, analyse_mission
from oei_advisor.ros.bag_messages import topic_series
from oei_advisor.ros.conversions import (
    advisories_to_msgs,
    air_data_from_msg,
    engine_state_from_msg,
)
from oei_advisor.timebase import stamp_to_s

TOPICS = {"/air_data": AirData, "/engine_state": EngineState,
          "/sim/control_surfaces": ControlSurfaces, "/advisor/speed": SpeedAdvisory,
          "/advisor/trim": TrimAdvisory, "/advisor/turn": TurnAdvisory,
          "/sim/scenario_origin": Header, "/advisor/diversion": Diversion,
          "/position": NavSatFix, "/sim/diversion_start": Header}


def load_mission(bag_path: str | Path, topics: dict[str, str] | None = None,
                 advise_offline: bool = True, damage: list[str] | None = None) -> MissionData:
    """The mission's topics, streamed from the bag by topic and decoded with the bag's own
    definitions. ``topics`` renames them ({our name: the bag's}, e.g. a namespaced
    recording). A bag with the inputs but no advisories (recorded by anyone) gets them
    computed offline by the same core, at 1 Hz of its input time. ``damage`` collects what
    was found damaged while reading."""
    names = {t: (topics or {}).get(t, t) for t in TOPICS}
    s = topic_series(bag_path, {names[t]: cls for t, cls in TOPICS.items()}, damage)
    get = lambda t: s[names[t]]  # noqa: E731
    speed, trim, turn = get("/advisor/speed"), get("/advisor/trim"), get("/advisor/turn")
    if advise_offline and not speed and get("/air_data") and get("/engine_state"):
        speed, trim, turn = offline_advisories(get("/air_data"), get("/engine_state"))
    return MissionData(get("/air_data"), get("/engine_state"), get("/sim/control_surfaces"),
                       speed, trim, turn, get("/sim/scenario_origin"),
                       get("/advisor/diversion"), get("/position"), get("/sim/diversion_start"))


def offline_advisories(air: list, eng: list, period_s: float = 1.0,
                       config: AdvisorConfig | None = None) -> tuple[list, list, list]:
    """Advisories for a bag that has none: its inputs through the core in stamp order, one
    advisory per ``period_s`` of input time (the node's default rate)."""
    advisor = Advisor(config or AdvisorConfig())
    events = sorted([(stamp_to_s(m.header.stamp), 0, m) for m in air] +
                    [(stamp_to_s(m.header.stamp), 1, m) for m in eng], key=lambda e: e[:2])
    speed, trim, turn = [], [], []
    next_s = -math.inf
    for t, kind, m in events:
        if kind == 0:
            advisor.update_air_data(air_data_from_msg(m))
        else:
            advisor.update_engine_state(engine_state_from_msg(m))
        if t >= next_s and advisor.has_inputs:
            result = advisor.compute(t)
            s_msg, t_msg, u_msg = advisories_to_msgs(result)[:3]
            speed.append(s_msg)
            trim.append(t_msg)
            turn.append(u_msg)
            next_s = t + period_s
    return speed, trim, turn


def analyse(bag_path: str | Path, topics: dict[str, str] | None = None,
            **kwargs: Any) -> MissionSummary:
    """Read a mission bag back and analyse it (see ``analyse_mission``)."""
    return analyse_mission(load_mission(bag_path, topics), bag_path, **kwargs)
