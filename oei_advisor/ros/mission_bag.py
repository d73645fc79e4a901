"""A mission bag, decoded into :class:`oei_advisor.report.mission_report.MissionData` (the
report itself imports no ROS)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from oei_advisor_msgs.msg import (
    AirData,
    ControlSurfaces,
    EngineState,
    SpeedAdvisory,
    TrimAdvisory,
    TurnAdvisory,
)
from std_msgs.msg import Header

from oei_advisor.report.mission_report import MissionData, MissionSummary, analyse_mission
from oei_advisor.ros.bag_messages import topic_series

TOPICS = {"/air_data": AirData, "/engine_state": EngineState,
          "/sim/control_surfaces": ControlSurfaces, "/advisor/speed": SpeedAdvisory,
          "/advisor/trim": TrimAdvisory, "/advisor/turn": TurnAdvisory,
          "/sim/scenario_origin": Header}


def load_mission(bag_path: str | Path) -> MissionData:
    """The mission's topics, streamed from the bag by topic and decoded."""
    s = topic_series(bag_path, TOPICS)
    return MissionData(s["/air_data"], s["/engine_state"], s["/sim/control_surfaces"],
                       s["/advisor/speed"], s["/advisor/trim"], s["/advisor/turn"],
                       s["/sim/scenario_origin"])


def analyse(bag_path: str | Path, **kwargs: Any) -> MissionSummary:
    """Read a mission bag back and analyse it (see ``analyse_mission``)."""
    return analyse_mission(load_mission(bag_path), bag_path, **kwargs)
