# Diversion alternates for the advisor node (parameter alternates_file), with an optional
# minimum fuel at arrival each, on top of the aircraft's reserve (the larger counts). Positions
# and elevations come from the airportsdata package by ICAO code.
alternates:
  - {icao: YSSY}                                   # Sydney Kingsford Smith
  - {icao: YSNW}                                   # Nowra
  - {icao: YWLM}                                   # Newcastle (Williamtown)
  - {icao: YSCB, min_fuel_at_arrival_kg: 1800}     # Canberra: high terrain, a larger minimum
