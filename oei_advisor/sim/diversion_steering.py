"""Flying a diversion in the sim: the scenario's ``divert`` event turns the aircraft onto the
course to the advisor's best alternate, and the heading hold then follows that alternate's course
from each new plan (the great circle, a fraction of a degree a minute at these distances). With
no usable plan at the event (none yet, or INVALID: at 10x sim time a loaded machine makes the
position stale for a moment) the divert waits for the first usable one. Pure simulation logic:
the bridge feeds it the plans (advisor/diversion) as plain tuples."""

from __future__ import annotations

import math
from dataclasses import dataclass

from oei_advisor.diversion.planner import NOT_REACHABLE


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
    bank_rad: float = math.nan                # the divert's turn (NaN: none asked)
    _best: PlannedOption | None = None        # the latest plan's best, before the event
    _why_none: str = "no diversion plan received"

    @property
    def active(self) -> bool:
        return bool(self.icao)

    @property
    def waiting(self) -> bool:
        """A divert asked for and not yet begun."""
        return math.isfinite(self.bank_rad) and not self.active

    def on_plan(self, valid: bool, reason: str, options: list[PlannedOption]) -> bool:
        """A new plan (ranked by time). Before the divert it names the best reachable
        alternate; after it, the course to the chosen one (kept when the plan drops it).
        True when this plan begins a divert that was waiting for one."""
        if not valid:
            self._best, self._why_none = None, f"the latest plan is INVALID: {reason}"
            return False
        if self.active:
            for o in options:
                if o.icao == self.icao and math.isfinite(o.initial_course_rad):
                    self.course_rad = o.initial_course_rad
            return False
        reachable = [o for o in options if o.verdict != NOT_REACHABLE and
                     math.isfinite(o.initial_course_rad)]
        self._best = reachable[0] if reachable else None
        self._why_none = "" if reachable else "no alternate in the latest plan is reachable"
        return self.waiting and bool(self._begin())

    def request(self, bank_rad: float) -> str:
        """Divert (at ``bank_rad``) to the best alternate of the latest plan: its ICAO code,
        or '' and :meth:`why_not` while there is none (then the first usable plan begins it)."""
        if self.active:
            return self.icao
        self.bank_rad = bank_rad
        return self._begin()

    def _begin(self) -> str:
        if self._best is None:
            return ""
        self.icao, self.course_rad = self._best.icao, self._best.initial_course_rad
        return self.icao

    def why_not(self) -> str:
        return self._why_none
