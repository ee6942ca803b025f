<launch>
  <!-- Map maintenance as a nodelet in an existing manager (boat.launch), or stand-alone. -->
  <arg name="manager" default=""/>
  <arg name="config_file" default="$(find asv_map_maintenance)/config/map_maintenance.yaml"/>
  <arg name="prior_offset_topic" default="" doc="the fed pose source's map offset (boat.launch map_feedback); empty: the node corrects its prior by its own last registration"/>
  <node if="$(eval manager == '')" pkg="asv_map_maintenance" type="map_maintenance_node"
        name="map_maintenance" output="screen">
    <param name="config_file" value="$(arg config_file)"/>
    <param name="prior_offset_topic" value="$(arg prior_offset_topic)"/>
  </node>
  <node unless="$(eval manager == '')" pkg="nodelet" type="nodelet" name="map_maintenance"
        args="load asv_map_maintenance/MapMaintenanceNodelet $(arg manager)" output="screen">
    <param name="config_file" value="$(arg config_file)"/>
    <param name="prior_offset_topic" value="$(arg prior_offset_topic)"/>
  </node>
</launch>
