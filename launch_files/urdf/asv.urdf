<?xml version="1.0"?>
<!-- The one vessel description of the ASV: body frame at the centre of gravity (REP-103 FLU) and the
     mounting of every sensor. robot_state_publisher turns the fixed joints into /tf_static.
     Values: the paper's boat as built in asv_simulation's scenarios (measure your own boat and edit
     here only; the estimators and the assembler read mountings from TF). -->
<robot name="asv">
  <link name="base_link"/>
  <link name="imu_link"/>
  <link name="gps_antenna"/>
  <link name="compass_link"/>
  <link name="prism"/>
  <link name="laser_mount"/>

  <!-- IMU: 0.30 m forward, 0.10 m left, 0.15 m up; rotated by +90 deg about z. -->
  <joint name="imu_joint" type="fixed">
    <parent link="base_link"/>
    <child link="imu_link"/>
    <origin xyz="0.30 0.10 0.15" rpy="0 0 1.5707963267948966"/>
  </joint>
  <!-- GPS antenna phase centre: on the mast aft. -->
  <joint name="gps_joint" type="fixed">
    <parent link="base_link"/>
    <child link="gps_antenna"/>
    <origin xyz="-0.60 0 1.00" rpy="0 0 0"/>
  </joint>
  <joint name="compass_joint" type="fixed">
    <parent link="base_link"/>
    <child link="compass_link"/>
    <origin xyz="0.20 -0.30 0.40" rpy="0 0 0"/>
  </joint>
  <!-- Theodolite prism 1.16 m above the centre of gravity (paper, Section 3.1). -->
  <joint name="prism_joint" type="fixed">
    <parent link="base_link"/>
    <child link="prism"/>
    <origin xyz="0 0 1.16" rpy="0 0 0"/>
  </joint>
  <!-- Nodding axis of the laser motor at the bow (y along the axis). -->
  <joint name="laser_mount_joint" type="fixed">
    <parent link="base_link"/>
    <child link="laser_mount"/>
    <origin xyz="1.30 0 0.45" rpy="0 0 0"/>
  </joint>
</robot>
