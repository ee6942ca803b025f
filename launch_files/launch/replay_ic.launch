<launch>
  <!-- Replays a bag into the ic estimator alone, for comparing filters one at a time. -->
  <arg name="bag" doc="absolute path of the bag to replay"/>
  <arg name="rate" default="1.0"/>
  <include file="$(find launch_files)/launch/replay_bag.launch">
    <arg name="bag" value="$(arg bag)"/>
    <arg name="estimator" value="ic"/>
    <arg name="rate" value="$(arg rate)"/>
    <arg name="laser" value="false"/>
    <arg name="map" value="false"/>
  </include>
</launch>
