// Sensor models: ideal IMU physics against hand-computed values, and long-run noise statistics
// against the densities and standard deviations of the scenario.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "asv_simulation/sensor_models.h"
#include "test_helpers.h"

using namespace asv_simulation;

namespace {

TruthSnapshot restingTruth(const Eigen::Quaterniond& orientation = Eigen::Quaterniond::Identity()) {
  TruthSnapshot t;
  t.state.orientation_map_base = orientation;
  t.gravity_mps2 = 9.81;
  return t;
}

double variance(const std::vector<double>& x) {
  double mean = 0.0;
  for (double v : x) mean += v;
  mean /= x.size();
  double s = 0.0;
  for (double v : x) s += (v - mean) * (v - mean);
  return s / (x.size() - 1);
}

// Allan-type estimates from one axis sampled at `rate` [Hz]: white-noise density from the
// first differences, random-walk density from differences of consecutive block means.
void estimateNoise(const std::vector<double>& x, double rate, double block_s, double* white_density,
                   double* walk_density) {
  std::vector<double> diffs;
  for (std::size_t i = 1; i < x.size(); ++i) diffs.push_back(x[i] - x[i - 1]);
  const double white_var = variance(diffs) / 2.0;  // the walk adds K^2/rate, negligible here
  *white_density = std::sqrt(white_var / rate);
  const std::size_t block = static_cast<std::size_t>(block_s * rate);
  std::vector<double> means;
  for (std::size_t start = 0; start + block <= x.size(); start += block) {
    double m = 0.0;
    for (std::size_t i = start; i < start + block; ++i) m += x[i];
    means.push_back(m / block);
  }
  double d2 = 0.0;
  for (std::size_t i = 1; i < means.size(); ++i)
    d2 += (means[i] - means[i - 1]) * (means[i] - means[i - 1]);
  d2 /= (means.size() - 1);
  // E[(mean_{k+1} - mean_k)^2] = 2 N^2 / tau + 2 K^2 tau / 3 (Allan variance of white + walk).
  const double walk_var =
      (d2 - 2.0 * (*white_density) * (*white_density) / block_s) * 3.0 / (2.0 * block_s);
  *walk_density = std::sqrt(std::max(0.0, walk_var));
}

}  // namespace

TEST(Imu, AtRestMeasuresGravityReactionUpAndNoRotation) {
  StaticTransform mount;
  mount.translation_m = Eigen::Vector3d(0.3, 0.1, 0.15);
  mount.rotation =
      Eigen::Quaterniond(Eigen::AngleAxisd(frames::kPi / 2.0, Eigen::Vector3d::UnitZ()));
  Eigen::Vector3d gyro, accel;
  ImuModel::idealMeasurement(restingTruth(), mount, &gyro, &accel);
  EXPECT_NEAR((accel - Eigen::Vector3d(0, 0, 9.81)).norm(), 0.0, 1e-12);  // REP-145: +g up
  EXPECT_NEAR(gyro.norm(), 0.0, 1e-12);
  // Rolled by +10 deg, the reaction leans towards +y of the body (left side up): f_y = g sin.
  const double roll = 10.0 * frames::kPi / 180.0;
  mount.rotation = Eigen::Quaterniond::Identity();
  ImuModel::idealMeasurement(restingTruth(frames::quaternionFromEulerZyx(roll, 0, 0)), mount, &gyro,
                             &accel);
  EXPECT_NEAR(accel.y(), 9.81 * std::sin(roll), 1e-12);
  EXPECT_NEAR(accel.z(), 9.81 * std::cos(roll), 1e-12);
}

