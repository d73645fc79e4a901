"""Flying a diversion in the sim: the scenario's ``divert`` event turns the aircraft onto the
course to the advisor's best alternate, and the heading hold then follows that alternate's course
from each new plan (the great circle, a fraction of a degree a minute at these distances). Pure
simulation logic: the bridge feeds it the plans (advisor/diversion) as plain tuples."""

from __future__ import annotations

import math
from dataclasses import dataclass

NOT_REACHABLE = 2        # DiversionOption.NOT_REACHABLE


@dataclass(frozen=True)
class PlannedOption:
    """What the steering needs of one option of a plan."""

    icao: str
    initial_course_rad: float
    verdict: int


@dataclass
class DiversionSteering:
    """The alternate the flight diverts to (empty until the divert event), and its course."""

    icao: str = ""
    course_rad: float = math.nan
    _best: PlannedOption | None = None        # the latest plan's best, before the event
    _why_none: str = "no diversion plan received"

    @property
    def active(self) -> bool:
        return bool(self.icao)

    def on_plan(self, valid: bool, reason: str, options: list[PlannedOption]) -> None:
        """A new plan (ranked by time). Before the event it names the best reachable
        alternate; after it, the course to the chosen one (kept when the plan drops it)."""
        if not valid:
            self._best, self._why_none = None, f"the latest plan is INVALID: {reason}"
            return
        if self.active:
            for o in options:
                if o.icao == self.icao and math.isfinite(o.initial_course_rad):
                    self.course_rad = o.initial_course_rad
            return
        reachable = [o for o in options if o.verdict != NOT_REACHABLE and
                     math.isfinite(o.initial_course_rad)]
        self._best = reachable[0] if reachable else None
        self._why_none = "" if reachable else "no alternate in the latest plan is reachable"

    def start(self) -> str:
        """Divert to the best alternate of the latest plan: its ICAO code, or '' and
        :meth:`why_not` when there is none."""
        if self._best is None:
            return ""
        self.icao, self.course_rad = self._best.icao, self._best.initial_course_rad
        return self.icao

    def why_not(self) -> str:
        return self._why_none
