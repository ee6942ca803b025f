<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>asv_estimation</name>
  <version>0.1.0</version>
  <description>
    State estimators of Hitz et al. (ISER 2014) for the ASV: the IMU-centric error-state
    EKF (IC), the model-based 3-D EKF on Fossen's model (MB3D) and the complementary attitude
    filter with a reduced model-based EKF (MBCF), as ROS-free cores with nodelet wrappers, plus the
    WGS84 to metric world frame converter (local ENU, Swiss LV95, UTM).
  </description>
  <maintainer email="asv-maintainers@example.org">ASV shore monitoring maintainers</maintainer>
  <license>BSD</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>asv_common</depend>
  <depend>asv_msgs</depend>
  <depend>roscpp</depend>
  <depend>nodelet</depend>
  <depend>sensor_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>diagnostic_msgs</depend>
  <depend>diagnostic_updater</depend>
  <depend>tf2</depend>
  <depend>tf2_msgs</depend>
  <depend>tf2_ros</depend>
  <depend>eigen</depend>
  <depend>geographiclib</depend>
  <depend>proj</depend>
  <build_depend>benchmark</build_depend>
  <test_depend>asv_evaluation</test_depend>
  <test_depend>asv_simulation</test_depend>
  <test_depend>rosbag</test_depend>
  <test_depend>rostest</test_depend>
  <test_depend>rosunit</test_depend>
  <test_depend>gtest</test_depend>

  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
