# Mutations `make mutants` applies one at a time (tools/mutants.py), each with the tests that
# must catch it. A mutation that every listed test survives is a verdict that cannot fail.
# find: exact text, once in the file; replace: what it becomes; why: the rule it breaks.
# The first seven are issue 23's findings; then one per rule, limit and sign that matters.

- id: replay-compares-nothing
  file: oei_advisor/ros/replay.py
  find: "            if not _close(va, vb, abs_tol, rel_tol):"
  replace: "            if False:"
  tests: [test/test_report_any_bag.py::test_replay_check_fails_on_one_altered_field_and_names_it]
  why: replay --check must compare what it replays with what was recorded

- id: sim-check-ignores-trim
  file: oei_advisor/cli/sim_check.py
  find: "              and all(t.get(\"rudder_ok\") and t.get(\"aileron_ok\") and t.get(\"bank_ok\")"
  replace: "              and all(True"
  tests: [test/test_sim_check_verdicts.py]
  why: the sim check's verdict includes the trim

- id: perf-factor-latest-ratio
  file: oei_advisor/advisor/perf_factor.py
  find: "        target = statistics.median(ratios)"
  replace: "        target = ratios[-1]"
  tests: [test/test_perf_factor_dynamics.py]
  why: one outlying ratio is outvoted by the window's median

- id: perf-factor-no-low-pass
  file: oei_advisor/advisor/perf_factor.py
  find: "        alpha = 1.0 - math.exp(-dt / self.tau_s)"
  replace: "        alpha = 1.0"
  tests: [test/test_perf_factor_dynamics.py]
  why: the factor follows a step with its time constant

- id: perf-factor-pairs-far-samples
  file: oei_advisor/advisor/perf_factor_feed.py
  find: "    if abs(state.stamp_s - air.stamp_s) > cfg.staleness_timeout_s:\n        return\n    if not perf.wants"
  replace: "    if not perf.wants"
  tests: [test/test_perf_factor_dynamics.py]
  why: air and engine samples far apart in time are not one measurement

- id: analysis-cache-ignores-headwind
  file: oei_advisor/advisor/analysis_cache.py
  find: "                   quantised_headwind_mps(headwind_mps), factor_thrust_scale(perf_factor),"
  replace: "                   0.0, factor_thrust_scale(perf_factor),"
  tests: [test/test_wind_patrol.py::test_the_live_advisors_cache_keeps_the_headwind_apart]
  why: best range over the ground depends on the headwind

- id: turn-side-swapped
  file: oei_advisor/advisor/turn_advice.py
  find: "    return TurnSide.LEFT if d > 0 else TurnSide.RIGHT"
  replace: "    return TurnSide.RIGHT if d > 0 else TurnSide.LEFT"
  tests: [test/test_turn_advice.py]
  why: the side with the larger margin is preferred

- id: turn-no-hysteresis
  file: oei_advisor/advisor/turn_advice.py
  find: "        if lead > -hysteresis:"
  replace: "        if lead > 0:"
  tests: [test/test_turn_advice.py::test_the_hysteresis_holds_a_side_against_noise_at_the_boundary]
  why: noise at the boundary must not flip the side

- id: turn-either-ignores-tolerance
  file: oei_advisor/advisor/turn_advice.py
  find: "    if both_wide and abs(d) < tolerance:"
  replace: "    if both_wide:"
  tests: [test/test_turn_advice.py::test_either_when_both_wide_and_alike]
  why: EITHER only when the margins are alike

- id: turn-none-when-one-side-fails
  file: oei_advisor/advisor/turn_advice.py
  find: "    if not (left.held or right.held):"
  replace: "    if not (left.held and right.held):"
  tests: [test/test_turn_advice.py::test_none_only_when_neither_turn_can_be_held]
  why: NONE only when neither turn can be held

- id: turn-no-yaw-damping
  file: oei_advisor/perf/turn_trim.py
  find: "        yaw = -(cnp * p_hat + cnr * r_hat + cn_t)"
  replace: "        yaw = -(cnp * p_hat + cn_t)"
  tests: [test/test_turn_advice.py::test_turn_rudder_matches_the_closed_loop_and_the_side_is_its_wider_one]
  why: the turn's yaw rate loads the rudder (the side rests on it)

- id: report-verdict-reversed
  file: oei_advisor/report/mission_report.py
  find: "    wider = \"LEFT\" if flown[\"LEFT\"] > flown[\"RIGHT\"] else \"RIGHT\""
  replace: "    wider = \"LEFT\" if flown[\"LEFT\"] < flown[\"RIGHT\"] else \"RIGHT\""
  tests: [test/test_turn_advice.py::test_the_demo_summarys_turn_verdict_can_fail]
  why: the demo summary judges the turns on the advice's criterion

