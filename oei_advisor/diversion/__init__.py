"""Where to go on one engine: alternates, the position input's rules and the plan to each
alternate, no ROS import (the node is a thin adapter, as for the speed advice)."""
