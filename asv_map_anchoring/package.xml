<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>asv_map_anchoring</name>
  <version>0.1.0</version>
  <description>
    Anchoring of the shore map in the world (issue 10): a Ceres batch smoother over one session
    estimates the trajectory, a Gauss-Markov GPS offset per time and the map's anchor error from
    raw GPS fixes, the estimator's relative motion and the registrations to the map; the anchor and
    its covariance accumulate over sessions in a sidecar file next to the map. ROS-free core and the
    anchor_session command.
  </description>
  <maintainer email="asv-maintainers@example.org">ASV shore monitoring maintainers</maintainer>
  <license>BSD</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>asv_common</depend>
  <depend>asv_evaluation</depend>
  <depend>eigen</depend>
  <depend>libceres-dev</depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <test_depend>rosunit</test_depend>
</package>
