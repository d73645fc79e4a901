# Control-surface positions and throttle as flown (sim bridge, or a flight-data adapter).
# Signs as in TrimSolution: rudder + = trailing edge left (nose-left moment), aileron + =
# right-wing-down rolling moment, elevator + = trailing edge down.
std_msgs/Header header
float64 rudder_rad
float64 aileron_rad
float64 elevator_rad
float64[] throttle_fraction      # per engine, 0..1 of the lever range
float64 commanded_bank_rad       # what the autopilot was holding (NaN when not known)
