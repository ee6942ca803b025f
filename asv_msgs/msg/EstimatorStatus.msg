# Health of one state estimator, published beside its odometry.
std_msgs/Header header
string estimator                # "ic", "mb3d" or "mbcf"
bool initialized                # false until the first GPS and heading fixed the state
uint64 resets                   # restarts on a new timeline (forward stamp jump, bag loop)
SensorStatus[] sensors
