#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>

#include <memory>

#include "../ros/ground_truth_tf_broadcaster.h"

namespace asv_simulation {

class GroundTruthTfBroadcasterNodelet : public nodelet::Nodelet {
  void onInit() override {
    broadcaster_.reset(
        new GroundTruthTfBroadcaster(getNodeHandle(), getPrivateNodeHandle(), getName()));
  }
  std::unique_ptr<GroundTruthTfBroadcaster> broadcaster_;
};

}  // namespace asv_simulation

PLUGINLIB_EXPORT_CLASS(asv_simulation::GroundTruthTfBroadcasterNodelet, nodelet::Nodelet)
