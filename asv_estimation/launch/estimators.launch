<launch>
  <!-- IC, MB3D and MBCF side by side in one nodelet manager (outputs /ic, /mb3d, /mbcf). -->
  <arg name="manager" default="estimation_manager"/>
  <arg name="start_manager" default="true"/>
  <node if="$(arg start_manager)" pkg="nodelet" type="nodelet" name="$(arg manager)" args="manager" output="screen"/>
  <node pkg="nodelet" type="nodelet" name="ic" args="load asv_estimation/IcNodelet $(arg manager)" output="screen">
    <param name="config_file" value="$(find asv_estimation)/config/ic.yaml"/>
  </node>
  <node pkg="nodelet" type="nodelet" name="mb3d" args="load asv_estimation/Mb3dNodelet $(arg manager)" output="screen">
    <param name="config_file" value="$(find asv_estimation)/config/mb3d.yaml"/>
  </node>
  <node pkg="nodelet" type="nodelet" name="mbcf" args="load asv_estimation/MbcfNodelet $(arg manager)" output="screen">
    <param name="config_file" value="$(find asv_estimation)/config/mbcf.yaml"/>
  </node>
</launch>