TEST(Imu, LeverArmAddsCentripetalAndTangentialAcceleration) {
  TruthSnapshot truth = restingTruth();
  truth.state.angular_velocity_base_radps = Eigen::Vector3d(0, 0, 0.5);      // [rad/s]
  truth.rate.angular_acceleration_base_radps2 = Eigen::Vector3d(0, 0, 1.0);  // [rad/s^2]
  StaticTransform mount;
  mount.translation_m = Eigen::Vector3d(1.0, 0.0, 0.0);
  // IMU turned by +90 deg yaw: its x axis is base_link +y, its y axis base_link -x.
  mount.rotation =
      Eigen::Quaterniond(Eigen::AngleAxisd(frames::kPi / 2.0, Eigen::Vector3d::UnitZ()));
  Eigen::Vector3d gyro, accel;
  ImuModel::idealMeasurement(truth, mount, &gyro, &accel);
  // base_link: centripetal -w^2 r = (-0.25, 0, 0), tangential alpha x r = (0, 1, 0), +g up.
  EXPECT_NEAR(accel.x(), 1.0, 1e-12);   // = base +y
  EXPECT_NEAR(accel.y(), 0.25, 1e-12);  // = base -x
  EXPECT_NEAR(accel.z(), 9.81, 1e-12);
  EXPECT_NEAR((gyro - Eigen::Vector3d(0, 0, 0.5)).norm(), 0.0, 1e-12);
}

TEST(Imu, WhiteNoiseAndBiasRandomWalkMatchTheScenarioWithinTenPercent) {
  ImuParameters p = test_support::loadShipped("windy_waves.yaml").imu;
  p.clock.stamp_jitter_std_s = 0.0;
  ImuModel imu(p, 11);
  struct Collect : SampleSink {
    void onImu(const ImuSample& s) override { samples.push_back(s); }
    std::vector<ImuSample> samples;
  } sink;
  const TruthSnapshot truth0 = restingTruth();
  const long n = 2000000;  // 20000 s at 100 Hz
  TruthSnapshot truth = truth0;
  for (long i = 0; i < n; ++i) {
    truth.time_s = i / p.clock.rate_hz;
    imu.poll(truth, &sink);
  }
  ASSERT_EQ(sink.samples.size(), static_cast<std::size_t>(n));
  double gyro_white = 0, gyro_walk = 0, accel_white = 0, accel_walk = 0;
  for (int axis = 0; axis < 3; ++axis) {
    std::vector<double> g, a;
    for (const ImuSample& s : sink.samples) {
      g.push_back(s.angular_velocity_radps(axis));
      a.push_back(s.specific_force_mps2(axis));
    }
    double w = 0, k = 0;
    estimateNoise(g, p.clock.rate_hz, 50.0, &w, &k);
    gyro_white += w / 3;
    gyro_walk += k / 3;
    estimateNoise(a, p.clock.rate_hz, 50.0, &w, &k);
    accel_white += w / 3;
    accel_walk += k / 3;
  }
  std::printf(
      "gyro N %.3g (cfg %.3g) K %.3g (cfg %.3g); accel N %.3g (cfg %.3g) K %.3g (cfg %.3g)\n",
      gyro_white, p.gyro_noise_density, gyro_walk, p.gyro_bias_random_walk, accel_white,
      p.accel_noise_density, accel_walk, p.accel_bias_random_walk);
  EXPECT_NEAR(gyro_white, p.gyro_noise_density, 0.1 * p.gyro_noise_density);
  EXPECT_NEAR(gyro_walk, p.gyro_bias_random_walk, 0.1 * p.gyro_bias_random_walk);
  EXPECT_NEAR(accel_white, p.accel_noise_density, 0.1 * p.accel_noise_density);
  EXPECT_NEAR(accel_walk, p.accel_bias_random_walk, 0.1 * p.accel_bias_random_walk);
  // Gravity reaction survives the noise: the mean of z is g plus a bias of centimetres.
  double mean_z = 0.0;
  for (const ImuSample& s : sink.samples) mean_z += s.specific_force_mps2.z() / n;
  EXPECT_NEAR(mean_z, 9.81, 0.3);
}

