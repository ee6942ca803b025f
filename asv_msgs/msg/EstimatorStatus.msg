# Health of one state estimator, published beside its odometry.
std_msgs/Header header
string estimator                # "ic", "mb3d" or "mbcf"
bool initialized                # false until the first GPS and heading fixed the state
SensorStatus[] sensors
