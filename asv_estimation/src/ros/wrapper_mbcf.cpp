// The mbcf instantiation of the shared ROS wrapper (one heavy translation unit per filter).
#include "filter_ros_wrapper_impl.h"

namespace asv_estimation {
template class FilterRosWrapper<MbcfFilter>;
}  // namespace asv_estimation
