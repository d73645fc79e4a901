# Balanced-flight trim at one speed. Part of TrimAdvisory.
# Control signs follow the thesis (Fig. 20): positive rudder = trailing edge left (nose-left
# yawing moment), positive aileron = right-wing-down rolling moment, positive elevator =
# trailing edge down.
float64 tas_mps
float64 mach
float64 rudder_rad
float64 aileron_rad
float64 elevator_rad
float64 bank_rad                  # positive right wing down
float64 angle_of_attack_rad
float64 sideslip_rad
float64 trim_drag_fraction        # (drag with deflected controls and windmilling - clean drag) / clean drag
bool feasible                     # every surface, the AoA and the lift coefficient within limits
string limiting_surface           # "", "rudder", "aileron", "elevator", "angle_of_attack" or
                                  # "lift_coefficient" (CL above CLmax: below the stall speed)
