#include <memory>

#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>

#include "assembler_ros.h"

namespace asv_laser_assembler {

class AssemblerNodelet : public nodelet::Nodelet {
  void onInit() override {
    assembler_ = std::make_unique<AssemblerRos>(getNodeHandle(), getPrivateNodeHandle(), getName());
  }
  std::unique_ptr<AssemblerRos> assembler_;
};

}  // namespace asv_laser_assembler

PLUGINLIB_EXPORT_CLASS(asv_laser_assembler::AssemblerNodelet, nodelet::Nodelet)
