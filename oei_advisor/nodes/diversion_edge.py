"""The advisor node's diversion advisor: the ``position`` input (sensor_msgs/NavSatFix), the
alternates (parameters ``alternates`` and ``alternates_file``), and ``advisor/diversion``
published at 1 Hz and at once when the engine state changes. A thin adapter around
:mod:`oei_advisor.diversion`; no alternates configured: no topic (the service still plans for
the alternates a request names)."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from oei_advisor_msgs.msg import AdvisoryStatus, Diversion
from sensor_msgs.msg import NavSatFix

from oei_advisor.diversion.advice import DiversionAdvice, live_diversion
from oei_advisor.diversion.alternates import Alternate, alternates_from_yaml, load_alternates
from oei_advisor.diversion.position import PositionTracker
from oei_advisor.enums import Validity
from oei_advisor.ros.diversion_messages import diversion_msg, position_from_msg

DIVERSION_PERIOD_S = 1.0
PERIOD_SLACK = 0.9          # a timer tick a hair early still counts as the next second


def configured_alternates(codes: list[str], file: str) -> list[Alternate]:
    """The file's alternates (with their minimum fuel), then the codes not in it; an unknown
    code is an AlternateError naming it (the node's one-line start-up error)."""
    alternates = alternates_from_yaml(file) if file else []
    have = {a.icao for a in alternates}
    extra = [c for c in codes if isinstance(c, str) and c.strip() and c.strip().upper()
             not in have]
    return alternates + load_alternates(extra)


class DiversionEdge:
    def __init__(self, alternates: list[Alternate], subscribe: Callable, publisher: Callable,
                 latched_qos: Any, input_qos: Any, now_s: Callable[[], float],
                 timing: Callable[[], tuple[float, float]], frame_id: str) -> None:
        """``subscribe`` / ``publisher``: the node's create_subscription and its (lifecycle)
        publisher factory; ``timing``: (staleness timeout, future tolerance) now."""
        self.alternates = alternates
        self.positions = PositionTracker()
        self._now_s, self._timing, self.frame_id = now_s, timing, frame_id
        self.subscription = subscribe(NavSatFix, "position", self._on_position, input_qos)
        self.publisher = publisher(Diversion, "advisor/diversion", latched_qos) \
            if alternates else None
        self._last_s = -1e9

    def _on_position(self, msg: NavSatFix) -> None:
        self.positions.accept(position_from_msg(msg), self._now_s(), *self._timing())

    def held(self) -> list:
        """What the node must destroy at cleanup: (kind, handle)."""
        out = [("subscription", self.subscription)]
        if self.publisher is not None:
            out.append(("publisher", self.publisher))
        return out

    def publish(self, advisor: Any, advisories: Any, at_once: bool) -> None:
        """The plan from the advisories' inputs, when a second of the node's clock (sim time
        under use_sim_time) has passed, or ``at_once``."""
        now = self._now_s()
        if now < self._last_s:                 # the clock went back (a bag played again)
            self._last_s = -1e9
        if self.publisher is None or not (
                at_once or now - self._last_s >= PERIOD_SLACK * DIVERSION_PERIOD_S):
            return
        self._last_s = now
        try:
            advice = live_diversion(advisor, self.positions, self.alternates, self._now_s(),
                                    advisories)
        except Exception as exc:        # the planner failing is said, never silence
            advice = DiversionAdvice(advisories.speed.stamp_s, Validity.INVALID,
                                     f"no diversion plan: planner failed: "
                                     f"{type(exc).__name__}: {exc}")
        self.publisher.publish(diversion_msg(
            advice.stamp_s, int(advice.validity), advice.reason, advice.latitude_deg,
            advice.longitude_deg, advice.fuel_mass_kg, advice.reserve_fuel_kg,
            advice.still_air_range_m, list(advice.options), self.frame_id))

    def publish_invalid(self, stamp_s: float, reason: str) -> None:
        if self.publisher is not None:
            self.publisher.publish(diversion_msg(stamp_s, AdvisoryStatus.INVALID, reason,
                                                 float("nan"), float("nan"), float("nan"),
                                                 float("nan"), float("nan"), [],
                                                 self.frame_id))
