<launch>
  <!-- The selected estimator(s) as nodelets in an existing manager. Exactly one of them publishes
       TF map -> base_link (the assembler and map maintenance read it); with "all", MBCF does, the
       best filter of the paper, and the others publish odometry only. -->
  <arg name="estimator" doc="ic | mb3d | mbcf | all"/>
  <arg name="manager"/>
  <arg name="ic_config" default="$(find asv_estimation)/config/ic.yaml"/>
  <arg name="mb3d_config" default="$(find asv_estimation)/config/mb3d.yaml"/>
  <arg name="mbcf_config" default="$(find asv_estimation)/config/mbcf.yaml"/>
  <arg name="imu_topic" default="/imu/data"/>
  <arg name="gps_topic" default="/gps/fix"/>
  <arg name="compass_topic" default="/compass/heading"/>
  <arg name="thrusters_topic" default="/thrusters/command"/>
  <!-- Map fixes: /map_fix, or the map node's /icp_odom when its registrations are fed back. -->
  <arg name="map_fix_topic" default="/map_fix"/>
  <arg name="new_map" default="false" doc="the map node starts a new map from these poses: anchor it at the first fix"/>
  <arg name="all" value="$(eval estimator == 'all')"/>
  <!-- An unknown value stops roslaunch with a NameError naming the accepted values. -->
  <arg name="checked_estimator"
       value="$(eval estimator if estimator in ['ic', 'mb3d', 'mbcf', 'all'] else estimator_must_be_ic_mb3d_mbcf_or_all)"/>

  <node if="$(eval all or estimator == 'ic')" pkg="nodelet" type="nodelet" name="ic"
        args="load asv_estimation/IcNodelet $(arg manager)" output="screen">
    <param name="config_file" value="$(arg ic_config)"/>
    <remap from="/imu/data" to="$(arg imu_topic)"/>
    <remap from="/gps/fix" to="$(arg gps_topic)"/>
    <remap from="/compass/heading" to="$(arg compass_topic)"/>
    <remap from="/thrusters/command" to="$(arg thrusters_topic)"/>
    <remap from="/map_fix" to="$(arg map_fix_topic)"/>
    <param name="map_anchor/new_map" value="$(arg new_map)"/>
    <param name="publish_tf" value="$(eval not all)"/>
  </node>
  <node if="$(eval all or estimator == 'mb3d')" pkg="nodelet" type="nodelet" name="mb3d"
        args="load asv_estimation/Mb3dNodelet $(arg manager)" output="screen">
    <param name="config_file" value="$(arg mb3d_config)"/>
    <remap from="/imu/data" to="$(arg imu_topic)"/>
    <remap from="/gps/fix" to="$(arg gps_topic)"/>
    <remap from="/compass/heading" to="$(arg compass_topic)"/>
    <remap from="/thrusters/command" to="$(arg thrusters_topic)"/>
    <remap from="/map_fix" to="$(arg map_fix_topic)"/>
    <param name="map_anchor/new_map" value="$(arg new_map)"/>
    <param name="publish_tf" value="$(eval not all)"/>
  </node>
  <node if="$(eval all or estimator == 'mbcf')" pkg="nodelet" type="nodelet" name="mbcf"
        args="load asv_estimation/MbcfNodelet $(arg manager)" output="screen">
    <param name="config_file" value="$(arg mbcf_config)"/>
    <remap from="/imu/data" to="$(arg imu_topic)"/>
    <remap from="/gps/fix" to="$(arg gps_topic)"/>
    <remap from="/compass/heading" to="$(arg compass_topic)"/>
    <remap from="/thrusters/command" to="$(arg thrusters_topic)"/>
    <remap from="/map_fix" to="$(arg map_fix_topic)"/>
    <param name="map_anchor/new_map" value="$(arg new_map)"/>
    <param name="publish_tf" value="true"/>
  </node>
</launch>
