"""The performance model, pure physics (no ROS).

Solve once, then read the answers off (issue 11):

    atmosphere, propulsion, aero, trim   the thesis's parts (Eq. 1-27)
    model.PerformanceModel               level flight and the force balance, vectorised
    solution.solve(model, FlightCondition) -> ConditionSolution
                                         ONE flight condition solved once: a Mach grid at the
                                         present altitude, the control demand, the altitude
                                         capability
    envelope / cruise / turning / point  read the envelope, the optima, the trim, the turn
                                         margins, the ceiling and drift-down off the solution
    tables, validation, calibration      the thesis tables, the flight manual, the fit

    from oei_advisor.perf import PerformanceModel, EngineOut, analyse_point
    p = analyse_point(PerformanceModel(), 3048.0, 60_000.0, EngineOut.RIGHT)
"""

from oei_advisor.enums import Objective, Schedule
from oei_advisor.perf.cruise import Optimum
from oei_advisor.perf.model import DEFAULT_VARIANT, EngineOut, LevelFlight, PerformanceModel
from oei_advisor.perf.point import PointAnalysis, TrimState, analyse_point
from oei_advisor.perf.solution import ConditionSolution, FlightCondition, solve
from oei_advisor.perf.turning import TurnMargins, TurnSide

__all__ = ["DEFAULT_VARIANT", "ConditionSolution", "EngineOut", "FlightCondition",
           "LevelFlight", "Objective", "Optimum", "PerformanceModel", "PointAnalysis",
           "Schedule", "TrimState", "TurnMargins", "TurnSide", "analyse_point", "solve"]
