# Calibration of the static tilting stand of tilting_hokuyo_room_240.bag (see
# ../../shared/data/real/README.md): the servo tilts the scan plane DOWN about the scanner's y axis
# as stepAngle [deg] grows, and the laser sits 0.08 m from the tilt axis along its own z.
# stepAngle is fed unchanged as the "encoder", so encoder_scale converts degrees to radians.
calibration:
  base_to_mount:
    translation: [0.0, 0.0, 0.0]   # [m] static stand: base = mount = stand frame
    rpy: [0.0, 0.0, 0.0]           # [rad]
  nod_axis_in_mount: [0.0, 1.0, 0.0]   # [-] +y: a positive angle tilts the scan plane down
  encoder_zero: 0.0                # [deg] (encoder units) scan plane horizontal at stepAngle 0
  encoder_scale: 0.017453292519943295  # [rad/deg]
  encoder_time_offset: 0.0         # [s] stepAngle is stamped with the scan
  axis_to_laser:
    translation: [0.0, 0.0, 0.08]  # [m] laser 0.08 m from the tilt axis
    rpy: [0.0, 0.0, 0.0]           # [rad]
scan:
  max_duration: 0.1      # [s] 681 beams x 97.7 us = 66.4 ms per scan
  range_min: 0.02        # [m] URG limits
  range_max: 5.6         # [m]
  no_return_rays: true   # REP-117 +Inf beams kept as free-space rays (default true)
encoder:
  max_gap: 0.1           # [s] two samples per scan (first and last beam), scans 0.1 s apart
  stall_timeout: 0.5     # [s] the servo steps every 0.1 s
  stall_tolerance: 1.0e-4  # [encoder units = deg here]
  max_rate: 10.0         # [rad/s] of nod angle; the servo turns 0.075 deg per 0.1 s
pose:
  max_gap: 0.05          # [s] the static pose is sampled every 10 ms
sweep:
  mode: half             # 0.08 -> 60 deg, then part of the way back: two half sweeps
  reversal_hysteresis: 0.0087  # [rad] of nod angle (0.5 deg = about 7 servo steps)
  min_points: 100        # [-]
  max_gap: 1.0           # [s] no beam with an encoder angle for this long closes the sweep
  max_duration: 120.0    # [s] the servo takes about 90 s for its one slow stroke
