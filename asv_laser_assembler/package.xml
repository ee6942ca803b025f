<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>asv_laser_assembler</name>
  <version>0.1.0</version>
  <description>
    Motion-compensated 3D clouds from the nodding 2D Hokuyo of the ASV: every beam is placed with
    the encoder angle and the vehicle pose interpolated at its own time, clouds are cut per nodding
    sweep (with per-point time offset and sensor origin), plus the pole experiment of Hitz et al.
    (ISER 2014, Section 3.2) comparing assemblies made with different pose sources.
  </description>
  <maintainer email="asv-maintainers@example.org">ASV shore monitoring maintainers</maintainer>
  <license>BSD</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>asv_common</depend>
  <depend>asv_msgs</depend>
  <depend>diagnostic_msgs</depend>
  <depend>eigen</depend>
  <depend>geometry_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>rosbag</depend>
  <depend>roscpp</depend>
  <depend>sensor_msgs</depend>
  <depend>tf2</depend>
  <depend>tf2_msgs</depend>
  <depend>tf2_ros</depend>
  <build_depend>benchmark</build_depend>
  <!-- optional: the peer benchmark bench_laser_geometry_peer (make bench-peers) -->
  <build_depend>laser_geometry</build_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <test_depend>asv_simulation</test_depend>
  <test_depend>rostest</test_depend>
  <test_depend>rosunit</test_depend>

  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
