# Thrust commanded to each thruster at header.stamp. The thruster geometry (position and
# direction of each named thruster in base_link) is configuration, not part of this message.
std_msgs/Header header
string[] names        # thruster identifiers, e.g. "port", "starboard"; same length as thrust
float64[] thrust      # commanded thrust of each thruster [N], positive pushes the boat forward
