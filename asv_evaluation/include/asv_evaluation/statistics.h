// Summary statistics and the two-sided Mann-Whitney U test used to compare filters (the paper uses
// it with p < 0.001 as significance threshold).
#pragma once

#include <cstddef>
#include <vector>

namespace asv_evaluation {

struct Summary {
  std::size_t count = 0;
  double q1 = 0.0;  // first quartile
  double median = 0.0;
  double q3 = 0.0;  // third quartile
  double mean = 0.0;
  double rms = 0.0;
  double max = 0.0;
};

/// Quantile p in [0, 1] with linear interpolation between order statistics (Hyndman-Fan type 7,
/// numpy's default). `values` need not be sorted. Returns NaN for an empty input.
double quantile(std::vector<double> values, double p);

/// Quartiles, mean, RMS and maximum; count 0 (and NaN statistics) for an empty input.
Summary summarize(const std::vector<double>& values);

struct MannWhitneyResult {
  double u_x = 0.0;      // U statistic of the first sample: number of pairs with x > y (+0.5 ties)
  double u_y = 0.0;      // n_x * n_y - u_x
  double z = 0.0;        // standard score of the normal approximation (0 when exact)
  double p_value = 1.0;  // two-sided
  bool exact = false;    // exact null distribution (small samples without ties)
};

/// Two-sided Mann-Whitney U test of x against y. Small samples without ties (n_x + n_y <= 40) use
/// the exact null distribution; otherwise the normal approximation with tie correction and
/// continuity correction. Empty inputs give p = 1 (no evidence). NaNs must be removed beforehand.
MannWhitneyResult mannWhitneyU(const std::vector<double>& x, const std::vector<double>& y);

}  // namespace asv_evaluation
