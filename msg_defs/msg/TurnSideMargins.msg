# A steady level turn to one side, one engine out: what it needs and what it leaves.
# Flown at zero sideslip at the advisory's turn bank, at the present speed. Part of TurnAdvisory.
float64 bank_rad                      # bank of the turn (signed, + right)
float64 load_factor                   # lift over weight in the turn
float64 turn_rate_radps               # about the vertical (+ right)
float64 rudder_rad                    # rudder the turn needs (+ trailing edge left)
float64 aileron_rad                   # aileron the turn needs (+ right wing down)
float64 sideslip_rad                  # the technique flown: zero
float64 yawing_moment_to_balance_nm   # live engine thrust + windmilling drag moment in the turn
float64 rudder_margin_rad             # rudder limit minus |rudder needed|
float64 aileron_margin_rad            # aileron limit minus |aileron needed|
float64 margin_fraction               # the tighter control's margin over its limit (1 = unused)
bool held                             # controls within limits and lift within CLmax here
bool thrust_holds                     # the live engine can hold the turn level here
float64 turn_min_control_tas_mps      # where a control reaches its limit in the turn (NaN: above the turn's stall none does)
float64 turn_min_tas_mps              # slowest speed the turn can be held level (NaN: none found on the grid)
string turn_limit                     # what sets it: rudder, aileron, cl_max or thrust
float64 max_bank_rad                  # largest bank magnitude the turn can be held at the present speed
float64 banked_vmca_tas_mps           # straight flight held at this bank (thesis §6.5.3): not a turn
