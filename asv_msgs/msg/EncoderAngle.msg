# Angle of the nodding-laser motor, stamped by the motor controller's own clock.
std_msgs/Header header
float64 angle         # [rad] about the nodding axis, positive tilts the scan plane up
