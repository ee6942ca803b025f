<launch>
  <!-- Replays a recorded (or simulated) bag with simulated time into the same graph as the boat.
       The bag's own /tf_static carries the mountings; estimator outputs in the bag are not
       replayed so that the live ones are not doubled. -->
  <arg name="bag" doc="absolute path of the bag to replay"/>
  <arg name="estimator" default="all" doc="ic | mb3d | mbcf | all"/>
  <arg name="rate" default="1.0" doc="playback speed factor"/>
  <arg name="laser" default="true"/>
  <arg name="map" default="true"/>
  <!-- The bag's topic names (another vessel's bag): passed to boat.launch's remappings. -->
  <arg name="imu_topic" default="/imu/data"/>
  <arg name="gps_topic" default="/gps/fix"/>
  <arg name="compass_topic" default="/compass/heading"/>
  <arg name="thrusters_topic" default="/thrusters/command"/>
  <arg name="scan_topic" default="/laser/scan"/>
  <arg name="encoder_topic" default="/laser/encoder"/>
  <node pkg="rosbag" type="play" name="player" required="true" output="screen"
        args="--clock --rate $(arg rate) $(arg bag) --topics $(arg imu_topic) $(arg gps_topic) $(arg compass_topic) $(arg thrusters_topic) $(arg scan_topic) $(arg encoder_topic) /tf_static /ground_truth/odometry /ground_truth/prism"/>
  <include file="$(find launch_files)/launch/boat.launch">
    <arg name="estimator" value="$(arg estimator)"/>
    <arg name="vessel_description" value="false"/>
    <arg name="laser" value="$(arg laser)"/>
    <arg name="map" value="$(arg map)"/>
    <arg name="use_sim_time" value="true"/>
    <arg name="imu_topic" value="$(arg imu_topic)"/>
    <arg name="gps_topic" value="$(arg gps_topic)"/>
    <arg name="compass_topic" value="$(arg compass_topic)"/>
    <arg name="thrusters_topic" value="$(arg thrusters_topic)"/>
    <arg name="scan_topic" value="$(arg scan_topic)"/>
    <arg name="encoder_topic" value="$(arg encoder_topic)"/>
  </include>
</launch>
