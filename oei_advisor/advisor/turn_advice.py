"""The preferred turn side with one engine out, and why, in words.

Two criteria, both given per side:

* the thesis's (§6.5.3), which decides: the minimum control speed at the bank, i.e. the speed
  below which the rudder cannot hold the banked equilibrium. Banking toward the live engine
  lowers it, toward the dead engine raises it;
* the coordinated turn's own controls at the present speed (Eq. 51): the rudder and aileron a
  steady turn to that side needs. In a coordinated turn toward the live engine the yaw rate
  adds to the thrust's yawing moment, so that side can need MORE rudder (JSBSim's 737 shows
  it: 17-21 % more at 20° bank).

When they disagree the reason says so, and whether the difference matters: with both sides'
coordinated-turn rudder under half the limit it does not (``LARGE_MARGIN_FRACTION``).
The margins come from ``perf.turning``."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from oei_advisor.perf.model import EngineOut, PerformanceModel
from oei_advisor.perf.turning import SideMargins, TurnMargins, TurnSide, turn_margins

LARGE_MARGIN_FRACTION = 0.5     # both sides' turn rudder under half the limit: a large margin


@dataclass(frozen=True)
class TurnRecommendation:
    preferred: TurnSide
    left: SideMargins
    right: SideMargins
    reason: str


def recommend_turn(m: TurnMargins) -> TurnRecommendation:
    """The side to turn to, with both sides' margins and the reason."""
    left, right, v, deg = m.left, m.right, m.tas_mps, math.degrees(m.bank_rad)
    if m.engine_out is EngineOut.NONE:
        return TurnRecommendation(TurnSide.EITHER, left, right,
                                  "all engines operating: no lateral asymmetry")
    usable = {s: (x.min_control_tas_mps <= v and x.max_bank_rad >= m.bank_rad)
              for s, x in ((TurnSide.LEFT, left), (TurnSide.RIGHT, right))}
    if not any(usable.values()):
        return TurnRecommendation(
            TurnSide.NONE, left, right,
            f"at {v:.0f} m/s neither side can hold a {deg:.0f}° bank within the control limits "
            f"(banked Vmca left {left.min_control_tas_mps:.0f}, right "
            f"{right.min_control_tas_mps:.0f} m/s)")
    if usable[TurnSide.LEFT] != usable[TurnSide.RIGHT]:
        side = TurnSide.LEFT if usable[TurnSide.LEFT] else TurnSide.RIGHT
        other = right if side is TurnSide.LEFT else left
        other_name = "right" if side is TurnSide.LEFT else "left"
        return TurnRecommendation(
            side, left, right,
            f"turn {side.name.lower()}: a {other_name} turn at {deg:.0f}° bank is below its "
            f"minimum control speed at that bank ({other.min_control_tas_mps:.0f} m/s, "
            f"§6.5.3; now {v:.0f} m/s)" + _coordinated_note(m, side))
    return _by_banked_vmca(m)


def _coordinated_note(m: TurnMargins, side: TurnSide) -> str:
    """The coordinated-turn criterion beside the thesis's: what each side's steady turn needs,
    and a plain statement when it favours the other side."""
    left, right = m.left, m.right
    chosen, other = (left, right) if side is TurnSide.LEFT else (right, left)
    limit = abs(chosen.rudder_rad) + chosen.rudder_margin_rad     # margin = limit - |rudder|
    text = (f"; coordinated turn: rudder {math.degrees(abs(left.rudder_rad)):.1f}° left / "
            f"{math.degrees(abs(right.rudder_rad)):.1f}° right")
    if abs(chosen.rudder_rad) <= abs(other.rudder_rad):
        return text
    other_name = "right" if side is TurnSide.LEFT else "left"
    large = math.isfinite(limit) and max(abs(left.rudder_rad), abs(right.rudder_rad)) < \
        LARGE_MARGIN_FRACTION * limit
    return (text + f": that criterion favours the {other_name} (less rudder), "
            + ("but both are well within the limit, so the thesis's criterion decides"
               if large else "and the margins are not large: either turn needs care"))


def _by_banked_vmca(m: TurnMargins) -> TurnRecommendation:
    """Both sides controllable: the one whose Vmca at the bank is lower (§6.5.3)."""
    left, right = m.left, m.right
    side = TurnSide.LEFT if left.min_control_tas_mps < right.min_control_tas_mps else \
        TurnSide.RIGHT
    best, other = (left, right) if side is TurnSide.LEFT else (right, left)
    live = "left" if m.engine_out is EngineOut.RIGHT else "right"
    toward = "toward the live engine" if side.name.lower() == live else "toward the dead engine"
    return TurnRecommendation(
        side, left, right,
        f"turn {side.name.lower()} ({toward}): at {math.degrees(m.bank_rad):.0f}° bank Vmca is "
        f"{best.min_control_tas_mps:.0f} m/s vs {other.min_control_tas_mps:.0f} m/s (§6.5.3)"
        + _coordinated_note(m, side))


def preferred_turn(model: PerformanceModel, mach: float, altitude_m: float, mass_kg: float,
                   engine_out: EngineOut, bank_rad: float = np.radians(20.0)
                   ) -> TurnRecommendation:
    """The margins at one condition, and the recommendation read off them."""
    return recommend_turn(turn_margins(model, mach, altitude_m, mass_kg, engine_out, bank_rad))
