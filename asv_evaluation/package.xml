<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>asv_evaluation</name>
  <version>0.1.0</version>
  <description>
    Evaluation of the ASV state estimators as in the paper (Eq. 5-9): time alignment by
    interpolation, position/velocity errors against ground truth, discontinuity metrics,
    Mann-Whitney U tests, TUM trajectories and metric CSVs. ROS-free core.
  </description>
  <maintainer email="asv-maintainers@example.org">ASV shore monitoring maintainers</maintainer>
  <license>BSD</license>

  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>asv_common</build_depend>
  <depend>eigen</depend>
  <depend>geographiclib</depend>
  <depend>geometry_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>rosbag</depend>
  <depend>sensor_msgs</depend>
  <depend>tf2_msgs</depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <test_depend>rosunit</test_depend>
</package>
