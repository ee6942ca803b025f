<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>asv_model_identification</name>
  <version>0.1.0</version>
  <description>
    Identification of the paper's linear Fossen model (Hitz et al. 2014, Eq. 1-4, Table 1) with
    Ceres: prediction error over many short windows, log-parametrised, with uncertainties from the
    Ceres covariance. Writes the model section of asv_estimation's mb3d.yaml / mbcf.yaml.
    ROS-free core and an identify_model command.
  </description>
  <maintainer email="asv-maintainers@example.org">ASV shore monitoring maintainers</maintainer>
  <license>BSD</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>asv_common</depend>
  <depend>asv_estimation</depend>
  <depend>asv_msgs</depend>
  <depend>eigen</depend>
  <depend>libceres-dev</depend>
  <depend>nav_msgs</depend>
  <depend>rosbag</depend>
  <test_depend>asv_evaluation</test_depend>
  <test_depend>asv_simulation</test_depend>
  <test_depend>rosunit</test_depend>
  <test_depend>sensor_msgs</test_depend>
  <test_depend>tf2_msgs</test_depend>
</package>
