# Parameters of the asv_simulation/GroundTruthTfBroadcaster nodelet (private namespace).
parent_frame: map        # TF parent, the world frame of the odometry [-] (default: map)
child_frame: base_link   # TF child, the body frame at the CoG [-] (default: base_link)
