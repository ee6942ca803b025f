// Nodelet shell around MapMaintenanceRos.
#include "../ros/map_maintenance_ros.h"

#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>

namespace asv_map_maintenance {

class MapMaintenanceNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    wrapper_.reset(new MapMaintenanceRos(getNodeHandle(), getPrivateNodeHandle(), getName()));
  }
  std::unique_ptr<MapMaintenanceRos> wrapper_;
};

}  // namespace asv_map_maintenance

PLUGINLIB_EXPORT_CLASS(asv_map_maintenance::MapMaintenanceNodelet, nodelet::Nodelet)
