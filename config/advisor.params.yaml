# Parameters of the advisor node (ros2 run oei_advisor advisor --ros-args --params-file ...).
# Every parameter the node declares, with its default; ranges are in the node's descriptors.
oei_advisor:
  ros__parameters:
    aircraft_file: ""                 # empty = the bundled B737-300 (oei_advisor/aircraft)
    model_variant: corrected          # corrected | thesis (read-only after start)
    objective: endurance              # range | endurance (may change at run time)
    schedule: constant_altitude_constant_speed
    advisory_rate_hz: 1.0             # 0.1 .. 50
    staleness_timeout_s: 1.0          # 0.05 .. 60
    future_stamp_tolerance_s: 1.0     # inputs stamped further ahead of the clock: invalid; 0 .. 10
    bank_toward_live_engine_deg: 0.0  # 0 = zero-sideslip trim advice; 0 .. 10
    reserve_fuel_fraction: 0.10       # of the tank capacity (a fixed mass); 0 .. 0.5
    turn_bank_deg: 20.0               # bank for the turn margins; 5 .. 45
    perf_factor_mode: estimate        # estimate | frozen | fixed
    perf_factor_value: 1.0            # used in fixed mode; 0.7 .. 1.6
    perf_factor_time_constant_s: 30.0 # 1 .. 3600
    ceiling_residual_climb_mps: 0.508 # 0 .. 5; 100 ft/min, the flight manual's convention
    publish_on_input: false           # true: an advisory per engine_state sample too
    frame_id: base_link
    alternates: []                    # diversion alternates, ICAO codes, e.g. [YSSY, YWLM]
    alternates_file: ""               # or a YAML of them (config/alternates.yaml); "": none
