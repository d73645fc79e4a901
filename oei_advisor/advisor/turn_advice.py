"""The preferred turn side with one engine out, and why, in words.

Decided on the turn's own physics (:mod:`oei_advisor.perf.turn_trim`): for each side the
steady level turn at the configured bank, flown at zero sideslip, and the margin it leaves
on the tighter of rudder and aileron (``margin_fraction``, 1 = the control unused, 0 = at its
limit). The side with the larger margin at the present speed is preferred. With one engine
out that is the turn toward the dead engine: its yaw rate's damping moment (Cnr r̂) opposes
the live engine's thrust moment, where a turn toward the live engine adds to it. The
thesis's criterion (§6.5.3: the "banked Vmca", toward the live engine) is a straight-flight
figure, where the weight's side component is balanced by sideslip and rudder; in a steady
turn the bank is balanced by the turn. It is given in the reason, for what it is.

* NONE only when neither turn can be held (a control beyond its limit, or the stall, at the
  present speed); one side only when only that one can;
* EITHER when both margins are wide (``WIDE_MARGIN``) and within ``EITHER_TOLERANCE`` of
  each other;
* hysteresis: a side once advised is kept until the other side's margin exceeds its own by
  ``HYSTERESIS`` (EITHER likewise needs the difference to pass ``EITHER_TOLERANCE`` by it).
  Sized from the inputs' noise: the margin difference d varies with the speed as
  ∂d/∂V = -2d/V (d ∝ the turn's r̂ ∝ tan φ/V²). At the most sensitive point flown (25° of bank
  at 100 m/s, d = 0.11) a TAS noise of 1 m/s (1σ) moves d by 0.0022; the core reads the
  margins per 0.005 Mach (1.6 m/s), a step of 0.0036. 3σ of the noise plus one step: 0.010.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from oei_advisor.perf.model import EngineOut, PerformanceModel
from oei_advisor.perf.turning import SideMargins, TurnMargins, TurnSide, turn_margins
from oei_advisor.units import kt

WIDE_MARGIN = 0.5          # both sides keep at least half of each control's travel
EITHER_TOLERANCE = 0.01    # margins closer than 1 % of the travel (0.15° of rudder): either
HYSTERESIS = 0.010         # see the module docstring


@dataclass(frozen=True)
class TurnRecommendation:
    preferred: TurnSide
    left: SideMargins
    right: SideMargins
    reason: str


def decide_side(d: float, both_wide: bool, previous: TurnSide | None,
                tolerance: float = EITHER_TOLERANCE, hysteresis: float = HYSTERESIS
                ) -> TurnSide:
    """Both turns held: d = left margin - right margin (fractions of the travel). LEFT/RIGHT
    for the larger margin, EITHER when both are wide and |d| < ``tolerance``; the previous
    answer is kept until d passes the boundary by ``hysteresis``."""
    if previous is TurnSide.EITHER and both_wide and abs(d) < tolerance + hysteresis:
        return TurnSide.EITHER
    if previous in (TurnSide.LEFT, TurnSide.RIGHT):
        lead = d if previous is TurnSide.LEFT else -d
        if lead > -hysteresis:
            if both_wide and abs(d) < tolerance - hysteresis:
                return TurnSide.EITHER
            return previous
    if both_wide and abs(d) < tolerance:
        return TurnSide.EITHER
    return TurnSide.LEFT if d > 0 else TurnSide.RIGHT


def _deg(x: float) -> str:
    return f"{math.degrees(abs(x)):.1f}°"


def _describe(m: TurnMargins) -> str:
    """Both turns in numbers: rudder, aileron and margin each side."""
    left, right = m.left, m.right
    return (f"a {math.degrees(m.bank_rad):.0f}° level turn at {kt(m.tas_mps)}, zero "
            f"sideslip, needs rudder {_deg(left.rudder_rad)} left / {_deg(right.rudder_rad)} "
            f"right, aileron {_deg(left.aileron_rad)} / {_deg(right.aileron_rad)} (margins "
            f"{100 * left.margin_fraction:.0f} % / {100 * right.margin_fraction:.0f} %)")


def _thesis_note(m: TurnMargins) -> str:
    """The thesis's straight-flight criterion, named for what it is."""
    left, right = m.left.banked_vmca_tas_mps, m.right.banked_vmca_tas_mps
    if not (math.isfinite(left) or math.isfinite(right)):
        return ""
    return (f"; straight flight held at that bank (§6.5.3, not a turn) would need "
            f"{kt(left)} left / {kt(right)} right")


def _why(m: TurnMargins, side: TurnSide) -> str:
    if side is TurnSide.EITHER:
        return "either side: both margins wide and within 1 % of the travel"
    dead = "right" if m.engine_out is EngineOut.RIGHT else "left"
    toward = "toward the dead engine" if side.name.lower() == dead else \
        "toward the live engine"
    return f"turn {side.name.lower()} ({toward}, the larger control margin)"


def recommend_turn(m: TurnMargins, previous: TurnSide | None = None) -> TurnRecommendation:
    """The side to turn to, with both sides' margins and the reason; ``previous``: the side
    advised last for this engine state (for the hysteresis), None for a fresh answer."""
    left, right = m.left, m.right
    if m.engine_out is EngineOut.NONE:
        return TurnRecommendation(TurnSide.EITHER, left, right,
                                  "all engines operating: no lateral asymmetry")
    described = _describe(m)
    if not (left.held or right.held):
        return TurnRecommendation(
            TurnSide.NONE, left, right,
            f"neither side can hold a {math.degrees(m.bank_rad):.0f}° level turn at "
            f"{kt(m.tas_mps)} (slowest: left {kt(left.turn_min_tas_mps)}, "
            f"{left.turn_limit or 'no limit found'}; right {kt(right.turn_min_tas_mps)}, "
            f"{right.turn_limit or 'no limit found'}): {described}")
    if left.held != right.held:
        side = TurnSide.LEFT if left.held else TurnSide.RIGHT
        other = "right" if left.held else "left"
        return TurnRecommendation(
            side, left, right, f"turn {side.name.lower()}: a {other} turn cannot be held here "
            f"(a control or the stall beyond its limit); {described}" + _thesis_note(m))
    d = left.margin_fraction - right.margin_fraction
    both_wide = min(left.margin_fraction, right.margin_fraction) >= WIDE_MARGIN
    side = decide_side(d, both_wide, previous)
    note = "" if left.thrust_holds and right.thrust_holds else \
        "; the live engine cannot hold the " + " and ".join(
            n for n, s in (("left", left), ("right", right)) if not s.thrust_holds) + \
        " turn level at this speed (it descends)"
    return TurnRecommendation(side, left, right,
                              f"{_why(m, side)}: {described}{note}" + _thesis_note(m))


def preferred_turn(model: PerformanceModel, mach: float, altitude_m: float, mass_kg: float,
                   engine_out: EngineOut, bank_rad: float = np.radians(20.0)
                   ) -> TurnRecommendation:
    """The margins at one condition, and the recommendation read off them."""
    return recommend_turn(turn_margins(model, mach, altitude_m, mass_kg, engine_out, bank_rad))
