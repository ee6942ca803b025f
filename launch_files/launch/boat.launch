<launch>
  <!-- Deployment on the boat: one nodelet manager hosts the selected estimator(s), the laser
       assembler and map maintenance (zero-copy between them). Sensor drivers are
       started separately and publish the topics of docs/conventions.md, or the ones named by the
       *_topic arguments (another vessel's drivers). -->
  <arg name="estimator" default="mbcf" doc="ic | mb3d | mbcf | all (all: mbcf publishes TF)"/>
  <arg name="vessel_description" default="true" doc="publish /tf_static from urdf/asv.urdf"/>
  <arg name="laser" default="true" doc="run the nodding-laser assembler"/>
  <arg name="map" default="true" doc="run map maintenance"/>
  <arg name="manager" default="asv_manager"/>
  <arg name="use_sim_time" default="false" doc="true when a bag is played with rosbag play --clock"/>
  <arg name="map_feedback" default="false"
       doc="the pose source (mbcf, or mb3d) fuses the map node's registrations as map fixes on a new map; the node then corrects its prior by that filter's map offset"/>
  <!-- The filter whose TF assembles the laser and priors the map: MBCF with estimator all. -->
  <arg name="pose_source" value="$(eval 'mbcf' if estimator == 'all' else estimator)"/>
  <arg name="checked_feedback"
       value="$(eval map_feedback and pose_source == 'ic' and map_feedback_needs_mb3d_or_mbcf)"/>
  <!-- Configuration files (strict YAML: a missing or unknown key stops the nodelet naming it). -->
  <arg name="ic_config" default="$(find asv_estimation)/config/ic.yaml"/>
  <arg name="mb3d_config" default="$(find asv_estimation)/config/mb3d.yaml" doc="model.thrust_commands false for a boat without a thrust log"/>
  <arg name="mbcf_config" default="$(find asv_estimation)/config/mbcf.yaml"/>
  <arg name="assembler_config" default="$(find asv_laser_assembler)/config/assembler.yaml"/>
  <arg name="map_config" default="$(find asv_map_maintenance)/config/map_maintenance.yaml"/>
  <!-- Input topics: the drivers' names on this vessel. -->
  <arg name="imu_topic" default="/imu/data" doc="sensor_msgs/Imu"/>
  <arg name="gps_topic" default="/gps/fix" doc="sensor_msgs/NavSatFix"/>
  <arg name="compass_topic" default="/compass/heading" doc="asv_msgs/CompassHeading"/>
  <arg name="thrusters_topic" default="/thrusters/command" doc="asv_msgs/ThrusterCommand"/>
  <arg name="scan_topic" default="/laser/scan" doc="sensor_msgs/LaserScan of the nodding laser"/>
  <arg name="encoder_topic" default="/laser/encoder" doc="asv_msgs/EncoderAngle of the nod motor"/>

  <param name="use_sim_time" value="$(arg use_sim_time)"/>
  <include if="$(arg vessel_description)" file="$(find launch_files)/launch/vessel_description.launch"/>
  <node pkg="nodelet" type="nodelet" name="$(arg manager)" args="manager" output="screen"/>

  <include file="$(find launch_files)/launch/include/estimators.launch">
    <arg name="estimator" value="$(arg estimator)"/>
    <arg name="manager" value="$(arg manager)"/>
    <arg name="ic_config" value="$(arg ic_config)"/>
    <arg name="mb3d_config" value="$(arg mb3d_config)"/>
    <arg name="mbcf_config" value="$(arg mbcf_config)"/>
    <arg name="imu_topic" value="$(arg imu_topic)"/>
    <arg name="gps_topic" value="$(arg gps_topic)"/>
    <arg name="compass_topic" value="$(arg compass_topic)"/>
    <arg name="thrusters_topic" value="$(arg thrusters_topic)"/>
    <arg name="map_fix_topic" value="$(eval '/icp_odom' if map_feedback else '/map_fix')"/>
    <arg name="new_map" value="$(arg map_feedback)"/>
  </include>

  <include if="$(arg laser)" file="$(find asv_laser_assembler)/launch/assembler.launch">
    <arg name="manager" value="$(arg manager)"/>
    <arg name="standalone_manager" value="false"/>
    <arg name="config_file" value="$(arg assembler_config)"/>
    <arg name="scan_topic" value="$(arg scan_topic)"/>
    <arg name="encoder_topic" value="$(arg encoder_topic)"/>
  </include>

  <!-- In the same manager: the sweeps reach the map as shared pointers, not over TCP. -->
  <include if="$(arg map)" file="$(find asv_map_maintenance)/launch/map_maintenance.launch">
    <arg name="config_file" value="$(arg map_config)"/>
    <arg name="manager" value="$(arg manager)"/>
    <arg name="prior_offset_topic"
         value="$(eval '/' + pose_source + '/map_offset' if map_feedback else '')"/>
  </include>
</launch>
