// Stand-alone node around the same wrapper as the nodelet.
#include <ros/ros.h>

#include "assembler_ros.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "laser_assembler");
  asv_laser_assembler::AssemblerRos assembler(ros::NodeHandle(), ros::NodeHandle("~"),
                                              ros::this_node::getName());
  ros::spin();
  return 0;
}
