"""What feeds the perf factor: a sample pair that passes every rule, in one-engine-out level
flight, with the model's burn there read off the condition's solution (the one the advice
uses: the one cache's) or, off its Mach grid, solved at the point."""

from __future__ import annotations

from oei_advisor.advisor.analysis_cache import AnalysisCache, ConditionKey
from oei_advisor.advisor.config import AdvisorConfig
from oei_advisor.advisor.engine_out import EngineAssessment
from oei_advisor.advisor.input_checks import check_airspeed
from oei_advisor.advisor.input_tracker import InputTracker
from oei_advisor.advisor.inputs import AirDataInput, EngineStateInput
from oei_advisor.advisor.perf_factor import FuelSample, PerfFactorEstimator
from oei_advisor.perf.atmosphere import isa
from oei_advisor.perf.solution import lateral_policy


def feed_perf_factor(perf: PerfFactorEstimator, inputs: InputTracker, cache: AnalysisCache,
                     state: EngineStateInput, assessment: EngineAssessment,
                     usable_fuel_kg: float, cfg: AdvisorConfig) -> None:
    """Feed the estimator one sample, from inputs that pass every rule only."""
    air = inputs.air.latest
    if not isinstance(air, AirDataInput) or inputs.air.stamp_problem or \
            assessment.engine_out is None or assessment.problems or assessment.transients:
        return
    if abs(state.stamp_s - air.stamp_s) > cfg.staleness_timeout_s:
        return
    if not perf.wants(air.stamp_s) or inputs.sample_checks(air):
        return
    delta_isa, temperature_problem, _ = inputs.day(air)
    if temperature_problem:
        return
    model = cache.model
    atm = isa(air.pressure_altitude_m, delta_isa)
    tas = air.mach * float(atm.speed_of_sound_mps)
    if check_airspeed(tas, float(model.stall_tas_mps(float(atm.density_kgpm3),
                                                     float(state.gross_mass_kg)))):
        return
    sol = cache.solution(ConditionKey.of(cfg, assessment.engine_out, air.pressure_altitude_m,
                                         state.gross_mass_kg, usable_fuel_kg, delta_isa))
    modelled = sol.values_at(air.mach, ("fuel_flow_kgps", "drag_n"))
    if modelled is None:
        lf = model.level_flight(air.mach, air.pressure_altitude_m, state.gross_mass_kg,
                                assessment.engine_out, atm=atm,
                                **lateral_policy(model, sol.condition))
        modelled = [float(lf.fuel_flow_kgps), float(lf.drag_n)]
    # the air-data stamp times the sample: an engine_state that arrives with no newer air_data
    # brings no new (Mach, altitude) information and must not count as steady
    perf.update(FuelSample(air.stamp_s, state.total_fuel_flow_kgps, modelled[0], tas,
                           air.vertical_speed_mps, air.roll_rad, state.gross_mass_kg,
                           modelled[1]))


