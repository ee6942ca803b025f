// Yaw reference of an attitude sensor aligned with the GPS course over ground: for an AHRS whose
// orientation is not referenced to true north (no magnetometer, an uncalibrated one, or a driver
// with its own convention), the one offset that turns its yaw into ENU yaw.
//
// The course of a GPS chord (the displacement over `chord_window_s`) is the direction of travel.
// Over ground it differs from the heading by the drift angle (leeway, current, a vehicle's side
// slip), which changes sign with the direction of travel relative to wind and current; the
// circular median over the whole record therefore estimates the offset, but a compass with a
// known declination is better where there is one. The spread of the chord offsets is returned so
// that the caller can say how well the offset is known.
#pragma once

#include <Eigen/Core>

#include <cstddef>
#include <string>
#include <vector>

namespace asv_estimation {

struct TimedPosition {
  double t = 0.0;                                        // [s]
  Eigen::Vector2d east_north = Eigen::Vector2d::Zero();  // [m] ENU
  double std_m = 0.0;  // [m] per horizontal axis; <= 0: unknown (HeadingAlignmentParams)
};

struct TimedYaw {
  double t = 0.0;    // [s]
  double yaw = 0.0;  // [rad] ENU yaw (counter-clockwise from the reference's x axis)
};

/// A chord from fix k runs to the first fix that is far enough from it, within `max_chord_s`.
/// Far enough: `min_chord_m`, and `chord_noise_factor` times the chord's noise (the two fixes'
/// std combined), so that noise alone rarely makes a chord (at 4: 3e-4) and its course is good
/// to about 1/4 rad at worst. A slow vehicle gets longer chords, a turn blurs them: hence the cap.
struct HeadingAlignmentParams {
  double max_chord_s = 8.0;         // [s] longest span of one chord
  double min_chord_m = 1.0;         // [m]
  double chord_noise_factor = 4.0;  // [-]
  double unknown_fix_std_m = 2.5;   // [m] per axis for fixes without a covariance
  std::size_t min_chords = 20;      // fewer: the record does not move enough to align
};

struct HeadingAlignment {
  bool ok = false;
  double offset_rad = 0.0;  // yaw_enu = yaw_reference + offset, in (-pi, pi]
  double spread_rad = 0.0;  // median absolute deviation of the chords' offsets
  std::size_t chords = 0;
  std::string error;  // why it failed, when !ok
};

/// `fixes` and `yaw` sorted by time. The yaw at a chord's midpoint is the nearest sample after it.
HeadingAlignment alignYawWithGpsCourse(const std::vector<TimedPosition>& fixes,
                                       const std::vector<TimedYaw>& yaw,
                                       const HeadingAlignmentParams& params);

}  // namespace asv_estimation
