// Irregular short-crested wave field: a fixed sum of sinusoids drawn from a JONSWAP spectrum
// with a cos^2s directional spread (deep water, linear theory).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "asv_simulation/random.h"

namespace asv_simulation {

struct WaveParameters {
  bool enabled = false;
  double significant_height_m = 0.0;  // Hs = 4 sqrt(m0) [m]
  double peak_period_s = 2.0;         // Tp [s]
  double peak_enhancement = 3.3;      // JONSWAP gamma [-]
  double direction_to_rad = 0.0;      // mean direction the waves travel toward, ENU from east [rad]
  double spreading_exponent = 2.0;    // s in cos^2s((theta - mean)/2) [-]
  int frequency_count = 16;           // spectral bins [-]
  int direction_count = 4;            // directional bins [-]
  double min_frequency_factor = 0.6;  // lowest bin edge / peak angular frequency [-]
  double max_frequency_factor = 2.5;  // highest bin edge / peak angular frequency [-]
  double gravity_mps2 = 9.81;
};

/// Water elevation, its time derivative and slope sampled on a grid of points; the vessel
/// model reads it for every RK4 stage of one step (see VesselDynamics).
struct WaterSurfaceSample {
  Eigen::Vector2d position_map_m = Eigen::Vector2d::Zero();  // where it was sampled (map, ENU)
  double elevation_m = 0.0;                                  // above the mean water level [m]
  double elevation_rate_mps = 0.0;                           // d/dt [m/s]
  Eigen::Vector2d slope = Eigen::Vector2d::Zero();           // d elevation / d(east, north) [-]
};

class WaveField {
 public:
  /// Draws the components once; `rng` fixes frequencies within bins and phases.
  WaveField(const WaveParameters& parameters, Rng* rng);

  double elevation(double x_east_m, double y_north_m, double time_s) const;
  /// Samples points origin + i * step_i + j * step_j for i < count_i, j < count_j (row-major
  /// in i). The phase of each component is affine in (i, j), so each point costs a complex
  /// multiply per component instead of a sine and a cosine.
  void sampleGrid(double time_s, const Eigen::Vector2d& origin_map_m,
                  const Eigen::Vector2d& step_i_map_m, const Eigen::Vector2d& step_j_map_m,
                  int count_i, int count_j, std::vector<WaterSurfaceSample>* samples) const;

  /// Hs of the drawn components (4 sqrt(sum a^2 / 2)) [m]; equals the configured Hs.
  double significantHeight() const;
  std::size_t componentCount() const { return amplitude_m_.size(); }
  bool enabled() const { return !amplitude_m_.empty(); }

 private:
  std::vector<double> amplitude_m_, angular_frequency_radps_, wavenumber_east_radpm_,
      wavenumber_north_radpm_, phase_rad_;
};

}  // namespace asv_simulation
