<launch>
  <!-- Replays a simulated mission bag on simulated time and broadcasts its ground truth as TF
       map -> base_link, e.g. to develop the laser assembler before the estimators exist. -->
  <arg name="bag"/>
  <arg name="rate" default="1.0"/>
  <param name="use_sim_time" value="true"/>
  <node pkg="rosbag" type="play" name="player" args="--clock --rate=$(arg rate) $(arg bag)" required="true"/>
  <include file="$(find asv_simulation)/launch/ground_truth_tf.launch"/>
</launch>
