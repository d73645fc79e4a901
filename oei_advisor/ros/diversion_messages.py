"""The diversion advisor at the ROS edge: NavSatFix in, the plan's records as
``DiversionOption`` / ``Diversion`` messages out, ``PlanDiversion`` requests as the planner's
inputs."""

from __future__ import annotations

import math
from typing import Any

from oei_advisor_msgs.msg import AdvisoryStatus, Diversion
from oei_advisor_msgs.msg import DiversionOption as DiversionOptionMsg

from oei_advisor.diversion.planner import DiversionOption
from oei_advisor.diversion.position import PositionInput
from oei_advisor.ros.conversions import s_to_stamp
from oei_advisor.timebase import stamp_to_s


def position_from_msg(msg: Any) -> PositionInput:
    """sensor_msgs/NavSatFix as the planner's position."""
    return PositionInput(stamp_to_s(msg.header.stamp), float(msg.latitude),
                         float(msg.longitude), float(msg.altitude), int(msg.status.status))


def position_to_msg(p: PositionInput, frame_id: str = "gps") -> Any:
    from sensor_msgs.msg import NavSatFix, NavSatStatus

    msg = NavSatFix()
    msg.header.stamp = s_to_stamp(p.stamp_s)
    msg.header.frame_id = frame_id
    msg.status.status = p.status
    msg.status.service = NavSatStatus.SERVICE_GPS
    msg.latitude, msg.longitude = p.latitude_deg, p.longitude_deg
    msg.altitude = p.altitude_m if math.isfinite(p.altitude_m) else float("nan")
    msg.position_covariance_type = NavSatFix.COVARIANCE_TYPE_UNKNOWN
    return msg


def option_to_msg(o: DiversionOption) -> DiversionOptionMsg:
    return DiversionOptionMsg(
        icao=o.icao, latitude_deg=o.latitude_deg, longitude_deg=o.longitude_deg,
        elevation_m=o.elevation_m, distance_m=o.distance_m,
        initial_course_rad=o.initial_course_rad, time_s=o.time_s,
        fuel_at_arrival_kg=o.fuel_at_arrival_kg, reserve_margin_kg=o.reserve_margin_kg,
        headwind_mps=o.headwind_mps, cruise_pressure_altitude_m=o.cruise_pressure_altitude_m,
        cruise_tas_mps=o.cruise_tas_mps, cruise_fuel_flow_kgps=o.cruise_fuel_flow_kgps,
        verdict=o.verdict, reason=o.reason)


def diversion_msg(stamp_s: float, validity: int, reason: str, latitude_deg: float,
                  longitude_deg: float, fuel_mass_kg: float, reserve_fuel_kg: float,
                  still_air_range_m: float, options: list[DiversionOption],
                  frame_id: str = "base_link") -> Diversion:
    msg = Diversion()
    msg.header.stamp = s_to_stamp(stamp_s if math.isfinite(stamp_s) and stamp_s >= 0 else 0.0)
    msg.header.frame_id = frame_id
    msg.status = AdvisoryStatus(validity=validity, reason=reason)
    msg.latitude_deg, msg.longitude_deg = latitude_deg, longitude_deg
    msg.fuel_mass_kg, msg.reserve_fuel_kg = fuel_mass_kg, reserve_fuel_kg
    msg.still_air_range_m = still_air_range_m
    msg.options = [option_to_msg(o) for o in options]
    return msg
