"""Issue 13: the turn advice gives both criteria and says when they disagree."""

from __future__ import annotations

import math
from dataclasses import replace

from oei_advisor.advisor.turn_advice import recommend_turn
from oei_advisor.perf.model import EngineOut, PerformanceModel
from oei_advisor.perf.turning import TurnSide, turn_margins

FT = 0.3048


def _margins(mach: float = 0.45, engine_out: EngineOut = EngineOut.RIGHT):
    return turn_margins(PerformanceModel(), mach, 10_000 * FT, 60_000.0, engine_out,
                        math.radians(20.0))


def test_the_thesis_criterion_decides_and_the_coordinated_turn_is_stated():
    for eo, live in ((EngineOut.RIGHT, TurnSide.LEFT), (EngineOut.LEFT, TurnSide.RIGHT)):
        m = _margins(engine_out=eo)
        rec = recommend_turn(m)
        # §6.5.3: the side with the lower Vmca at the bank: toward the live engine
        lower = min((m.left, m.right), key=lambda s: s.min_control_tas_mps)
        assert rec.preferred is lower.side is live
        assert "§6.5.3" in rec.reason and "coordinated turn" in rec.reason
        # the coordinated turn toward the live engine needs more rudder here (the yaw rate
        # adds to the thrust's moment): the reason must say the other criterion disagrees
        chosen = m.left if live is TurnSide.LEFT else m.right
        other = m.right if live is TurnSide.LEFT else m.left
        assert abs(chosen.rudder_rad) > abs(other.rudder_rad)
        other_name = "right" if live is TurnSide.LEFT else "left"
        assert f"favours the {other_name}" in rec.reason
        assert "well within the limit" in rec.reason        # 3-6° of 15°


def test_small_margins_are_called_out_and_agreement_is_not_flagged():
    m = _margins()
    big = math.radians(10.0)            # both over half the 15° limit
    tight = replace(m, left=replace(m.left, rudder_rad=big + 0.01,
                                    rudder_margin_rad=math.radians(15.0) - big - 0.01),
                    right=replace(m.right, rudder_rad=big,
                                  rudder_margin_rad=math.radians(15.0) - big))
    assert "margins are not large" in recommend_turn(tight).reason
    agree = replace(m, left=replace(m.left, rudder_rad=0.01), right=replace(m.right,
                                                                            rudder_rad=0.05))
    rec = recommend_turn(agree)
    assert rec.preferred is TurnSide.LEFT and "favours" not in rec.reason
