"""The performance model, pure physics (no ROS): atmosphere, propulsion, aero, trim, the level-
flight model, envelope, cruise, turning, and one flight condition analysed in full.

    from oei_advisor.perf import PerformanceModel, EngineOut, analyse_point
    p = analyse_point(PerformanceModel(), 3048.0, 60_000.0, EngineOut.RIGHT)
"""

from oei_advisor.perf.cruise import Objective, Optimum, Schedule
from oei_advisor.perf.model import DEFAULT_VARIANT, EngineOut, LevelFlight, PerformanceModel
from oei_advisor.perf.point import PointAnalysis, TrimState, analyse_point
from oei_advisor.perf.turning import TurnMargins, TurnSide

__all__ = ["DEFAULT_VARIANT", "EngineOut", "LevelFlight", "Objective", "Optimum",
           "PerformanceModel", "PointAnalysis", "Schedule", "TrimState", "TurnMargins",
           "TurnSide", "analyse_point"]
