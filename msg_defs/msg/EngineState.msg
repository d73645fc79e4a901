# Per-engine state plus the aircraft fuel and gross mass.
std_msgs/Header header

EngineStatus[] engines
float64 fuel_mass_kg             # usable fuel on board
float64 gross_mass_kg            # current gross mass (empty + payload + fuel)
