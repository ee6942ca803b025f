<library path="lib/libasv_simulation_nodelets">
  <class name="asv_simulation/GroundTruthTfBroadcaster"
         type="asv_simulation::GroundTruthTfBroadcasterNodelet"
         base_class_type="nodelet::Nodelet">
    <description>
      Broadcasts TF map -> base_link (frames configurable) from /ground_truth/odometry, so that
      downstream nodes can run on the simulated truth before the estimators exist.
    </description>
  </class>
</library>
