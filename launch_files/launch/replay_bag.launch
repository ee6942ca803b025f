<launch>
  <!-- Replays a recorded (or simulated) bag with simulated time into the same graph as the boat.
       The bag's own /tf_static carries the mountings; estimator outputs in the bag are not
       replayed so that the live ones are not doubled. -->
  <arg name="bag" doc="absolute path of the bag to replay"/>
  <arg name="estimator" default="all" doc="ic | mb3d | mbcf | all"/>
  <arg name="rate" default="1.0" doc="playback speed factor"/>
  <arg name="laser" default="true"/>
  <arg name="map" default="true"/>
  <param name="use_sim_time" value="true"/>
  <node pkg="rosbag" type="play" name="player" required="true" output="screen"
        args="--clock --rate $(arg rate) $(arg bag) --topics /imu/data /gps/fix /compass/heading /thrusters/command /laser/scan /laser/encoder /tf_static /ground_truth/odometry /ground_truth/prism"/>
  <include file="$(find launch_files)/launch/boat.launch">
    <arg name="estimator" value="$(arg estimator)"/>
    <arg name="vessel_description" value="false"/>
    <arg name="laser" value="$(arg laser)"/>
    <arg name="map" value="$(arg map)"/>
  </include>
</launch>
