<launch>
  <!-- The selected estimator(s) as nodelets in an existing manager. Exactly one of them publishes
       TF map -> base_link (the assembler and map maintenance read it); with "all", MBCF does, the
       best filter of the paper, and the others publish odometry only. -->
  <arg name="estimator" doc="ic | mb3d | mbcf | all"/>
  <arg name="manager"/>
  <arg name="all" value="$(eval estimator == 'all')"/>
  <!-- An unknown value stops roslaunch with a NameError naming the accepted values. -->
  <arg name="checked_estimator"
       value="$(eval estimator if estimator in ['ic', 'mb3d', 'mbcf', 'all'] else estimator_must_be_ic_mb3d_mbcf_or_all)"/>

  <node if="$(eval all or estimator == 'ic')" pkg="nodelet" type="nodelet" name="ic"
        args="load asv_estimation/IcNodelet $(arg manager)" output="screen">
    <param name="config_file" value="$(find asv_estimation)/config/ic.yaml"/>
    <param name="publish_tf" value="$(eval not all)"/>
  </node>
  <node if="$(eval all or estimator == 'mb3d')" pkg="nodelet" type="nodelet" name="mb3d"
        args="load asv_estimation/Mb3dNodelet $(arg manager)" output="screen">
    <param name="config_file" value="$(find asv_estimation)/config/mb3d.yaml"/>
    <param name="publish_tf" value="$(eval not all)"/>
  </node>
  <node if="$(eval all or estimator == 'mbcf')" pkg="nodelet" type="nodelet" name="mbcf"
        args="load asv_estimation/MbcfNodelet $(arg manager)" output="screen">
    <param name="config_file" value="$(find asv_estimation)/config/mbcf.yaml"/>
    <param name="publish_tf" value="true"/>
  </node>
</launch>