- id: mmo-ignored
  file: oei_advisor/perf/envelope.py
  find: "    return np.minimum(vmo_mach, lim.mmo)"
  replace: "    return vmo_mach"
  tests: [test/test_envelope_limits.py]
  why: no advised speed above Mmo

- id: vmo-ignored
  file: oei_advisor/perf/envelope.py
  find: "    return np.minimum(vmo_mach, lim.mmo)"
  replace: "    return np.minimum(vmo_mach * 0 + 9.9, lim.mmo)"
  tests: [test/test_envelope_limits.py]
  why: no advised speed above Vmo

- id: clmax-raised
  file: oei_advisor/perf/model.py
  find: "            rho_s_cl = density_kgpm3 * (self.wing_area_m2 * self.aircraft.aero.cl_max_clean)"
  replace: "            rho_s_cl = density_kgpm3 * (self.wing_area_m2 * 1.2 * self.aircraft.aero.cl_max_clean)"
  tests: [test/test_envelope_limits.py, test/test_thesis_tables.py]
  why: the stall speed is CLmax's (Eq. 14)

- id: reserve-not-kept
  file: oei_advisor/aircraft/loader.py
  find: "    return f * mass.fuel_capacity_kg"
  replace: "    return 0.0 * mass.fuel_capacity_kg"
  tests: [test/test_envelope_limits.py::test_reserve_is_one_fixed_mass, test/test_wind_patrol.py]
  why: the reserve is never planned to be burnt

- id: wind-sign-flipped
  file: oei_advisor/wind.py
  find: "    return -(east_mps * math.sin(heading_rad) + north_mps * math.cos(heading_rad))"
  replace: "    return (east_mps * math.sin(heading_rad) + north_mps * math.cos(heading_rad))"
  tests: [test/test_wind_patrol.py]
  why: a wind from ahead is a headwind

- id: t1-no-temperature-not-said
  file: oei_advisor/advisor/input_checks.py
  find: "        return ASSUMED_DELTA_ISA_K, \"\", (f\"no static temperature: ISA+{ASSUMED_DELTA_ISA_K:.0f} K \"\n                                         f\"assumed\")"
  replace: "        return ASSUMED_DELTA_ISA_K, \"\", \"\""
  tests: [test/test_vertical_advice.py::test_no_temperature_assumes_isa_plus_10_and_says_so]
  why: rule T1, an assumed day degrades the advice and says so

- id: t2-any-temperature
  file: oei_advisor/advisor/input_checks.py
  find: "    if not lo <= delta <= hi:\n        return math.nan, (f\"air_data: static temperature"
  replace: "    if False:\n        return math.nan, (f\"air_data: static temperature"
  tests: [test/test_vertical_advice.py]
  why: rule T2, a temperature beyond any day is INVALID

- id: day-ignored-in-solve-key
  file: oei_advisor/advisor/analysis_cache.py
  find: "                   _centre(delta_isa_k, ISA_DEVIATION_STEP_K), cfg.ceiling_residual_climb_mps)"
  replace: "                   0.0 * delta_isa_k, cfg.ceiling_residual_climb_mps)"
  tests: [test/test_vertical_advice.py]
  why: every figure is at the day's temperature (the 3,200 ft ceiling error)

- id: ceiling-residual-climb-ignored
  file: oei_advisor/perf/solution.py
  find: "        m = excess - weight * c.residual_climb_mps / (mach * a)"
  replace: "        m = excess"
  tests: [test/test_vertical_advice.py::test_live_ceiling_at_isa_plus_10_is_the_manuals]
  why: the manual's ceiling leaves 100 ft/min

- id: s1-stamp-not-checked
  file: oei_advisor/advisor/input_checks.py
  find: "    if not math.isfinite(stamp_s) or stamp_s < 0:\n        return (f\"{topic}: stamp is"
  replace: "    if False:\n        return (f\"{topic}: stamp is"
  tests: [test/test_engine_and_stamp_rules.py, test/test_advisor_validity.py]
  why: rule S1, a stamp that is not a time

- id: s2-future-stamp-accepted
  file: oei_advisor/advisor/input_checks.py
  find: "    if stamp_s - now_s > future_tolerance_s:"
  replace: "    if stamp_s - now_s > 1e12:"
  tests: [test/test_advisor_validity.py::test_a_stamp_ahead_at_arrival_stays_invalid_once_the_clock_nears_it, test/test_advisor_validity.py::test_future_stamps_are_invalid]
  why: rule S2, a sample from the future is a bad clock (judged when it arrives)

