# Configuration of the headless bag processor (rosrun asv_headless process_bag). Every key is
# required; unknown keys stop start-up naming them. Paths "" mean the package's shipped default.
filters: [ic, mb3d, mbcf]          # estimators to run side by side (default: all three)
pose_source: mbcf                  # filter whose poses assemble the laser, prior the map and make /tf (default mbcf)
estimator_configs:
  ic: ""                           # [path] IC YAML (default: asv_estimation/config/ic.yaml)
  mb3d: ""                         # [path] MB3D YAML (default: asv_estimation/config/mb3d.yaml)
  mbcf: ""                         # [path] MBCF YAML (default: asv_estimation/config/mbcf.yaml)
laser:
  enabled: true                    # assemble the nodding laser into sweeps (default true)
  config: ""                       # [path] assembler YAML (default: asv_laser_assembler/config/assembler.yaml)
  scan_pose_margin_s: 0.05         # [s] a scan is assembled once poses reach this far past its last beam (default 0.05)
map:
  enabled: true                    # ICP + dynamic probability on every sweep (default true; needs the laser)
  config: ""                       # [path] map YAML (default: asv_map_maintenance/config/map_maintenance.yaml)
  feedback: false                  # estimators with a map-offset state (mb3d, mbcf) fuse accepted registrations as map fixes, anchored by <previous map>.anchor.yaml (default false: no gain on the demo, see docs/results.md)
evaluation:
  truth: odometry                  # odometry (/ground_truth/odometry) | prism (/ground_truth/prism) | none (default odometry)
  prism_lever_arm: [0.0, 0.0, 1.16]  # [m] prism in base_link, used with truth: prism (default [0, 0, 1.16])
  discontinuity_period_s: 0.0      # [s] common grid for Eq. 7-9; 0 = each filter's own samples (default 0)
  compare_without_map: true        # also run each map-fed filter without map fixes, as "<name>_own" (trajectories and evaluation only) (default true)
output:
  write_bag: true                  # write <output>/output.bag (odometry, TF, sweeps, corrected poses) (default true)
  bag_sweeps: true                 # include the sweeps (PointCloud2) in output.bag (default true)
