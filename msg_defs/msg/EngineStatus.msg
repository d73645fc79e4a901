# One engine's state. Part of EngineState.
uint8 SIDE_LEFT=0
uint8 SIDE_RIGHT=1

uint8 index                      # 0-based engine index, counted from the left wing tip
uint8 side                       # SIDE_LEFT or SIDE_RIGHT
bool running                     # the FADEC / engine reports it running (fuel on, lit)
float64 n1_fraction              # fan speed N1 as a fraction of 100 % N1 (0.0 .. ~1.1)
float64 fuel_flow_kgps           # fuel mass flow, kg/s
float64 thrust_n                 # net thrust if the source knows it, else NaN
bool windmilling                 # not running and the fan is turning in the airflow
