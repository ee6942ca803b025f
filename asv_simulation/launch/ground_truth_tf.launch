<launch>
  <!-- Replays a simulated bag's truth as TF map -> base_link, for consumers that need a pose
       before the estimators exist. Pass manager:=<name> to load into an existing manager. -->
  <arg name="manager" default="asv_simulation_manager"/>
  <arg name="start_manager" default="true"/>
  <node if="$(arg start_manager)" pkg="nodelet" type="nodelet" name="$(arg manager)" args="manager"/>
  <node pkg="nodelet" type="nodelet" name="ground_truth_tf_broadcaster"
        args="load asv_simulation/GroundTruthTfBroadcaster $(arg manager)">
    <rosparam command="load" file="$(find asv_simulation)/config/ground_truth_tf.yaml"/>
  </node>
</launch>
