<launch>
  <!-- Publishes the vessel's mounting transforms (/tf_static) from the one URDF description.
       Not needed when replaying a bag that carries its own /tf_static (simulator bags do). -->
  <arg name="description" default="$(find launch_files)/urdf/asv.urdf" doc="URDF of the vessel"/>
  <param name="robot_description" textfile="$(arg description)"/>
  <node pkg="robot_state_publisher" type="robot_state_publisher" name="vessel_tf_publisher"/>
</launch>
