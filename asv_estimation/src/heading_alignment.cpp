#include "asv_estimation/heading_alignment.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace asv_estimation {

namespace {

double wrap(double a) {
  return std::remainder(a, 2.0 * M_PI);
}

double median(std::vector<double> v) {
  const std::size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + mid, v.end());
  return v[mid];
}

}  // namespace

HeadingAlignment alignYawWithGpsCourse(const std::vector<TimedPosition>& fixes,
                                       const std::vector<TimedYaw>& yaw,
                                       const HeadingAlignmentParams& params) {
  HeadingAlignment result;
  std::vector<double> offsets;
  auto stdOf = [&](const TimedPosition& p) {
    return p.std_m > 0.0 ? p.std_m : params.unknown_fix_std_m;
  };
  for (std::size_t k = 0; k < fixes.size(); ++k) {
    // The first fix far enough from fix k, within the span.
    std::size_t j = k + 1;
    for (; j < fixes.size() && fixes[j].t <= fixes[k].t + params.max_chord_s; ++j) {
      const double noise = std::hypot(stdOf(fixes[k]), stdOf(fixes[j]));
      const double needed = std::max(params.min_chord_m, params.chord_noise_factor * noise);
      if ((fixes[j].east_north - fixes[k].east_north).norm() >= needed) break;
    }
    if (j >= fixes.size() || fixes[j].t > fixes[k].t + params.max_chord_s) continue;
    const Eigen::Vector2d chord = fixes[j].east_north - fixes[k].east_north;
    const double t_mid = 0.5 * (fixes[k].t + fixes[j].t);
    const auto it = std::lower_bound(yaw.begin(), yaw.end(), t_mid,
                                     [](const TimedYaw& s, double t) { return s.t < t; });
    if (it == yaw.end() || it->t - t_mid > params.max_chord_s || !std::isfinite(it->yaw)) continue;
    offsets.push_back(wrap(std::atan2(chord.y(), chord.x()) - it->yaw));
  }
  result.chords = offsets.size();
  if (offsets.size() < params.min_chords) {
    std::ostringstream why;
    why << "only " << offsets.size() << " GPS chords longer than " << params.chord_noise_factor
        << " times their noise within " << params.max_chord_s << " s, with a yaw sample ("
        << params.min_chords
        << " needed): the record does not move enough to align the yaw with the course";
    result.error = why.str();
    return result;
  }
  // Unwrapped around the circular mean, the chords' offsets are a line: their median is robust
  // to the turns and stops whose chords point anywhere.
  double s = 0.0, c = 0.0;
  for (double a : offsets) s += std::sin(a), c += std::cos(a);
  const double mean = std::atan2(s, c);
  for (double& a : offsets) a = mean + wrap(a - mean);
  const double offset = median(offsets);
  std::vector<double> deviation;
  for (double a : offsets) deviation.push_back(std::abs(a - offset));
  result.offset_rad = wrap(offset);
  result.spread_rad = median(deviation);
  result.ok = true;
  return result;
}

}  // namespace asv_estimation
