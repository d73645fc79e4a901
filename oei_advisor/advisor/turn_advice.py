"""The preferred turn side with one engine out, and why, in words (thesis §6.5.3: the side
whose minimum control speed at the bank is lower). The margins come from ``perf.turning``."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from oei_advisor.perf.model import EngineOut, PerformanceModel
from oei_advisor.perf.turning import SideMargins, TurnMargins, TurnSide, turn_margins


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
        return TurnRecommendation(side, left, right,
                                  f"only a {side.name.lower()} turn is controllable at {deg:.0f}° "
                                  f"bank (other side needs {other.min_control_tas_mps:.0f} m/s)")
    return _by_banked_vmca(m)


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
        f"{best.min_control_tas_mps:.0f} m/s vs {other.min_control_tas_mps:.0f} m/s, and the "
        f"rudder must balance {abs(best.yawing_moment_to_balance_nm) / 1e3:.0f} kN·m vs "
        f"{abs(other.yawing_moment_to_balance_nm) / 1e3:.0f} kN·m")


def preferred_turn(model: PerformanceModel, mach: float, altitude_m: float, mass_kg: float,
                   engine_out: EngineOut, bank_rad: float = np.radians(20.0)
                   ) -> TurnRecommendation:
    """The margins at one condition, and the recommendation read off them."""
    return recommend_turn(turn_margins(model, mach, altitude_m, mass_kg, engine_out, bank_rad))
