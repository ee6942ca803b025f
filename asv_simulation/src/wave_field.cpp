#include "asv_simulation/wave_field.h"

#include <cmath>
#include <complex>
#include <stdexcept>

#include "asv_simulation/frames.h"

namespace asv_simulation {
namespace {

// JONSWAP shape without its scale: the scale is fixed afterwards so that the drawn components
// reproduce Hs exactly (a discrete sum never matches the closed-form alpha).
double jonswapShape(double omega, double omega_peak, double gamma, double gravity) {
  const double sigma = omega <= omega_peak ? 0.07 : 0.09;
  const double r =
      std::exp(-std::pow(omega - omega_peak, 2) / (2.0 * sigma * sigma * omega_peak * omega_peak));
  return gravity * gravity * std::pow(omega, -5.0) *
         std::exp(-1.25 * std::pow(omega_peak / omega, 4.0)) * std::pow(gamma, r);
}

}  // namespace

WaveField::WaveField(const WaveParameters& p, Rng* rng) {
  if (!p.enabled || p.significant_height_m <= 0.0) return;
  if (p.peak_period_s <= 0.0 || p.frequency_count < 1 || p.direction_count < 1 ||
      !(p.min_frequency_factor > 0.0 && p.max_frequency_factor > p.min_frequency_factor)) {
    throw std::invalid_argument("WaveField: invalid wave parameters");
  }
  const double omega_peak = 2.0 * frames::kPi / p.peak_period_s;
  const double omega_low = p.min_frequency_factor * omega_peak;
  const double bin_width =
      (p.max_frequency_factor - p.min_frequency_factor) * omega_peak / p.frequency_count;
  // Directional bins over +-90 deg around the mean direction, weighted by cos^2s(delta / 2).
  std::vector<double> direction_rad, direction_weight;
  double weight_sum = 0.0;
  for (int j = 0; j < p.direction_count; ++j) {
    const double delta = p.direction_count == 1
                             ? 0.0
                             : -frames::kPi / 2.0 + frames::kPi * (j + 0.5) / p.direction_count;
    const double w = std::pow(std::cos(delta / 2.0), 2.0 * p.spreading_exponent);
    direction_rad.push_back(p.direction_to_rad + delta);
    direction_weight.push_back(w);
    weight_sum += w;
  }
  double variance_m2 = 0.0;
  for (int i = 0; i < p.frequency_count; ++i) {
    for (int j = 0; j < p.direction_count; ++j) {
      // Every component gets its own random frequency inside its bin: the record does not
      // repeat, and no two components share a frequency, so the time-averaged variance at any
      // point is exactly the sum of a^2 / 2 (equal frequencies would beat into one sinusoid).
      const double omega = omega_low + bin_width * (i + rng->uniform(0.05, 0.95));
      const double spectral_density =
          jonswapShape(omega, omega_peak, p.peak_enhancement, p.gravity_mps2);
      const double amplitude =
          std::sqrt(2.0 * spectral_density * bin_width * direction_weight[j] / weight_sum);
      const double k = omega * omega / p.gravity_mps2;  // deep-water dispersion [rad/m]
      amplitude_m_.push_back(amplitude);
      angular_frequency_radps_.push_back(omega);
      wavenumber_east_radpm_.push_back(k * std::cos(direction_rad[j]));
      wavenumber_north_radpm_.push_back(k * std::sin(direction_rad[j]));
      phase_rad_.push_back(rng->uniform(0.0, 2.0 * frames::kPi));
      variance_m2 += 0.5 * amplitude * amplitude;
    }
  }
  const double scale = p.significant_height_m / (4.0 * std::sqrt(variance_m2));
  for (double& a : amplitude_m_) a *= scale;
}

double WaveField::elevation(double x_east_m, double y_north_m, double time_s) const {
  double eta = 0.0;
  for (std::size_t c = 0; c < amplitude_m_.size(); ++c) {
    eta += amplitude_m_[c] *
           std::cos(wavenumber_east_radpm_[c] * x_east_m + wavenumber_north_radpm_[c] * y_north_m -
                    angular_frequency_radps_[c] * time_s + phase_rad_[c]);
  }
  return eta;
}

void WaveField::sampleGrid(double time_s, const Eigen::Vector2d& origin,
                           const Eigen::Vector2d& step_i, const Eigen::Vector2d& step_j,
                           int count_i, int count_j,
                           std::vector<WaterSurfaceSample>* samples) const {
  const std::size_t n = static_cast<std::size_t>(count_i) * static_cast<std::size_t>(count_j);
  samples->assign(n, WaterSurfaceSample());
  for (int i = 0; i < count_i; ++i) {
    for (int j = 0; j < count_j; ++j) {
      (*samples)[i * count_j + j].position_map_m = origin + i * step_i + j * step_j;
    }
  }
  for (std::size_t c = 0; c < amplitude_m_.size(); ++c) {
    const double kx = wavenumber_east_radpm_[c], ky = wavenumber_north_radpm_[c];
    const double a = amplitude_m_[c], omega = angular_frequency_radps_[c];
    const double phase0 = kx * origin.x() + ky * origin.y() - omega * time_s + phase_rad_[c];
    const std::complex<double> rotation_i = std::polar(1.0, kx * step_i.x() + ky * step_i.y());
    const std::complex<double> rotation_j = std::polar(1.0, kx * step_j.x() + ky * step_j.y());
    std::complex<double> row = std::polar(1.0, phase0);
    for (int i = 0; i < count_i; ++i) {
      std::complex<double> z = row;
      for (int j = 0; j < count_j; ++j) {
        // eta = a cos(psi); d/dt = a omega sin(psi); d/dx = -a kx sin(psi).
        WaterSurfaceSample& s = (*samples)[i * count_j + j];
        s.elevation_m += a * z.real();
        s.elevation_rate_mps += a * omega * z.imag();
        s.slope.x() -= a * kx * z.imag();
        s.slope.y() -= a * ky * z.imag();
        z *= rotation_j;
      }
      row *= rotation_i;
    }
  }
}

double WaveField::significantHeight() const {
  double variance = 0.0;
  for (double a : amplitude_m_) variance += 0.5 * a * a;
  return 4.0 * std::sqrt(variance);
}

}  // namespace asv_simulation
