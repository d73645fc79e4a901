# Control-surface trim for balanced flight, at the present speed and at the advised one.
std_msgs/Header header
AdvisoryStatus status

TrimSolution present
TrimSolution advised
