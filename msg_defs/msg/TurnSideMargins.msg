# What a turn to one side costs in control authority. Part of TurnAdvisory.
float64 bank_rad                      # bank at which the margins are given (signed, + right)
float64 yawing_moment_to_balance_nm   # yawing moment the rudder must balance at that bank
float64 rudder_rad
float64 aileron_rad
float64 min_control_tas_mps           # Vmca at that bank
float64 max_bank_rad                  # largest bank magnitude the controls allow at the present speed
float64 rudder_margin_rad             # rudder limit minus |rudder needed|