TEST(Clock, StampsCarryOffsetAndJitterAndStayOrdered) {
  CompassParameters p = test_support::loadShipped("windy_waves.yaml").compass;
  p.clock.clock_offset_s = 0.05;
  p.clock.stamp_jitter_std_s = 0.002;
  CompassModel compass(p, 3);
  RecordingSink sink;
  TruthSnapshot truth = restingTruth();
  for (long i = 0; i < 200000; ++i) {  // 1000 s in 5 ms steps
    truth.time_s = i * 0.005;
    compass.poll(truth, &sink);
  }
  ASSERT_EQ(sink.compass.size(), 10000u);  // 10 Hz
  std::vector<double> jitter;
  for (std::size_t i = 0; i < sink.compass.size(); ++i) {
    const SampleTime& t = sink.compass[i].time;
    EXPECT_NEAR(t.true_time_s, 0.1 * i, 1e-9);
    jitter.push_back(t.stamp_s - t.true_time_s - 0.05);
    if (i > 0) {
      EXPECT_GT(t.stamp_s, sink.compass[i - 1].time.stamp_s);
    }
  }
  EXPECT_NEAR(std::sqrt(variance(jitter)), 0.002, 0.0002);
}

TEST(Compass, HeadingNoiseMatchesAndMeanIsTheTrueCompassHeading) {
  const CompassParameters p = test_support::loadShipped("windy_waves.yaml").compass;
  CompassModel compass(p, 5);
  RecordingSink sink;
  const double enu_yaw = 0.4;  // -> heading pi/2 - 0.4
  TruthSnapshot truth = restingTruth(frames::quaternionFromEulerZyx(0.02, -0.01, enu_yaw));
  for (long i = 0; i < 20000; ++i) {
    truth.time_s = i * 0.1;
    compass.poll(truth, &sink);
  }
  std::vector<double> error;
  for (const CompassSample& s : sink.compass)
    error.push_back(frames::wrapToPi(s.heading_rad - (frames::kPi / 2 - enu_yaw)));
  double mean = 0.0;
  for (double e : error) mean += e / error.size();
  EXPECT_NEAR(mean, p.bias_rad, 0.002);
  EXPECT_NEAR(std::sqrt(variance(error)), p.noise_std_rad, 0.1 * p.noise_std_rad);
  EXPECT_DOUBLE_EQ(sink.compass.front().variance_rad2, p.noise_std_rad * p.noise_std_rad);
}

TEST(Theodolite, PrismIsOneSixteenAboveTheCogWithTwoMillimetreNoise) {
  const TheodoliteParameters p = test_support::loadShipped("windy_waves.yaml").theodolite;
  TheodoliteModel theodolite(p, 9);
  RecordingSink sink;
  const double roll = 5.0 * frames::kPi / 180.0;
  TruthSnapshot truth = restingTruth(frames::quaternionFromEulerZyx(roll, 0, 0));
  truth.state.position_map_m = Eigen::Vector3d(10, 20, -0.1);
  for (long i = 0; i < 20000; ++i) {
    truth.time_s = i * 0.1;
    theodolite.poll(truth, &sink);
  }
  std::vector<double> ex, ey, ez;
  // Rolled 5 deg, a prism 1.16 m up sits 1.16 sin(5 deg) = 0.101 m to starboard (paper: ~0.1 m).
  const Eigen::Vector3d expected(10.0, 20.0 - 1.16 * std::sin(roll), -0.1 + 1.16 * std::cos(roll));
  for (const PrismSample& s : sink.prism) {
    ex.push_back(s.position_map_m.x() - expected.x());
    ey.push_back(s.position_map_m.y() - expected.y());
    ez.push_back(s.position_map_m.z() - expected.z());
  }
  for (const auto* e : {&ex, &ey, &ez}) {
    double mean = 0.0;
    for (double v : *e) mean += v / e->size();
    EXPECT_NEAR(mean, 0.0, 1e-4);
    EXPECT_NEAR(std::sqrt(variance(*e)), 0.002, 0.0002);
  }
}

