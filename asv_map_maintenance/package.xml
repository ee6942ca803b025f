<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>asv_map_maintenance</name>
  <version>0.1.0</version>
  <description>
    Point-to-plane ICP registration of each assembled laser sweep to a global point map, and a
    per-point probability of being dynamic kept across sessions (after Pomerleau et al. 2013 and
    ICRA 2014). ROS-free core (Eigen) plus a thin node/nodelet: corrected pose, map publications,
    map persistence (binary PCD with checksum) and session change reports.
  </description>
  <maintainer email="asv-maintainers@example.org">ASV shore monitoring maintainers</maintainer>
  <license>BSD</license>

  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <build_export_depend>message_runtime</build_export_depend>
  <exec_depend>message_runtime</exec_depend>

  <depend>asv_common</depend>
  <depend>eigen</depend>
  <depend>geometry_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>roscpp</depend>
  <depend>sensor_msgs</depend>
  <depend>std_srvs</depend>
  <depend>tf2</depend>
  <depend>tf2_eigen</depend>
  <depend>tf2_ros</depend>

  <test_depend>asv_laser_assembler</test_depend>
  <test_depend>asv_simulation</test_depend>
  <test_depend>rosbag</test_depend>
  <test_depend>rostest</test_depend>
  <test_depend>rosunit</test_depend>
  <test_depend>yaml-cpp</test_depend>
  <build_depend>benchmark</build_depend>

  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
