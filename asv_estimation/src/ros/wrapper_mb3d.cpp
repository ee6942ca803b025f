// The mb3d instantiation of the shared ROS wrapper (one heavy translation unit per filter).
#include "filter_ros_wrapper_impl.h"

namespace asv_estimation {
template class FilterRosWrapper<Mb3dFilter>;
}  // namespace asv_estimation
