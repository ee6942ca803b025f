<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>asv_simulation</name>
  <version>0.1.0</version>
  <description>
    Vessel and sensor simulator of the ASV stack: a nonlinear 6-DOF box-hull boat in JONSWAP
    waves, wind and current, following a waypoint mission, with IMU, compass, GPS (non-Gaussian
    offsets, steps, multipath, dropouts), thruster commands, theodolite prism and ground truth,
    written to a rosbag deterministically; plus a nodelet that turns ground truth into TF.
  </description>
  <maintainer email="asv-maintainers@example.org">ASV shore monitoring maintainers</maintainer>
  <license>BSD</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>asv_common</depend>
  <depend>asv_msgs</depend>
  <depend>eigen</depend>
  <depend>geographiclib</depend>
  <depend>geometry_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>nodelet</depend>
  <!-- rosbag: the C++ bag writer and, on Noetic, the Python module of scripts/plot_mission.py -->
  <depend>rosbag</depend>
  <depend>roscpp</depend>
  <depend>sensor_msgs</depend>
  <depend>std_msgs</depend>
  <depend>tf2_msgs</depend>
  <depend>tf2_ros</depend>
  <build_depend>benchmark</build_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <test_depend>rostest</test_depend>
  <test_depend>rosunit</test_depend>

  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
