<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>asv_common</name>
  <version>0.1.0</version>
  <description>
    Shared build glue and ROS-free utilities of the ASV stack: the CMake function that registers
    nodelet plugins on both Debian's ament-indexed pluginlib and Noetic's classic pluginlib, the
    env-hook that makes "source devel/setup.bash" enough for nodelet load, and the strict YAML
    configuration reader (unknown or missing keys stop start-up with a named message).
  </description>
  <maintainer email="asv-maintainers@example.org">ASV shore monitoring maintainers</maintainer>
  <license>BSD</license>

  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>benchmark</build_depend>
  <depend>yaml-cpp</depend>
  <test_depend>rosunit</test_depend>
</package>
