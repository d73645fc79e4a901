"""The diversion leg of a mission: the plan against what the aircraft then burned flying it.

The sim bridge's ``divert`` event turns onto the course to the advisor's best alternate and
records when and where to (``sim/diversion_start``: a header stamped at the event, the ICAO
code in frame_id). After the roll-out, once speed and height are steady, the plan in force
then is held to the flight that follows: its cruise speed against the headwind gives the
time it expects for the ground actually covered (the geodesic length of the GNSS track), and
its cruise fuel flow the fuel for that time; the flight gives the time it took and the fuel it
burned. Both within 3 % (issue 27) is AGREE. What this shows and what not: the plan's fuel
flow is the model's times the perf factor, which the advisor learns from this same flight, so
the fuel agreement is a consistency check of the plan's arithmetic (speeds, wind, geodesy,
units) on the flown leg, not an independent check of the model's fuel flow.

No ROS: anything with the messages' fields will do."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from oei_advisor.diversion.geodesy import distance_and_course, track_length_m
from oei_advisor.enums import Validity
from oei_advisor.report.steady_flight import TURN_BANK_RAD, settled_from
from oei_advisor.timebase import stamp_to_s
from oei_advisor.units import NM_TO_M

LEG_TOLERANCE = 0.03            # issue 27: planned and flown fuel within 3 %
INVALID = Validity.INVALID.value


@dataclass
class DiversionLeg:
    icao: str
    divert_s: float                          # when the divert began (the summary's clock)
    start_s: float = math.nan                # the compared part: steady, after the roll-out
    end_s: float = math.nan
    why_not: str = ""                        # why nothing was compared
    ground_m: float = math.nan               # the GNSS track's geodesic length
    flown_course_rad: float = math.nan       # first fix to last
    planned_course_rad: float = math.nan     # the plan's initial course at the start
    planned_time_s: float = math.nan
    flown_time_s: float = math.nan
    planned_fuel_kg: float = math.nan
    flown_fuel_kg: float = math.nan

    @property
    def compared(self) -> bool:
        return not self.why_not

    def fuel_error(self) -> float:
        return self.planned_fuel_kg / self.flown_fuel_kg - 1.0

    def time_error(self) -> float:
        return self.planned_time_s / self.flown_time_s - 1.0

    @property
    def agree(self) -> bool:
        return self.compared and abs(self.fuel_error()) <= LEG_TOLERANCE and \
            abs(self.time_error()) <= LEG_TOLERANCE

    def verdict(self) -> str:
        if not self.compared:
            return f"diverting to {self.icao} at {self.divert_s:.0f} s; not compared: " \
                   f"{self.why_not}"
        return (f"{self.ground_m / NM_TO_M:.1f} nm toward {self.icao} from {self.start_s:.0f} s "
                f"to {self.end_s:.0f} s (track {math.degrees(self.flown_course_rad):.0f}°, "
                f"planned {math.degrees(self.planned_course_rad):.0f}°): planned / flown fuel "
                f"{self.planned_fuel_kg:.0f} / {self.flown_fuel_kg:.0f} kg "
                f"({100 * self.fuel_error():+.1f} %), time {self.planned_time_s:.0f} / "
                f"{self.flown_time_s:.0f} s ({100 * self.time_error():+.1f} %): "
                f"{'AGREE' if self.agree else 'DISAGREE'} (within "
                f"{100 * LEG_TOLERANCE:.0f} %)")


def _plan_option(diversion: list[Any], icao: str, t0_s: float, at_s: float) -> Any:
    """The chosen alternate's option in the last usable plan stamped at or before ``at_s``."""
    for d in reversed(diversion):
        if stamp_to_s(d.header.stamp) - t0_s <= at_s and d.status.validity != INVALID:
            option = next((o for o in d.options if o.icao == icao), None)
            if option is not None:
                return option
    return None


def _steady_start(air: list[Any], t0_s: float, divert_s: float) -> tuple[float, float]:
    """(the roll-out after the divert, the start of the steady part after it: NaN if none)."""
    t = np.array([stamp_to_s(a.header.stamp) - t0_s for a in air])
    after = t >= divert_s
    banked = after & (np.abs([a.roll_rad for a in air]) > TURN_BANK_RAD)
    rolled_out = float(t[np.flatnonzero(banked)[-1]]) if banked.any() else divert_s
    leg = t > rolled_out
    tas = np.array([a.true_airspeed_mps for a in air])[leg]
    alt = np.array([a.pressure_altitude_m for a in air])[leg]
    return rolled_out, settled_from(t[leg], tas, alt)


def diversion_leg(air: list[Any], eng: list[Any], position: list[Any], diversion: list[Any],
                  diversion_start: list[Any], t0_s: float) -> DiversionLeg | None:
    """The leg flown after the divert (None: the flight did not divert). Times on the clock
    whose origin is the stamp ``t0_s``."""
    if not diversion_start:
        return None
    start = diversion_start[-1]
    leg = DiversionLeg(start.frame_id, stamp_to_s(start.stamp) - t0_s)
    rolled_out, steady = _steady_start(air, t0_s, leg.divert_s)
    if not math.isfinite(steady):
        leg.why_not = f"the speed never settled after the roll-out at {rolled_out:.0f} s"
        return leg
    fixes = [p for p in position if stamp_to_s(p.header.stamp) - t0_s >= steady and
             math.isfinite(p.latitude) and math.isfinite(p.longitude)]
    option = _plan_option(diversion, leg.icao, t0_s, steady)
    if len(fixes) < 2 or option is None or not math.isfinite(option.cruise_tas_mps):
        leg.why_not = "no plan for it when steady" if option is None or not \
            math.isfinite(option.cruise_tas_mps) else "fewer than two position fixes"
        return leg
    t_fix = [stamp_to_s(p.header.stamp) - t0_s for p in fixes]
    leg.start_s, leg.end_s = t_fix[0], t_fix[-1]
    leg.ground_m = track_length_m([p.latitude for p in fixes], [p.longitude for p in fixes])
    leg.flown_course_rad = distance_and_course(fixes[0].latitude, fixes[0].longitude,
                                               fixes[-1].latitude, fixes[-1].longitude)[1]
    leg.planned_course_rad = option.initial_course_rad
    leg.flown_time_s = leg.end_s - leg.start_s
    leg.planned_time_s = leg.ground_m / (option.cruise_tas_mps - option.headwind_mps)
    leg.planned_fuel_kg = option.cruise_fuel_flow_kgps * leg.planned_time_s
    t_eng = np.array([stamp_to_s(e.header.stamp) - t0_s for e in eng])
    fuel = np.array([e.fuel_mass_kg for e in eng])
    leg.flown_fuel_kg = float(np.interp(leg.start_s, t_eng, fuel) -
                              np.interp(leg.end_s, t_eng, fuel))
    if not leg.flown_fuel_kg > 0:
        leg.why_not = f"no fuel burned on the leg ({leg.flown_fuel_kg:.0f} kg)"
    return leg