- id: s4-stale-accepted
  file: oei_advisor/advisor/input_checks.py
  find: "    if age > timeout_s:"
  replace: "    if age > 1e12:"
  tests: [test/test_advisor_core.py::test_stale_inputs]
  why: rule S4, stale input is not advice

- id: a1-mach-range-not-checked
  file: oei_advisor/advisor/input_checks.py
  find: "    if not MACH_RANGE[0] < air.mach <= MACH_RANGE[1]:"
  replace: "    if False:"
  tests: [test/test_advisor_validity.py::test_impossible_air_data_and_masses_are_invalid]
  why: rule A1, a Mach outside the model's range

- id: e1-below-empty-accepted
  file: oei_advisor/advisor/input_checks.py
  find: "    if gross_mass_kg < m.operating_empty_kg:"
  replace: "    if False:"
  tests: [test/test_advisor_validity.py]
  why: rule E1, a gross mass below the empty mass

- id: patrol-overfull-tanks
  file: oei_advisor/advisor/patrol.py
  find: "    if r.fuel_mass_kg > m.fuel_capacity_kg:"
  replace: "    if False:"
  tests: [test/test_wind_patrol.py::test_patrol_refuses_impossible_requests]
  why: no plan on more fuel than the tanks hold

- id: spool-down-forever
  file: oei_advisor/advisor/engine_out.py
  find: "    if math.isfinite(since) and since > SPOOL_DOWN_WINDOW_S:"
  replace: "    if False:"
  tests: [test/test_engine_and_stamp_rules.py]
  why: a stopped engine's N1 spools down within the window

- id: driftdown-no-sink-floor
  file: oei_advisor/perf/driftdown.py
  find: "MIN_SINK_MPS = 1.524        # 300 ft/min: the slowest descent the profile flies"
  replace: "MIN_SINK_MPS = 0.0"
  tests: [test/test_vertical_advice.py]
  why: the drift-down profile descends at least 300 ft/min where thrust exceeds drag

- id: sim-reference-point-back
  file: oei_advisor/sim/aircraft_737_300.py
  find: "    rp_z.text = f\" {cg.find('z').text.strip()} \""
  replace: "    rp_z.text = f\" {stock_z} \""
  tests: [test/test_sim_737_300.py]
  why: the shipped sim aircraft is what the builder makes (its reference point at the CG's height)

- id: replay-ignores-decision-record
  file: oei_advisor/ros/replay.py
  find: "        if index == end - 1 and named_received_s > 0:"
  replace: "        if False:"
  tests: [test/test_replay_under_load.py::test_the_decision_record_not_the_recorders_clock_judges_the_stamps]
  why: replay judges stamps at the arrival times the node recorded, not the recorder's clock

- id: perf-factor-frozen
  file: oei_advisor/advisor/perf_factor.py
  find: "        self.value += alpha * (target - self.value)"
  replace: "        self.value += 0.0 * alpha * (target - self.value)"
  tests: [test/test_sim_perturbed.py]
  why: the perf factor learns the aircraft's fuel flow (a perturbed tail's, within 1 %)

- id: vmax-ignores-the-factor-as-drag
  file: oei_advisor/perf/thrust_assurance.py
  find: "    return _rounded_down(1.0 / _as_drag(perf_factor))"
  replace: "    return 1.0"
  tests: ["test/test_sim_perturbed.py::test_drag_the_factor_sees_bounds_the_advised_speed"]
  why: the advised speed stays below the Vmax of the perf factor taken as drag

- id: no-unseen-thrust-deficit
  file: oei_advisor/perf/thrust_assurance.py
  find: "UNSEEN_THRUST_DEFICIT_FRACTION = 0.05"
  replace: "UNSEEN_THRUST_DEFICIT_FRACTION = 0.0"
  tests: ["test/test_sim_perturbed.py::test_a_weak_engine_the_factor_cannot_see_is_said"]
  why: the assured ceiling allows for a live engine weaker than any fuel flow shows

- id: assured-ceiling-never-said
  file: oei_advisor/advisor/assembly.py
  find: "    if point.altitude_m > point.assured_ceiling_m:"
  replace: "    if False:"
  tests: ["test/test_sim_perturbed.py::test_a_weak_engine_the_factor_cannot_see_is_said"]
  why: an altitude above the assured ceiling is said (reason and WARN)

- id: assured-vmax-never-said
  file: oei_advisor/advisor/assembly.py
  find: "        if math.isfinite(mach) and mach > assured + 1e-4]"
  replace: "        if False]"
  tests: ["test/test_sim_perturbed.py::test_a_speed_a_weak_engine_cannot_hold_is_said"]
  why: an advised speed above the assured Vmax is said (reason and WARN)

