# Health of one state estimator, published beside its odometry.
std_msgs/Header header
string estimator                # "ic", "mb3d" or "mbcf"
bool initialized                # false until the first GPS and heading fixed the state
uint64 resets                   # restarts on a new timeline (forward stamp jump, bag loop)
uint64 divergences              # restarts after the state diverged (frontend.max_speed_mps, ...)
string last_divergence          # why, of the last logged one ("" when none)
string imu_refused              # why every IMU sample is refused: the start-up gravity check failed ("" when not)
SensorStatus[] sensors
