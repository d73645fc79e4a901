# Sim bridge parameters for the demo bring-up (launch/sim_demo.launch.py).
oei_sim_bridge:
  ros__parameters:
    real_time_factor: 1.0
    publish_rate_hz: 50.0
    altitude_m: 3048.0
    mach: 0.45
    heading_deg: 90.0
    gross_mass_kg: 60000.0
    fuel_mass_kg: 10000.0
    oei_bank_deg: 5.0
    lateral_mode: zero_sideslip
    follow_advisor: true
    scenario_file: ""