TEST(Gps, WhiteNoiseLevelMatchesWhenOtherErrorsAreOff) {
  GpsParameters p = test_support::loadShipped("windy_waves.yaml").gps;
  p.offset_horizontal_std_m = p.offset_vertical_std_m = 0.0;
  p.step_mean_interval_s = 0.0;
  p.step_horizontal_std_m = p.step_vertical_std_m = 0.0;
  p.multipath_probability = 0.0;
  p.dropout_mean_interval_s = 0.0;
  GpsErrorModel errors(p, 4);
  std::vector<double> ex, ez;
  bool available = false;
  for (long i = 0; i < 50000; ++i) {
    const Eigen::Vector3d e = errors.next(i * 0.2, &available);
    ASSERT_TRUE(available);
    ex.push_back(e.x());
    ez.push_back(e.z());
  }
  EXPECT_NEAR(std::sqrt(variance(ex)), p.white_horizontal_std_m, 0.1 * p.white_horizontal_std_m);
  EXPECT_NEAR(std::sqrt(variance(ez)), p.white_vertical_std_m, 0.1 * p.white_vertical_std_m);
}

TEST(Gps, ErrorIsNonGaussianWithMetreOffsetsStepsOutliersAndDropouts) {
  const GpsParameters p = test_support::loadShipped("windy_waves.yaml").gps;
  GpsErrorModel errors(p, 8);
  const double period = 1.0 / p.clock.rate_hz;
  const long n = static_cast<long>(6 * 3600 / period);  // six hours of fixes
  std::vector<double> time, ex, ey;
  long missing = 0;
  for (long i = 0; i < n; ++i) {
    bool available = false;
    const Eigen::Vector3d e = errors.next(i * period, &available);
    if (!available) {
      ++missing;
      continue;
    }
    time.push_back(i * period);
    ex.push_back(e.x());
    ey.push_back(e.y());
  }
  // Mean horizontal error: Rayleigh mean sigma sqrt(pi/2) of the per-axis sum of the processes.
  const double sigma = std::sqrt(p.white_horizontal_std_m * p.white_horizontal_std_m +
                                 p.offset_horizontal_std_m * p.offset_horizontal_std_m +
                                 p.step_horizontal_std_m * p.step_horizontal_std_m);
  double mean_error = 0.0;
  for (std::size_t i = 0; i < ex.size(); ++i) mean_error += std::hypot(ex[i], ey[i]) / ex.size();
  std::printf(
      "GPS: mean horizontal error %.2f m (expected %.2f m, paper 1.9 m), %zu steps, %ld outliers, "
      "%.2f%% missing\n",
      mean_error, sigma * std::sqrt(frames::kPi / 2), errors.stepTimes().size(),
      errors.multipathCount(), 100.0 * missing / n);
  EXPECT_NEAR(mean_error, sigma * std::sqrt(frames::kPi / 2.0), 0.2 * sigma);
  EXPECT_GT(mean_error, 1.5);
  EXPECT_LT(mean_error, 2.4);

  // Not white: 60 s window means are metres away from zero most of the time.
  const std::size_t window = static_cast<std::size_t>(60.0 * p.clock.rate_hz);
  int windows = 0, biased = 0;
  for (std::size_t start = 0; start + window <= ex.size(); start += window) {
    double mx = 0, my = 0;
    for (std::size_t i = start; i < start + window; ++i) {
      mx += ex[i] / window;
      my += ey[i] / window;
    }
    ++windows;
    if (std::hypot(mx, my) > 1.0) ++biased;
  }
  EXPECT_GT(biased, windows / 2);

  // Steps: the median error jumps across each constellation change by the step drawn there.
  const std::vector<double>& steps = errors.stepTimes();
  EXPECT_NEAR(static_cast<double>(steps.size()), 6 * 3600 / p.step_mean_interval_s,
              4.0 * std::sqrt(6 * 3600 / p.step_mean_interval_s));
  int visible = 0;
  for (double t_step : steps) {
    auto median_in = [&](double t0, double t1, const std::vector<double>& e) {
      std::vector<double> v;
      for (std::size_t i = 0; i < time.size(); ++i) {
        if (time[i] >= t0 && time[i] < t1) v.push_back(e[i]);
      }
      if (v.empty()) return 0.0;
      std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
      return v[v.size() / 2];
    };
    const double jump =
        std::hypot(median_in(t_step, t_step + 3, ex) - median_in(t_step - 3, t_step, ex),
                   median_in(t_step, t_step + 3, ey) - median_in(t_step - 3, t_step, ey));
    if (jump > 0.5) ++visible;
  }
  EXPECT_GT(visible, static_cast<int>(steps.size()) / 2);

  // Outliers and dropouts happen at the configured rates.
  const double fixes = static_cast<double>(n - missing);
  EXPECT_NEAR(errors.multipathCount() / fixes, p.multipath_probability,
              0.3 * p.multipath_probability);
  const double expected_missing =
      p.dropout_mean_duration_s / (p.dropout_mean_interval_s + p.dropout_mean_duration_s);
  EXPECT_NEAR(static_cast<double>(missing) / n, expected_missing, 0.5 * expected_missing);
}

