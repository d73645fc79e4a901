"""The advisor node's what-if services, answered off the live path (their callback group runs
on a thread of its own): each request bounded and judged before any work, a bad one answered
INVALID with the reason in words, never an exception. ``advisor`` None: inactive (lifecycle)."""

from __future__ import annotations

from typing import Any

from oei_advisor.advisor.input_checks import engines_listed
from oei_advisor.advisor.patrol import PatrolPlan, plan_patrol
from oei_advisor.advisor.what_if import what_if_inputs
from oei_advisor.diversion.alternates import AlternateError, load_alternates
from oei_advisor.enums import Objective, Validity
from oei_advisor.ros.conversions import (
    advisory_speed_msg,
    advisory_trim_turn_msgs,
    fill_patrol_response,
    invalid_msgs,
    patrol_request,
)

MAX_REQUESTED_ALTERNATES = 100


def _engine_count_problem(advisor, operative) -> str:
    engines = advisor.aircraft.propulsion.engine_count
    if len(operative) == engines:
        return ""
    # bounded by the aircraft before any work: a 10^6-element request held the node (and the
    # live advice) for seconds while it built and judged a million engines
    return (f"engine_operative lists {engines_listed(len(operative))}, the aircraft has "
            f"{engines}")


def answer_evaluate(advisor, now_s: float, frame_id: str, req: Any, resp: Any) -> Any:
    def refuse(reason: str) -> Any:
        resp.speed, resp.trim, resp.turn, _ = invalid_msgs(reason, now_s, frame_id)
        return resp
    if advisor is None:
        return refuse("the advisor is inactive (lifecycle): what-if not evaluated")
    problem = _engine_count_problem(advisor, req.engine_operative)
    if problem:
        return refuse(f"what-if not evaluated: {problem}")
    if req.objective not in (o.value for o in Objective):
        # said for people: "7 is not a valid Objective" is Python's, not an answer
        return refuse(f"what-if not evaluated: objective {req.objective}: expected 0 (range) "
                      f"or 1 (endurance)")
    try:
        air, eng = what_if_inputs(req, now_s, advisor.aircraft.propulsion.engine_sides)
        result = advisor.evaluate(air, eng, Objective(int(req.objective)),
                                  float(req.headwind_mps))
        resp.speed = advisory_speed_msg(result, frame_id)
        resp.trim, resp.turn = advisory_trim_turn_msgs(result, frame_id)
    except Exception as exc:      # a bad request is answered, never a crash
        return refuse(f"what-if not evaluated: {type(exc).__name__}: {exc}")
    return resp


def answer_plan_patrol(advisor, req: Any, resp: Any) -> Any:
    if advisor is None:
        return fill_patrol_response(PatrolPlan(
            False, "the advisor is inactive (lifecycle): patrol not planned"), resp)
    try:
        plan = plan_patrol(advisor.what_if_model, patrol_request(req))
    except Exception as exc:
        plan = PatrolPlan(False, f"patrol not planned: {type(exc).__name__}: {exc}")
    return fill_patrol_response(plan, resp)


def answer_plan_diversion(advisor, configured: list, now_s: float, req: Any, resp: Any) -> Any:
    from oei_advisor_msgs.msg import AdvisoryStatus

    from oei_advisor.diversion.advice import DiversionRequest, what_if_diversion
    from oei_advisor.ros.diversion_messages import option_to_msg

    def refuse(reason: str) -> Any:
        resp.status = AdvisoryStatus(validity=AdvisoryStatus.INVALID,
                                     reason=f"no diversion plan: {reason}")
        resp.options = []
        return resp
    if advisor is None:
        return refuse("the advisor is inactive (lifecycle)")
    problem = _engine_count_problem(advisor, req.engine_operative)
    if problem:
        return refuse(problem)
    if len(req.alternates) > MAX_REQUESTED_ALTERNATES:
        return refuse(f"{len(req.alternates)} alternates asked, at most "
                      f"{MAX_REQUESTED_ALTERNATES}")
    try:
        alternates = load_alternates(list(req.alternates)) if req.alternates else configured
    except AlternateError as exc:
        return refuse(str(exc))
    if not alternates:
        return refuse("no alternates asked and none configured (parameter alternates)")
    try:
        r = DiversionRequest(float(req.latitude_deg), float(req.longitude_deg),
                             float(req.pressure_altitude_m), float(req.gross_mass_kg),
                             float(req.fuel_mass_kg), tuple(bool(x) for x in
                                                            req.engine_operative),
                             float(req.wind_east_mps), float(req.wind_north_mps),
                             float(req.delta_isa_k))
        advice = what_if_diversion(advisor, r, alternates, now_s)
    except Exception as exc:      # a bad request is answered, never a crash
        return refuse(f"{type(exc).__name__}: {exc}")
    resp.status = AdvisoryStatus(validity=int(advice.validity), reason=advice.reason)
    resp.options = [option_to_msg(o) for o in advice.options] \
        if advice.validity is not Validity.INVALID else []
    return resp
