# Preferred turn direction with one engine out, and the margins for each side.
uint8 SIDE_LEFT=0
uint8 SIDE_RIGHT=1
uint8 SIDE_EITHER=2   # no preference: all engines operating, or both margins wide and alike
uint8 SIDE_NONE=3     # neither turn can be held at the present speed

std_msgs/Header header
AdvisoryStatus status

uint8 preferred_side
TurnSideMargins left
TurnSideMargins right
string reason
