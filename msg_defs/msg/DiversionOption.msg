# One alternate of a diversion plan on the engines that run (oei_advisor/diversion/planner.py):
# the drift-down to the level the aircraft can hold, the cruise at the wind-corrected
# best-range speed, the descent to the alternate's elevation. SI; WGS-84 degrees.
uint8 REACHABLE=0       # arrives with more than the reserve and a margin of 10 % of the trip fuel
uint8 MARGINAL=1        # arrives with the reserve, within 10 % of the trip fuel above it
uint8 NOT_REACHABLE=2   # arrives below the reserve (or no speed holds the level): reason says

string icao
float64 latitude_deg
float64 longitude_deg
float64 elevation_m
float64 distance_m              # geodesic, WGS-84
float64 initial_course_rad      # from true north
float64 time_s                  # inf when not reachable for want of a speed
float64 fuel_at_arrival_kg
float64 reserve_margin_kg       # fuel at arrival less the larger of the reserve and the alternate's minimum
float64 headwind_mps            # along the initial course, + against
float64 cruise_pressure_altitude_m
float64 cruise_tas_mps          # the cruise leg's wind-corrected best-range speed (NaN: none)
float64 cruise_fuel_flow_kgps   # the cruise leg's fuel flow on the live engines, x the perf factor
uint8 verdict
string reason                   # in words, for people (nm, kt, ft, kg)
