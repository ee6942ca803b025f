#include "../ros/filter_ros_wrapper.h"

#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>

namespace asv_estimation {
class MbcfNodelet : public nodelet::Nodelet {
  void onInit() override {
    try {
      wrapper_.reset(
          new FilterRosWrapper<MbcfFilter>(getNodeHandle(), getPrivateNodeHandle(), getName()));
    } catch (const std::exception& e) {
      NODELET_FATAL("%s", e.what());  // e.g. the configuration keys that stop start-up
      throw;
    }
  }
  std::unique_ptr<FilterRosWrapper<MbcfFilter>> wrapper_;
};
}  // namespace asv_estimation
PLUGINLIB_EXPORT_CLASS(asv_estimation::MbcfNodelet, nodelet::Nodelet)
