// Reference values computed independently with SciPy 1.10.1 (scipy.stats.mannwhitneyu,
// alternative='two-sided'; method='exact' or 'asymptotic' with use_continuity=True) and NumPy
// (numpy.quantile, linear interpolation).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "asv_evaluation/statistics.h"

using asv_evaluation::mannWhitneyU;
using asv_evaluation::quantile;
using asv_evaluation::summarize;

TEST(Quantile, MatchesNumpyLinearInterpolation) {
  const std::vector<double> v{3, 1, 4, 1, 5, 9, 2, 6};
  EXPECT_DOUBLE_EQ(quantile(v, 0.25), 1.75);
  EXPECT_DOUBLE_EQ(quantile(v, 0.5), 3.5);
  EXPECT_DOUBLE_EQ(quantile(v, 0.75), 5.25);
  EXPECT_DOUBLE_EQ(quantile(v, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(quantile(v, 1.0), 9.0);
  EXPECT_TRUE(std::isnan(quantile({}, 0.5)));
}

TEST(Summary, QuartilesMeanRms) {
  const auto s = summarize({3, 4});
  EXPECT_EQ(s.count, 2u);
  EXPECT_DOUBLE_EQ(s.median, 3.5);
  EXPECT_DOUBLE_EQ(s.mean, 3.5);
  EXPECT_DOUBLE_EQ(s.rms, std::sqrt(12.5));
  EXPECT_DOUBLE_EQ(s.max, 4.0);
  EXPECT_EQ(summarize({}).count, 0u);
}

TEST(MannWhitney, ExactSmallSampleMatchesScipy) {
  const auto r = mannWhitneyU({1.1, 2.3, 3.7, 4.2, 8.0}, {0.5, 1.9, 2.0, 2.2, 3.0, 3.3});
  EXPECT_TRUE(r.exact);
  EXPECT_DOUBLE_EQ(r.u_x, 23.0);
  EXPECT_DOUBLE_EQ(r.u_y, 7.0);
  EXPECT_NEAR(r.p_value, 0.17748917748917747, 1e-12);
}

TEST(MannWhitney, TiesUseCorrectedNormalApproximation) {
  const auto r = mannWhitneyU({1, 2, 2, 3, 3, 3, 4, 5, 5, 6}, {2, 3, 4, 4, 5, 6, 6, 7, 7, 8, 9});
  EXPECT_FALSE(r.exact);
  EXPECT_DOUBLE_EQ(r.u_x, 23.5);
  EXPECT_NEAR(r.p_value, 0.027640884214298913, 1e-12);
}

TEST(MannWhitney, LargeSamplesMatchScipy) {
  std::vector<double> x, y_close, y_shifted;
  for (int i = 0; i < 200; ++i) x.push_back((i * 37 % 101) / 10.0);
  for (int i = 0; i < 250; ++i) {
    y_close.push_back((i * 53 % 103) / 10.0 + 0.5);
    y_shifted.push_back((i * 53 % 103) / 10.0 + 2.0);
  }
  const auto close = mannWhitneyU(x, y_close);
  EXPECT_DOUBLE_EQ(close.u_x, 22573.5);
  EXPECT_NEAR(close.p_value, 0.07675794026468485, 1e-10);
  const auto shifted = mannWhitneyU(x, y_shifted);
  EXPECT_DOUBLE_EQ(shifted.u_x, 16163.5);
  EXPECT_NEAR(shifted.p_value / 1.1483728834547498e-10, 1.0, 1e-6);
  EXPECT_LT(shifted.p_value, 0.001);  // the paper's significance threshold
}

TEST(MannWhitney, SymmetricAndDegenerateCases) {
  const std::vector<double> a{1.0, 5.0, 2.0, 8.0}, b{3.0, 4.0, 9.0};
  EXPECT_DOUBLE_EQ(mannWhitneyU(a, b).p_value, mannWhitneyU(b, a).p_value);
  EXPECT_DOUBLE_EQ(mannWhitneyU({}, b).p_value, 1.0);
  const std::vector<double> same(50, 2.0);
  EXPECT_DOUBLE_EQ(mannWhitneyU(same, same).p_value, 1.0);
}
