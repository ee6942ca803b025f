// REP-103 conversions (frames.h), rotation helpers, thruster wrench and WGS84 -> world frames.
#include "asv_estimation/boat_model.h"
#include "asv_estimation/frames.h"
#include "asv_estimation/geodesy.h"
#include "asv_estimation/heading_alignment.h"
#include "asv_estimation/so3.h"

#include <gtest/gtest.h>

#include <proj.h>

#include <random>

namespace asv_estimation {
namespace {

TEST(Frames, HeadingNorthIsEnuYawNinetyDegrees) {
  // A boat level and pointing north: NED yaw 0; in ENU/FLU its x axis (forward) is +y (north).
  const Eigen::Quaterniond q_enu = frames::enuFluFromNedFrd(Eigen::Quaterniond::Identity());
  EXPECT_LT((q_enu * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(), 1e-12);
  EXPECT_LT((q_enu * Eigen::Vector3d::UnitZ() - Eigen::Vector3d::UnitZ()).norm(), 1e-12);
  EXPECT_NEAR(eulerFromRotation(q_enu.toRotationMatrix()).z(), M_PI / 2.0, 1e-12);
  EXPECT_NEAR(frames::enuYawFromHeading(0.0), M_PI / 2.0, 1e-12);
  // Heading east (NED yaw +90 deg) is ENU yaw 0; starboard roll (NED +) is FLU roll + as well
  // (rolling right = right side down in both, about the same forward axis).
  const Eigen::Quaterniond east(rotationFromEuler(0.1, 0.0, M_PI / 2.0));
  const Eigen::Vector3d e = eulerFromRotation(frames::enuFluFromNedFrd(east).toRotationMatrix());
  EXPECT_NEAR(e.z(), 0.0, 1e-12);
  EXPECT_NEAR(e.x(), 0.1, 1e-12);
  // Nose up is negative pitch in FLU (y left) and positive in FRD (y right).
  const Eigen::Quaterniond nose_up(rotationFromEuler(0.0, 0.2, 0.0));
  EXPECT_NEAR(eulerFromRotation(frames::enuFluFromNedFrd(nose_up).toRotationMatrix()).y(), -0.2,
              1e-12);
  // Round trip.
  const Eigen::Quaterniond any(rotationFromEuler(0.3, -0.2, 2.5));
  EXPECT_NEAR(frames::nedFrdFromEnuFlu(frames::enuFluFromNedFrd(any)).angularDistance(any), 0.0,
              1e-12);
}

TEST(Frames, BaseYawFromARotatedSensorsOrientation) {
  // The Husky recording's IMU: mounted yaw -pi/2, roll pi/2 (static_transform_publisher order).
  const Eigen::Quaterniond q_base_imu = Eigen::AngleAxisd(-M_PI / 2.0, Eigen::Vector3d::UnitZ()) *
                                        Eigen::AngleAxisd(M_PI / 2.0, Eigen::Vector3d::UnitX());
  for (double yaw : {-3.0, -0.4, 0.0, 0.3, 2.5}) {
    const Eigen::Quaterniond q_ref_base = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                                          Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitY()) *
                                          Eigen::AngleAxisd(-0.08, Eigen::Vector3d::UnitX());
    const Eigen::Quaterniond q_ref_imu = q_ref_base * q_base_imu;
    // Roll and pitch move the x axis's projection a little: the yaw is that of the projection.
    const Eigen::Vector3d x = q_ref_base * Eigen::Vector3d::UnitX();
    EXPECT_NEAR(frames::baseYawFromSensorOrientation(q_ref_imu, q_base_imu),
                std::atan2(x.y(), x.x()), 1e-12);
    EXPECT_NEAR(std::remainder(frames::baseYawFromSensorOrientation(q_ref_imu, q_base_imu) - yaw,
                               2.0 * M_PI),
                0.0, 0.005);
  }
}

// A vehicle driving loops at 1.2 m/s, fixes at 1 Hz with 1 m noise per axis, its yaw seen by an
// AHRS whose reference is turned by a known offset (plus 1 deg of noise): the offset comes back.
std::pair<std::vector<TimedPosition>, std::vector<TimedYaw>> loops(double offset_rad,
                                                                   double speed_mps) {
  std::mt19937 rng(11);
  std::normal_distribution<double> gps_noise(0.0, 1.0), yaw_noise(0.0, 0.0175);
  std::vector<TimedPosition> fixes;
  std::vector<TimedYaw> yaw;
  Eigen::Vector2d p = Eigen::Vector2d::Zero();
  double heading = 0.2;
  for (double t = 0.0; t < 400.0; t += 0.1) {
    heading += 0.1 * (std::fmod(t, 100.0) < 60.0 ? 0.02 : -0.15);  // straight-ish legs and turns
    p += 0.1 * speed_mps * Eigen::Vector2d(std::cos(heading), std::sin(heading));
    yaw.push_back({t, std::remainder(heading - offset_rad + yaw_noise(rng), 2.0 * M_PI)});
    if (std::fmod(t + 1e-9, 1.0) < 0.1)
      fixes.push_back({t, p + Eigen::Vector2d(gps_noise(rng), gps_noise(rng)), 1.0});
  }
  return {fixes, yaw};
}

TEST(HeadingAlignment, RecoversTheReferenceOffsetFromTheGpsCourse) {
  for (double offset : {-2.9, -0.7, 0.0, 1.2, 3.1}) {
    const auto data = loops(offset, 1.2);
    const HeadingAlignment a =
        alignYawWithGpsCourse(data.first, data.second, HeadingAlignmentParams());
    ASSERT_TRUE(a.ok) << a.error;
    EXPECT_GT(a.chords, 100u);
    EXPECT_NEAR(std::remainder(a.offset_rad - offset, 2.0 * M_PI), 0.0, 0.035) << offset;
    EXPECT_LT(a.spread_rad, 0.25);
  }
}

TEST(HeadingAlignment, RefusesARecordThatHardlyMoves) {
  const auto data = loops(0.5, 0.2);  // 0.8 m per 4 s chord: within the GPS noise
  const HeadingAlignment a =
      alignYawWithGpsCourse(data.first, data.second, HeadingAlignmentParams());
  EXPECT_FALSE(a.ok);
  EXPECT_NE(a.error.find("does not move enough"), std::string::npos) << a.error;
  EXPECT_FALSE(alignYawWithGpsCourse({}, {}, HeadingAlignmentParams()).ok);
}

TEST(Frames, OdometryConversionMovesPointsAndCovariances) {
  NavState s;
  s.position_ned = Eigen::Vector3d(10.0, 20.0, -1.0);       // 10 m north, 20 m east, 1 m up
  s.velocity_frd = Eigen::Vector3d(1.0, 0.5, 0.1);          // forward, right, down
  s.angular_velocity_frd = Eigen::Vector3d(0.0, 0.0, 0.2);  // turning right
  s.pose_covariance = Eigen::Matrix<double, 6, 6>::Zero();
  s.pose_covariance.diagonal() << 1.0, 4.0, 9.0, 0.01, 0.02, 0.03;  // N, E, D, about N, E, D
  s.twist_covariance = Eigen::Matrix<double, 6, 6>::Identity();
  s.twist_covariance(0, 1) = s.twist_covariance(1, 0) = 0.3;
  const frames::EnuOdometry o = frames::toEnu(s);
  EXPECT_LT((o.position_enu - Eigen::Vector3d(20.0, 10.0, 1.0)).norm(), 1e-12);
  EXPECT_LT((o.linear_velocity_flu - Eigen::Vector3d(1.0, -0.5, -0.1)).norm(), 1e-12);
  EXPECT_NEAR(o.angular_velocity_flu.z(), -0.2, 1e-12);  // right turn = negative yaw rate in FLU
  EXPECT_DOUBLE_EQ(o.pose_covariance(0, 0), 4.0);        // east
  EXPECT_DOUBLE_EQ(o.pose_covariance(1, 1), 1.0);        // north
  EXPECT_DOUBLE_EQ(o.pose_covariance(2, 2), 9.0);        // up
  EXPECT_DOUBLE_EQ(o.pose_covariance(3, 3), 0.02);       // about east
  EXPECT_DOUBLE_EQ(o.pose_covariance(5, 5), 0.03);       // about up
  EXPECT_DOUBLE_EQ(o.twist_covariance(0, 1), -0.3);      // forward/left correlation flips sign
}

TEST(So3, ExpLogAndEulerRoundTrips) {
  const Eigen::Vector3d phi(0.3, -0.5, 1.1);
  EXPECT_LT((quatLog(quatExp(phi)) - phi).norm(), 1e-12);
  EXPECT_NEAR(quatExp(phi).angularDistance(
                  Eigen::Quaterniond(Eigen::AngleAxisd(phi.norm(), phi.normalized()))),
              0.0, 1e-12);
  const Eigen::Vector3d e(0.2, -0.3, 2.9);
  EXPECT_LT((eulerFromRotation(rotationFromEuler(e.x(), e.y(), e.z())) - e).norm(), 1e-12);
  EXPECT_NEAR(wrapAngle(3.0 * M_PI), -M_PI, 1e-12);
  EXPECT_NEAR(wrapAngle(-0.5), -0.5, 1e-15);
}

TEST(BoatModel, ThrusterWrenchOfDefaultGeometry) {
  // Port 30 N, starboard 10 N at y = -/+0.5 m (FRD), x = -1.1 m: surge 40 N, yaw moment
  // 0.5 * (30 - 10) = 10 N m to starboard, no roll/pitch moment (thrusters at the CoG height).
  const Vector6d tau = thrusterWrench(defaultThrusters(), {30.0, 10.0});
  Vector6d expected;
  expected << 40.0, 0.0, 0.0, 0.0, 0.0, 10.0;
  EXPECT_LT((tau - expected).norm(), 1e-12);
}

TEST(Geodesy, Lv95MatchesSwisstopoReferencePoints) {
  GeodeticDatum datum;
  GeodeticConverter lv95(GeodeticConverter::Frame::kLv95, datum);
  Eigen::Vector3d enu;
  // swisstopo, "Approximate formulas for the transformation between Swiss projection
  // coordinates and WGS84", worked example: 46 deg 2' 38.87" N, 8 deg 43' 49.79" E,
  // h 650.60 m -> E 2'699'999.76, N 1'099'999.97 (LV03 699999.76 / 99999.97 + 2'000'000 /
  // 1'000'000), formulas good to ~1 m.
  ASSERT_TRUE(lv95.toWorld(46.0 + 2.0 / 60.0 + 38.87 / 3600.0, 8.0 + 43.0 / 60.0 + 49.79 / 3600.0,
                           650.60, &enu));
  EXPECT_NEAR(enu.x(), 2699999.76, 1.0);
  EXPECT_NEAR(enu.y(), 1099999.97, 1.0);
  EXPECT_NEAR(enu.z(), 650.60 - datum.height_m, 1e-9);
  // Near the projection origin (Bern old observatory): cs2cs EPSG:4326 EPSG:2056 gives
  // 2600024.03 1199999.82 for 46.95108111 7.43894805.
  ASSERT_TRUE(lv95.toWorld(46.95108111, 7.43894805, datum.height_m, &enu));
  EXPECT_NEAR(enu.x(), 2600024.0, 1.0);
  EXPECT_NEAR(enu.y(), 1199999.8, 1.0);
  // The paper's test site (Lake Zurich) lies 1.11 deg east of Bern's meridian: meridians
  // converge towards the pole, so true north points west of grid north by about
  // dlambda * sin(phi) = 1.114 deg * sin(47.32 deg) = 0.82 deg.
  const double convergence = lv95.gridConvergence(47.32023, 8.553017);
  EXPECT_NEAR(convergence, -0.82 * M_PI / 180.0, 0.05 * M_PI / 180.0);
}

TEST(Geodesy, UtmMatchesDefinitionAndIndependentImplementation) {
  // On the equator at a zone's central meridian UTM is exactly (500000, 0): zone 32 is 6-12 E.
  GeodeticDatum equator;
  equator.latitude_deg = 0.0;
  equator.longitude_deg = 9.0;
  equator.height_m = 0.0;
  GeodeticConverter utm_eq(GeodeticConverter::Frame::kUtm, equator);
  EXPECT_EQ(utm_eq.utmZone(), 32);
  Eigen::Vector3d enu;
  ASSERT_TRUE(utm_eq.toWorld(0.0, 9.0, 0.0, &enu));
  EXPECT_NEAR(enu.x(), 500000.0, 1e-6);
  EXPECT_NEAR(enu.y(), 0.0, 1e-6);
  // Scale factor 0.9996 on the central meridian: 1 deg of latitude at the equator is
  // 0.9996 * 110574.389 m (meridian arc of WGS84 from 0 to 1 deg, NGA TR8350.2).
  ASSERT_TRUE(utm_eq.toWorld(1.0, 9.0, 0.0, &enu));
  EXPECT_NEAR(enu.y(), 0.9996 * 110574.389, 0.05);
  // The paper's site against PROJ's own UTM (an independent implementation): EPSG:32632.
  GeodeticDatum site;
  GeodeticConverter utm(GeodeticConverter::Frame::kUtm, site);
  ASSERT_TRUE(utm.toWorld(site.latitude_deg, site.longitude_deg, site.height_m, &enu));
  PJ_CONTEXT* ctx = proj_context_create();
  PJ* pj = proj_create_crs_to_crs(ctx, "EPSG:4326", "EPSG:32632", nullptr);
  ASSERT_NE(pj, nullptr);
  const PJ_COORD ref =
      proj_trans(pj, PJ_FWD, proj_coord(site.latitude_deg, site.longitude_deg, 0.0, 0.0));
  proj_destroy(pj);
  proj_context_destroy(ctx);
  EXPECT_NEAR(enu.x(), ref.xy.x, 1e-3);
  EXPECT_NEAR(enu.y(), ref.xy.y, 1e-3);
  EXPECT_NEAR(enu.z(), 0.0, 1e-9);
}

TEST(Geodesy, LocalEnuAxesAndScale) {
  GeodeticDatum datum;
  GeodeticConverter local(GeodeticConverter::Frame::kLocalEnu, datum);
  Eigen::Vector3d enu;
  ASSERT_TRUE(local.toWorld(datum.latitude_deg, datum.longitude_deg, datum.height_m, &enu));
  EXPECT_LT(enu.norm(), 1e-6);
  ASSERT_TRUE(local.toWorld(datum.latitude_deg, datum.longitude_deg, datum.height_m + 10.0, &enu));
  EXPECT_LT((enu - Eigen::Vector3d(0.0, 0.0, 10.0)).norm(), 1e-6);
  // 0.001 deg north: the meridian radius of curvature M = a (1 - e^2) / (1 - e^2 sin^2)^1.5.
  const double a = 6378137.0, f = 1.0 / 298.257223563, e2 = f * (2.0 - f);
  const double s = std::sin(datum.latitude_deg * M_PI / 180.0);
  const double m = a * (1.0 - e2) / std::pow(1.0 - e2 * s * s, 1.5) + datum.height_m;
  ASSERT_TRUE(local.toWorld(datum.latitude_deg + 0.001, datum.longitude_deg, datum.height_m, &enu));
  EXPECT_NEAR(enu.y(), m * 0.001 * M_PI / 180.0, 0.01);
  EXPECT_NEAR(enu.x(), 0.0, 1e-6);
  EXPECT_GT(enu.y(), 0.0);
  // East is +x.
  ASSERT_TRUE(local.toWorld(datum.latitude_deg, datum.longitude_deg + 0.001, datum.height_m, &enu));
  EXPECT_GT(enu.x(), 70.0);
  EXPECT_NEAR(enu.y(), 0.0, 0.01);
}

TEST(Geodesy, DistanceFromTheDatumIsTheEllipsoidalArc) {
  // Along a meridian the geodesic is the meridian arc: M(phi) integrated over 0.1 deg (Simpson,
  // the radius of curvature as above), the same for every frame type.
  GeodeticDatum datum;
  const double a = 6378137.0, f = 1.0 / 298.257223563, e2 = f * (2.0 - f);
  const auto meridian_radius = [&](double latitude_deg) {
    const double s = std::sin(latitude_deg * M_PI / 180.0);
    return a * (1.0 - e2) / std::pow(1.0 - e2 * s * s, 1.5);
  };
  const double step_deg = 0.1, lat0 = datum.latitude_deg;
  const double arc_m = step_deg * M_PI / 180.0 / 6.0 *
                       (meridian_radius(lat0) + 4.0 * meridian_radius(lat0 + step_deg / 2.0) +
                        meridian_radius(lat0 + step_deg));
  for (const auto frame : {GeodeticConverter::Frame::kLocalEnu, GeodeticConverter::Frame::kUtm}) {
    GeodeticConverter converter(frame, datum);
    EXPECT_NEAR(converter.distanceFromDatum(lat0 + step_deg, datum.longitude_deg), arc_m, 1e-3);
    EXPECT_NEAR(converter.distanceFromDatum(lat0, datum.longitude_deg), 0.0, 1e-9);
    EXPECT_TRUE(std::isnan(converter.distanceFromDatum(std::nan(""), datum.longitude_deg)));
    EXPECT_TRUE(std::isnan(converter.distanceFromDatum(95.0, datum.longitude_deg)));
  }
  // 1000 km east: a datum left at another site.
  GeodeticConverter local(GeodeticConverter::Frame::kLocalEnu, datum);
  EXPECT_GT(local.distanceFromDatum(lat0, datum.longitude_deg + 13.3), 9.9e5);
}

TEST(Geodesy, RejectsBadInput) {
  GeodeticConverter local(GeodeticConverter::Frame::kLocalEnu, GeodeticDatum());
  Eigen::Vector3d enu;
  EXPECT_FALSE(local.toWorld(std::nan(""), 8.5, 400.0, &enu));
  EXPECT_FALSE(local.toWorld(91.0, 8.5, 400.0, &enu));
  EXPECT_THROW(GeodeticConverter::frameFromName("ch1903"), GeodesyError);
  GeodeticDatum bad;
  bad.latitude_deg = std::numeric_limits<double>::infinity();
  EXPECT_THROW(GeodeticConverter(GeodeticConverter::Frame::kUtm, bad), GeodesyError);
}

}  // namespace
}  // namespace asv_estimation
