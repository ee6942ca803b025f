# TEST ONLY: calibration of the analytic scene in test/analytic_scene.h (sceneCalibration()),
# used by the nodelet rostest. Same keys as config/assembler.yaml; units in brackets.
#
# Beam model: p_fixed = T_fixed_base(t) * T_base_mount * R_axis(scale * (encoder(t + time_offset) - zero))
#                       * T_axis_laser * (r cos a, r sin a, 0)

calibration:
  # T_base_mount, used only when ros.mount_from_tf is false (the boat's /tf_static is authoritative).
  # Default: laser motor at the bow of the 2.5 m hull, 0.4 m above the centre of gravity.
  base_to_mount:
    translation: [1.2, 0.0, 0.4]   # [m] laser_mount origin in base_link (FLU)
    rpy: [0.0, 0.0, 0.0]           # [rad] roll, pitch, yaw (R = Rz(yaw) Ry(pitch) Rx(roll))
  # Nodding axis in laser_mount. laser_mount has y along the axis; asv_msgs/EncoderAngle says a
  # positive angle tilts the scan plane up, i.e. a right-handed rotation about -y. Default [0, -1, 0].
  nod_axis_in_mount: [0.0, -1.0, 0.0]   # [-] (normalised on load)
  encoder_zero: 0.02          # [rad] encoder reading at which the scan plane is the mount's x-y plane
  encoder_scale: 1.0         # [-] true nod angle per encoder unit (1 = encoder already in [rad])
  encoder_time_offset: 0.004   # [s] encoder clock minus laser clock (beam time t is looked up at t + offset)
  # T_axis_laser: Hokuyo scan frame relative to the nodding axis (at zero nod angle).
  axis_to_laser:
    translation: [0.03, 0.0, 0.06]   # [m] optical centre relative to the axis (0 = on the axis)
    rpy: [0.0, 0.0, 0.01]          # [rad] roll, pitch, yaw

scan:
  max_duration: 0.05   # [s] scans whose (n-1) * time_increment exceeds this are rejected (UTM-30LX: 18.8 ms)
  range_min: 0.1       # [m] beams below max(this, scan.range_min of the message) are dropped
  range_max: 30.0      # [m] beams above min(this, scan.range_max of the message) are dropped
  no_return_rays: true # REP-117 +Inf beams kept as free-space rays (default true)

encoder:
  max_gap: 0.05          # [s] beams between two encoder samples further apart than this are dropped
  stall_timeout: 0.5     # [s] encoder that has not moved by stall_tolerance for this long = stalled motor
  stall_tolerance: 1.0e-5  # [encoder units; rad for asv_msgs/EncoderAngle]
  # Beams between two samples implying a faster nod are dropped (counted): a spike, or a frozen
  # encoder catching up. The simulated nod peaks at 0.55 rad/s, one 4096-count step per 10 ms is 0.15.
  max_rate: 10.0         # [rad/s] of nod angle (scale * encoder units / s), default 10.0

pose:
  max_gap: 0.05   # [s] beams between two pose samples further apart than this are dropped (no pose)

sweep:
  mode: half                   # half: one cloud per up or down stroke; full: one per up+down nod (cut at the lowest point)
  reversal_hysteresis: 0.0087  # [rad] (0.5 deg) the nod angle must come back this far from its extremum to count as a reversal
  min_points: 100              # [-] sweeps with fewer points are dropped (counted)
  # A sweep in progress is closed (emitted if it has min_points) when no beam had an encoder angle
  # for this long (motor stall, encoder or scanner outage, time jump): no sweep stitches the
  # points before an outage to those after it.
  max_gap: 1.0                 # [s] default 1.0
  # A sweep in progress longer than this is closed (emitted) even without a reversal: a nod that
  # never reverses must not grow one cloud without end (a stroke lasts about 2 s).
  max_duration: 20.0           # [s] default 20.0

ros:
  fixed_frame: map            # frame of the output clouds
  base_frame: base_link       # vehicle body frame whose pose TF gives
  mount_frame: laser_mount    # nodding-axis frame
  mount_from_tf: true         # true: T_base_mount from TF base_frame -> mount_frame; false: calibration.base_to_mount
  tf_sample_period: 0.0025    # [s] TF is sampled this often over each scan; beams are interpolated in between
  tf_wait: 0.1                # [s] a scan is assembled once the clock is this far past its last beam (TF latency)
  buffer_duration: 5.0        # [s] encoder and pose samples and TF stamps older than this before the newest stamp of any stream (or the oldest waiting scan) are discarded, default 5.0
  max_stamp_lead: 1.0         # [s] scans, encoder samples and TF stamped further ahead of the clock are rejected (counted), default 1.0
  max_backward_jump: 1.0      # [s] stamps of a stream (or the clock) going back by more than this restart it (bag loop, clock reset), default 1.0
  diagnostics_period: 1.0     # [s] period of the diagnostic_msgs/DiagnosticArray on /diagnostics (counters), default 1.0
