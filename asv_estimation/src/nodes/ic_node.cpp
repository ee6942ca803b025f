// Stand-alone ic estimator node (same wrapper as asv_estimation/IcNodelet).
#include "../ros/filter_ros_wrapper.h"

#include <ros/ros.h>

int main(int argc, char** argv) {
  ros::init(argc, argv, "ic");
  ros::NodeHandle nh, private_nh("~");
  try {
    asv_estimation::FilterRosWrapper<asv_estimation::IcFilter> wrapper(nh, private_nh,
                                                                       ros::this_node::getName());
    ros::spin();
  } catch (const std::exception& e) {
    ROS_FATAL("%s", e.what());
    return 1;
  }
  return 0;
}
