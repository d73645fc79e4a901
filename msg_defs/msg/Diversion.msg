# Where to go on the engines that run (advisor/diversion): every configured alternate's
# option, ranked by time (the unreachable ones last). Published at 1 Hz and at once when the
# engine state changes. INVALID (status) with the reason when an input breaks a rule: then no
# options.
std_msgs/Header header             # stamp of the inputs used
AdvisoryStatus status
float64 latitude_deg               # the position it used (WGS-84)
float64 longitude_deg
float64 fuel_mass_kg               # the fuel it used
float64 reserve_fuel_kg
float64 still_air_range_m          # the best-range range on the fuel above the reserve, still air
DiversionOption[] options
