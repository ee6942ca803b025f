#include "asv_evaluation/statistics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <utility>

namespace asv_evaluation {

double quantile(std::vector<double> values, double p) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(values.begin(), values.end());
  const double position = std::min(1.0, std::max(0.0, p)) * static_cast<double>(values.size() - 1);
  const std::size_t lower = static_cast<std::size_t>(std::floor(position));
  const std::size_t upper = std::min(lower + 1, values.size() - 1);
  const double w = position - static_cast<double>(lower);
  return (1.0 - w) * values[lower] + w * values[upper];
}

Summary summarize(const std::vector<double>& values) {
  Summary s;
  s.count = values.size();
  if (values.empty()) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    s.q1 = s.median = s.q3 = s.mean = s.rms = s.max = nan;
    return s;
  }
  s.q1 = quantile(values, 0.25);
  s.median = quantile(values, 0.5);
  s.q3 = quantile(values, 0.75);
  double sum = 0.0, sum_sq = 0.0;
  for (double v : values) {
    sum += v;
    sum_sq += v * v;
  }
  s.mean = sum / static_cast<double>(values.size());
  s.rms = std::sqrt(sum_sq / static_cast<double>(values.size()));
  s.max = *std::max_element(values.begin(), values.end());
  return s;
}

namespace {

// Number of orderings of n_x x's and n_y y's giving each U value, by the recursion
// N(m, n, u) = N(m - 1, n, u - n) + N(m, n - 1, u); returned as probabilities.
std::vector<double> exactUDistribution(std::size_t n_x, std::size_t n_y) {
  const std::size_t u_max = n_x * n_y;
  // counts[m][n] is a vector over u; build row by row in m to keep memory at O(n_y * u_max).
  std::vector<std::vector<double>> previous(n_y + 1), current(n_y + 1);
  for (std::size_t n = 0; n <= n_y; ++n) previous[n] = {1.0};  // m = 0: U = 0 only
  for (std::size_t m = 1; m <= n_x; ++m) {
    current[0] = {1.0};  // n = 0: U = 0 only
    for (std::size_t n = 1; n <= n_y; ++n) {
      std::vector<double> dist(m * n + 1, 0.0);
      const std::vector<double>& a = previous[n];  // (m - 1, n), shifted by n
      for (std::size_t u = 0; u < a.size(); ++u) dist[u + n] += a[u];
      const std::vector<double>& b = current[n - 1];  // (m, n - 1)
      for (std::size_t u = 0; u < b.size(); ++u) dist[u] += b[u];
      current[n] = std::move(dist);
    }
    std::swap(previous, current);
  }
  std::vector<double> dist = previous[n_y];
  dist.resize(u_max + 1, 0.0);
  const double total = std::accumulate(dist.begin(), dist.end(), 0.0);
  for (double& d : dist) d /= total;
  return dist;
}

}  // namespace

MannWhitneyResult mannWhitneyU(const std::vector<double>& x, const std::vector<double>& y) {
  MannWhitneyResult r;
  const std::size_t n_x = x.size(), n_y = y.size();
  if (n_x == 0 || n_y == 0) return r;

  // Midranks of the pooled sample; tie groups feed the variance correction.
  std::vector<std::pair<double, bool>> pooled;  // value, belongs to x
  pooled.reserve(n_x + n_y);
  for (double v : x) pooled.emplace_back(v, true);
  for (double v : y) pooled.emplace_back(v, false);
  std::sort(pooled.begin(), pooled.end(),
            [](const std::pair<double, bool>& a, const std::pair<double, bool>& b) {
              return a.first < b.first;
            });
  const double n = static_cast<double>(n_x + n_y);
  double rank_sum_x = 0.0, tie_term = 0.0;
  bool has_ties = false;
  for (std::size_t i = 0; i < pooled.size();) {
    std::size_t j = i;
    while (j < pooled.size() && pooled[j].first == pooled[i].first) ++j;
    const double midrank = 0.5 * static_cast<double>(i + 1 + j);  // ranks i+1 .. j
    const double group = static_cast<double>(j - i);
    if (j - i > 1) has_ties = true;
    tie_term += group * group * group - group;
    for (std::size_t k = i; k < j; ++k)
      if (pooled[k].second) rank_sum_x += midrank;
    i = j;
  }
  const double nx = static_cast<double>(n_x), ny = static_cast<double>(n_y);
  r.u_x = rank_sum_x - nx * (nx + 1.0) / 2.0;
  r.u_y = nx * ny - r.u_x;
  const double u_big = std::max(r.u_x, r.u_y);

  if (!has_ties && n_x + n_y <= 40) {
    r.exact = true;
    const std::vector<double> dist = exactUDistribution(n_x, n_y);
    // Two-sided: twice the upper tail at the larger U, capped at 1 (the distribution is symmetric).
    const std::size_t u_index = static_cast<std::size_t>(std::llround(u_big));
    double upper_tail = 0.0;
    for (std::size_t u = u_index; u < dist.size(); ++u) upper_tail += dist[u];
    r.p_value = std::min(1.0, 2.0 * upper_tail);
    return r;
  }
  const double mean_u = nx * ny / 2.0;
  const double variance = nx * ny / 12.0 * ((n + 1.0) - tie_term / (n * (n - 1.0)));
  if (variance <= 0.0) {  // every value identical: no evidence of a difference
    r.p_value = 1.0;
    return r;
  }
  r.z = (u_big - mean_u - 0.5) / std::sqrt(variance);
  r.p_value = std::min(1.0, std::erfc(r.z / std::sqrt(2.0)));  // 2 * (1 - Phi(z))
  return r;
}

}  // namespace asv_evaluation
