// Stand-alone node: loads the nodelet in-process (one implementation for both).
#include <nodelet/loader.h>
#include <ros/ros.h>

int main(int argc, char** argv) {
  ros::init(argc, argv, "map_maintenance");
  nodelet::Loader loader;
  const nodelet::M_string remappings(ros::names::getRemappings());
  const nodelet::V_string my_argv(argv + 1, argv + argc);
  if (!loader.load(ros::this_node::getName(), "asv_map_maintenance/MapMaintenanceNodelet",
                   remappings, my_argv)) {
    ROS_FATAL("could not load asv_map_maintenance/MapMaintenanceNodelet");
    return 1;
  }
  ros::spin();
  return 0;
}
