<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>asv_headless</name>
  <version>0.1.0</version>
  <description>
    The main job of the ASV stack without rviz and without a ROS master: process_bag reads a bag
    in message order, runs IC, MB3D and MBCF, assembles the nodding laser, maintains the map and
    writes a results folder (output bag, trajectories, map, evaluation, summary). It drives the
    same code as the nodelets.
  </description>
  <maintainer email="asv-maintainers@example.org">ASV shore monitoring maintainers</maintainer>
  <license>BSD</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>asv_common</depend>
  <depend>asv_estimation</depend>
  <depend>asv_evaluation</depend>
  <depend>asv_laser_assembler</depend>
  <depend>asv_map_anchoring</depend>
  <depend>asv_map_maintenance</depend>
  <depend>asv_msgs</depend>
  <depend>asv_simulation</depend>
  <depend>geometry_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>rosbag</depend>
  <depend>roslib</depend>
  <depend>sensor_msgs</depend>
  <depend>tf2</depend>
  <depend>tf2_msgs</depend>
  <exec_depend>launch_files</exec_depend>
  <test_depend>rostest</test_depend>
  <test_depend>rosunit</test_depend>
  <test_depend>yaml-cpp</test_depend>
</package>