- id: analysis-cache-ignores-the-thrust-scales
  file: oei_advisor/advisor/analysis_cache.py
  find: "factor_thrust_scale(perf_factor),\n                   assured_thrust_scale(perf_factor))"
  replace: "1.0,\n                   1.0)"
  tests: ["test/test_sim_perturbed.py::test_the_live_cache_keeps_the_perf_factors_limits_apart"]
  why: the optima depend on the perf factor's Vmax (the factor as drag)

- id: service-queue-of-ten
  file: oei_advisor/ros/qos_profiles.py
  find: "SERVICE_QUEUE_DEPTH = 64"
  replace: "SERVICE_QUEUE_DEPTH = 10"
  tests: ["test/test_attack_campaign.py"]
  why: requests queued beyond rclpy's default depth of 10 are dropped, their callers wait for ever

- id: bag-salvage-never-tried
  file: oei_advisor/bag/reader.py
  find: "        if alt is not None and alt.messages > report.messages:"
  replace: "        if False:"
  tests: ["test/test_bag_salvage.py"]
  why: a damaged chunk costs only its own messages (the summary's chunk index)

- id: summary-never-checked
  file: oei_advisor/bag/reader.py
  find: "        report.error = _summary_problem(path)"
  replace: "        report.error = \"\""
  tests: ["test/test_bag_salvage.py::test_a_flipped_summary_offset_is_damage"]
  why: a summary a seeking reader refuses is damage, whatever the linear scan reads

- id: diversion-never-short
  file: oei_advisor/diversion/planner.py
  find: "    if margin < 0:"
  replace: "    if margin < -1e9:"
  tests: ["test/test_diversion.py::test_the_done_when_case"]
  why: an alternate beyond the fuel above the reserve is NOT REACHABLE

- id: diversion-never-marginal
  file: oei_advisor/diversion/planner.py
  find: "    if margin < MARGINAL_FRACTION * trip_fuel:"
  replace: "    if False:"
  tests: ["test/test_diversion.py::test_fuel_at_the_reserve_is_marginal_and_a_headwind_costs"]
  why: fuel just over the reserve is MARGINAL

- id: diversion-wind-ignored
  file: oei_advisor/diversion/planner.py
  find: "    hw = headwind_mps(ac.wind_east_mps, ac.wind_north_mps, course)"
  replace: "    hw = 0.0"
  tests: ["test/test_diversion.py::test_fuel_at_the_reserve_is_marginal_and_a_headwind_costs"]
  why: the plan flies the wind along the track

- id: position-jump-ignored
  file: oei_advisor/diversion/position.py
  find: "            if not _plausible(ref, p, limit):"
  replace: "            if False:"
  tests: ["test/test_diversion.py::test_stale_future_and_jumping_positions_are_refused"]
  why: a position that jumps faster than the aircraft can fly gives no plan

- id: position-range-ignored
  file: oei_advisor/diversion/position.py
  find: "    if abs(p.latitude_deg) > 90.0 or abs(p.longitude_deg) > 180.0:"
  replace: "    if False:"
  tests: ["test/test_diversion.py::test_a_bad_fix_is_refused_with_the_rule"]
  why: a latitude beyond ±90° or a longitude beyond ±180° is no position

- id: diversion-leg-always-agrees
  file: oei_advisor/report/diversion_leg.py
  find: "        return self.compared and abs(self.fuel_error()) <= LEG_TOLERANCE and \\"
  replace: "        return self.compared or abs(self.fuel_error()) <= LEG_TOLERANCE and \\"
  tests: ["test/test_diversion_leg.py::test_the_leg_disagrees_on_a_planted_fault_beyond_3_percent"]
  why: the demo's diversion leg agrees only when the plan's fuel and time are within 3 %

- id: divert-takes-the-unreachable
  file: oei_advisor/sim/diversion_steering.py
  find: "        reachable = [o for o in options if o.verdict != NOT_REACHABLE and"
  replace: "        reachable = [o for o in options if True and"
  tests: ["test/test_diversion_leg.py::test_the_divert_takes_the_best_reachable_alternate_and_then_keeps_to_it"]
  why: the sim diverts to the best alternate it can reach

- id: divert-never-waits
  file: oei_advisor/sim/diversion_steering.py
  find: "        return self.waiting and bool(self._begin())"
  replace: "        return False"
  tests: ["test/test_diversion_leg.py::test_a_divert_waits_for_a_usable_plan_and_says_why"]
  why: a divert asked while no plan is usable begins with the first usable plan
