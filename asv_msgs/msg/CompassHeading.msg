# Heading of a 1-D compass: the angle of the boat's forward axis from north.
# header.frame_id is the compass frame (its mounting comes from TF).
std_msgs/Header header
float64 heading       # [rad] clockwise from north (compass convention, NED yaw), in [-pi, pi)
float64 variance      # [rad^2] of heading; <= 0 means unknown (the configured noise is used)
bool true_north       # true: heading is referenced to true north; false: magnetic north
