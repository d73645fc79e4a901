# Air data as a crew display or mission system receives it from an air-data computer.
# All quantities SI (REP-103). NaN marks a value the source does not provide.
std_msgs/Header header

float64 pressure_altitude_m       # pressure altitude above the ISA 1013.25 hPa datum
float64 static_pressure_pa        # ambient static pressure
float64 static_temperature_k      # outside (static) air temperature
float64 density_kgpm3             # ambient air density
float64 true_airspeed_mps         # TAS
float64 calibrated_airspeed_mps   # CAS
float64 mach                      # flight Mach number (dimensionless)
float64 angle_of_attack_rad       # body AoA, positive nose up
float64 sideslip_rad              # sideslip, positive wind from the right (nose left of the relative wind)
float64 roll_rad                  # bank, positive right wing down
float64 pitch_rad                 # pitch attitude, positive nose up
float64 heading_rad               # true heading, 0 = north, positive clockwise, [0, 2*pi)
float64 vertical_speed_mps        # rate of climb, positive up
