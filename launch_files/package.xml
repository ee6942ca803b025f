<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>launch_files</name>
  <version>0.1.0</version>
  <description>
    Deployment and bag-processing launch files of the ASV stack: boat.launch (one nodelet manager
    with the estimators, the laser assembler and map maintenance), bag replay with
    simulated time, one replay per filter, and the vessel description (URDF) that publishes the
    mounting transforms.
  </description>
  <maintainer email="asv-maintainers@example.org">ASV shore monitoring maintainers</maintainer>
  <license>BSD</license>

  <buildtool_depend>catkin</buildtool_depend>
  <test_depend>roslaunch</test_depend>
  <exec_depend>asv_estimation</exec_depend>
  <exec_depend>asv_laser_assembler</exec_depend>
  <exec_depend>asv_map_maintenance</exec_depend>
  <exec_depend>nodelet</exec_depend>
  <exec_depend>robot_state_publisher</exec_depend>
  <exec_depend>rosbag</exec_depend>
</package>
