<launch>
  <!-- Nodding-laser assembler as a nodelet in an existing manager (boat.launch) or its own. -->
  <arg name="manager" default="laser_assembler_manager"/>
  <arg name="standalone_manager" default="true"/>
  <arg name="config_file" default="$(find asv_laser_assembler)/config/assembler.yaml"/>
  <arg name="scan_topic" default="/laser/scan"/>
  <arg name="encoder_topic" default="/laser/encoder"/>
  <node if="$(arg standalone_manager)" pkg="nodelet" type="nodelet" name="$(arg manager)" args="manager" output="screen"/>
  <node pkg="nodelet" type="nodelet" name="laser_assembler" args="load asv_laser_assembler/AssemblerNodelet $(arg manager)" output="screen">
    <param name="config_file" value="$(arg config_file)"/>
    <remap from="/laser/scan" to="$(arg scan_topic)"/>
    <remap from="/laser/encoder" to="$(arg encoder_topic)"/>
  </node>
</launch>
