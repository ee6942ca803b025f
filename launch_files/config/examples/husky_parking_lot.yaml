# process_bag on a bag of another vehicle: the Clearpath Husky recording of ../shared/data/real/
# (robot_localization's test1.bag): IMU (Microstrain 3DM-GX2, mounted rotated, orientation with
# its own yaw reference) and GPS under other names, no compass, no thruster log, no /tf_static,
# recorded far from the estimators' datum. Only the `inputs` section and the stages the bag
# cannot feed differ from launch_files/config/headless.yaml; every key is still required.
# rosrun asv_headless process_bag --config $(rospack find launch_files)/config/examples/husky_parking_lot.yaml \
#   --input husky_parking_lot_gps_imu.bag --output husky
filters: [ic, mb3d, mbcf]          # estimators to run side by side (default: all three)
pose_source: mbcf                  # filter whose poses assemble the laser, prior the map and make /tf (default mbcf)
estimator_configs:
  ic: ""                           # [path] IC YAML (default: asv_estimation/config/ic.yaml)
  mb3d: ""                         # [path] MB3D YAML (default: asv_estimation/config/mb3d.yaml)
  mbcf: ""                         # [path] MBCF YAML (default: asv_estimation/config/mbcf.yaml)
laser:
  enabled: false                   # assemble the nodding laser into sweeps (default true)
  config: ""                       # [path] assembler YAML (default: asv_laser_assembler/config/assembler.yaml)
  scan_pose_margin_s: 0.05         # [s] a scan is assembled once poses reach this far past its last beam (default 0.05)
map:
  enabled: false                   # ICP + dynamic probability on every sweep (default true; needs the laser)
  config: ""                       # [path] map YAML (default: asv_map_maintenance/config/map_maintenance.yaml)
  feedback: false                  # estimators with a map-offset state (mb3d, mbcf) fuse accepted registrations as map fixes, anchored by <previous map>.anchor.yaml (default false: no gain on the demo, see docs/results.md)
evaluation:
  truth: none                      # odometry (/ground_truth/odometry) | prism (/ground_truth/prism) | none (default odometry)
  prism_lever_arm: [0.0, 0.0, 1.16]  # [m] prism in base_link, used with truth: prism (default [0, 0, 1.16])
  discontinuity_period_s: 0.0      # [s] common grid for Eq. 7-9; 0 = each filter's own samples (default 0)
  compare_without_map: true        # also run each map-fed filter without map fixes, as "<name>_own" (trajectories and evaluation only) (default true)
output:
  write_bag: true                  # write <output>/output.bag (odometry, TF, sweeps, corrected poses) (default true)
  bag_sweeps: true                 # include the sweeps (PointCloud2) in output.bag (default true)
inputs:                            # what the bag holds: any vessel's bag is processed by naming its topics here (see docs/running.md)
  imu: /imu/data                   # sensor_msgs/Imu, required (default /imu/data)
  gps: /fix                        # sensor_msgs/NavSatFix, required (default /gps/fix)
  compass: ""                      # asv_msgs/CompassHeading; "" = none (default /compass/heading)
  thrusters: ""                    # asv_msgs/ThrusterCommand; "" or absent from the bag: MB3D and MBCF estimate the thrust as an unknown force (default /thrusters/command)
  laser_scan: /laser/scan          # sensor_msgs/LaserScan, with laser.enabled (default /laser/scan)
  laser_encoder: /laser/encoder    # asv_msgs/EncoderAngle, with laser.enabled (default /laser/encoder)
  truth_odometry: /ground_truth/odometry  # nav_msgs/Odometry, with evaluation.truth odometry (default /ground_truth/odometry)
  truth_prism: /ground_truth/prism # geometry_msgs/PointStamped, with evaluation.truth prism (default /ground_truth/prism)
  tf_static: /tf_static            # tf2_msgs/TFMessage of the sensor mountings; may be absent when static_transforms mounts every sensor (default /tf_static)
  heading: auto                    # auto (the compass when the bag has it, else the IMU's orientation) | compass | imu_orientation (default auto)
  imu_heading_reference: gps_course  # yaw reference of the IMU's orientation: true_north (REP-103 ENU) | magnetic (declination of the estimator configs added) | gps_course (aligned once with the GPS course over ground while moving: an AHRS without north; current and leeway bias it) (default true_north)
  imu_heading_period_s: 0.1        # [s] at most one heading per this from the IMU's orientation: an AHRS yaw is correlated over seconds (default 0.1)
  datum: first_fix                 # config (world_frame of the estimator configs) | first_fix (local ENU at the bag's first fix, for a bag from another site) (default config)
  static_transforms:               # mountings for a bag without them, "parent child x y z yaw pitch roll" [m, rad] in static_transform_publisher's order; a frame also in the bag is refused (default [])
    - "base_link imu_link 0 -0.3 0.52 -1.5707963268 0 1.5707963268"  # the recording's README
    - "base_link gps 0 0 0 0 0 0"  # not given for the Husky: the antenna taken at base_link
