<launch>
  <!-- Deployment on the boat: one nodelet manager hosts the selected estimator(s) and the laser
       assembler (zero-copy between them); map maintenance runs beside them. Sensor drivers are
       started separately and publish the topics of docs/conventions.md. -->
  <arg name="estimator" default="mbcf" doc="ic | mb3d | mbcf | all (all: mbcf publishes TF)"/>
  <arg name="vessel_description" default="true" doc="publish /tf_static from urdf/asv.urdf"/>
  <arg name="laser" default="true" doc="run the nodding-laser assembler"/>
  <arg name="map" default="true" doc="run map maintenance"/>
  <arg name="manager" default="asv_manager"/>

  <include if="$(arg vessel_description)" file="$(find launch_files)/launch/vessel_description.launch"/>
  <node pkg="nodelet" type="nodelet" name="$(arg manager)" args="manager" output="screen"/>

  <include file="$(find launch_files)/launch/include/estimators.launch">
    <arg name="estimator" value="$(arg estimator)"/>
    <arg name="manager" value="$(arg manager)"/>
  </include>

  <include if="$(arg laser)" file="$(find asv_laser_assembler)/launch/assembler.launch">
    <arg name="manager" value="$(arg manager)"/>
    <arg name="standalone_manager" value="false"/>
  </include>

  <include if="$(arg map)" file="$(find asv_map_maintenance)/launch/map_maintenance.launch"/>
</launch>