TEST(Gps, FixAtTheDatumIsTheDatumAndReportsItsCovariance) {
  GpsParameters p = test_support::loadShipped("windy_waves.yaml").gps;
  p.white_horizontal_std_m = p.white_vertical_std_m = 0.0;
  p.offset_horizontal_std_m = p.offset_vertical_std_m = 0.0;
  p.step_mean_interval_s = 0.0;
  p.step_horizontal_std_m = p.step_vertical_std_m = 0.0;
  p.multipath_probability = 0.0;
  p.dropout_mean_interval_s = 0.0;
  p.mount.translation_m.setZero();
  GpsModel gps(p, 1);
  RecordingSink sink;
  TruthSnapshot truth = restingTruth();
  truth.state.position_map_m = Eigen::Vector3d(0.0, 111.2, 0.0);  // ~111.2 m north of the datum
  gps.poll(truth, &sink);
  ASSERT_EQ(sink.gps.size(), 1u);
  // One arc-minute of latitude is about 1852 m; 111.2 m is ~0.001 deg at 47 deg N.
  EXPECT_NEAR(sink.gps[0].latitude_deg - p.datum_latitude_deg, 111.2 / 111180.0, 2e-6);
  EXPECT_NEAR(sink.gps[0].longitude_deg, p.datum_longitude_deg, 1e-9);
  EXPECT_NEAR(sink.gps[0].altitude_m, p.datum_height_m, 0.01);
  EXPECT_DOUBLE_EQ(sink.gps[0].position_variance_enu_m2.x(),
                   p.reported_horizontal_std_m * p.reported_horizontal_std_m);
}

TEST(Imu, TurnOnBiasSpreadMatchesTheScenario) {
  const ImuParameters p = test_support::loadShipped("windy_waves.yaml").imu;
  std::vector<double> gyro, accel;
  for (std::uint64_t seed = 0; seed < 3000; ++seed) {
    const ImuModel imu(p, seed);
    for (int axis = 0; axis < 3; ++axis) {
      gyro.push_back(imu.gyroBias()(axis));
      accel.push_back(imu.accelBias()(axis));
    }
  }
  EXPECT_NEAR(std::sqrt(variance(gyro)), p.gyro_turn_on_bias_std, 0.1 * p.gyro_turn_on_bias_std);
  EXPECT_NEAR(std::sqrt(variance(accel)), p.accel_turn_on_bias_std, 0.1 * p.accel_turn_on_bias_std);
}

TEST(Wind, MeanSpeedAndGustLevelMatchTheScenario) {
  const WindParameters p = test_support::loadShipped("windy_waves.yaml").wind;
  WindModel wind(p, 21);
  std::vector<double> speed, direction;
  for (long i = 0; i < 720000; ++i) {  // 2 h in 10 ms steps
    wind.advance(0.01);
    const Eigen::Vector3d v = wind.velocityMap();
    speed.push_back(v.head<2>().norm());
    direction.push_back(std::atan2(v.y(), v.x()));
  }
  double mean_speed = 0.0, mean_direction = 0.0;
  for (std::size_t i = 0; i < speed.size(); ++i) {
    mean_speed += speed[i] / speed.size();
    mean_direction += direction[i] / direction.size();
  }
  EXPECT_NEAR(mean_speed, p.mean_speed_mps, 0.1 * p.mean_speed_mps);
  EXPECT_NEAR(std::sqrt(variance(speed)), p.gust_speed_std_mps, 0.1 * p.gust_speed_std_mps);
  EXPECT_NEAR(mean_direction, p.direction_to_rad, 0.05);
}
