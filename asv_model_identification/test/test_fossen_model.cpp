// The templated model against asv_estimation's MB3D model and analytic solutions; YAML output,
// atomic writes, options and the recording's rejection of bad samples.
#include "asv_model_identification/fossen_model.h"
#include "asv_model_identification/model_yaml.h"
#include "asv_model_identification/options.h"
#include "asv_model_identification/recording.h"

#include <asv_common/strict_config.h>
#include <asv_estimation/mb3d_filter.h>
#include <asv_estimation/params.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <random>
#include <string>

#include <dirent.h>
#include <unistd.h>

namespace asv_model_identification {
namespace {

const std::string kEstimationConfig = ASV_ESTIMATION_CONFIG_DIR;

ParameterVector nonTable1() {
  ParameterVector p;
  p << 110.0, 700.0, 650.0, 3.0, 2.5, 160.0, 7.0, 2.8, 140.0, 750.0, 85.0, 55.0;
  return p;
}

TEST(FossenModel, TemplatedDerivativeEqualsMb3dFilterDerivative) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  asv_estimation::BoatModelParams model =
      withParameters(asv_estimation::BoatModelParams(), nonTable1());
  model.equilibrium_down_m = 0.07;
  double worst = 0.0;
  for (int trial = 0; trial < 200; ++trial) {
    asv_estimation::Mb3dFilter::StateVector x = asv_estimation::Mb3dFilter::StateVector::Zero();
    for (int i = 0; i < 12; ++i) x(i) = u(rng);
    x(3) *= 0.5;  // roll, pitch away from the Euler singularity
    x(4) *= 0.5;
    Vector6d tau;
    for (int i = 0; i < 6; ++i) tau(i) = 100.0 * u(rng);
    const asv_estimation::Mb3dFilter::StateVector expected =
        asv_estimation::Mb3dFilter::derivative(x, tau, model);
    const ParameterVector p = parametersOf(model);
    double xdot[12];
    fossenDerivative(x.data(), tau.data(), p.data(), model.mass_kg, model.equilibrium_down_m, xdot);
    for (int i = 0; i < 12; ++i) {
      const double e = std::abs(xdot[i] - expected(i)) / (1.0 + std::abs(expected(i)));
      worst = std::max(worst, e);
    }
  }
  std::printf("largest relative difference to Mb3dFilter::derivative: %.3g\n", worst);
  EXPECT_LT(worst, 1e-12);
}

TEST(FossenModel, Rk4SurgeUnderConstantThrustIsTheExponentialSolution) {
  const ParameterVector p = nonTable1();
  const double mass = 155.0, thrust = 60.0, u0 = 0.2;
  double x[12] = {0.0};
  x[6] = u0;
  const double tau[6] = {thrust, 0.0, 0.0, 0.0, 0.0, 0.0};
  for (int k = 0; k < 300; ++k) rk4Step(tau, p.data(), mass, 0.0, 0.01, x);
  const double steady = thrust / p(kDx);
  const double expected = steady + (u0 - steady) * std::exp(-p(kDx) * 3.0 / mass);
  EXPECT_NEAR(x[6], expected, 1e-9);
  EXPECT_NEAR(x[0],
              steady * 3.0 + (u0 - steady) * mass / p(kDx) * (1.0 - std::exp(-p(kDx) * 3.0 / mass)),
              1e-8);
}

TEST(FossenModel, Rk4UndampedRollIsACosine) {
  ParameterVector p = nonTable1();
  p(kDphi) = 0.0;
  double x[12] = {0.0};
  x[3] = 0.01;
  const double tau[6] = {0.0};
  const double omega = std::sqrt(p(kGphi) / p(kIphi));
  for (int k = 0; k < 500; ++k) rk4Step(tau, p.data(), 155.0, 0.0, 0.01, x);
  // RK4 global error ~ t omega^5 h^4 / 120 of the amplitude: 2e-7 relative here.
  EXPECT_NEAR(x[3], 0.01 * std::cos(omega * 5.0), 1e-8);
  EXPECT_NEAR(x[9], -0.01 * omega * std::sin(omega * 5.0), 3e-8);
}

TEST(FossenModel, ParameterVectorRoundTripsThroughTheEstimatorParams) {
  const ParameterVector p = nonTable1();
  const asv_estimation::BoatModelParams m = withParameters(asv_estimation::BoatModelParams(), p);
  EXPECT_EQ(parametersOf(m), p);
  EXPECT_DOUBLE_EQ(m.damping(5), 160.0);
  EXPECT_DOUBLE_EQ(m.inertia_kgm2.z(), 140.0);
  EXPECT_DOUBLE_EQ(m.restoring_pitch, 55.0);
  EXPECT_STREQ(parameterName(kGtheta), "G_theta");
}

TEST(ModelYaml, SectionLoadsThroughTheEstimatorLoaderWithTheSameValues) {
  asv_estimation::BoatModelParams m =
      withParameters(asv_estimation::BoatModelParams(), nonTable1());
  m.equilibrium_down_m = -0.031;
  m.thrusters[0].position_frd = Eigen::Vector3d(-1.1, -0.5, 0.05);
  const asv_estimation::BoatModelParams back = parseModelSection(modelSectionYaml(m, "test"));
  EXPECT_TRUE(parametersOf(back).isApprox(parametersOf(m), 1e-7));
  EXPECT_NEAR(back.equilibrium_down_m, -0.031, 1e-9);
  ASSERT_EQ(back.thrusters.size(), 2u);
  EXPECT_EQ(back.thrusters[0].name, "port");
  EXPECT_TRUE(back.thrusters[0].position_frd.isApprox(m.thrusters[0].position_frd, 1e-9));
  EXPECT_TRUE(back.thrusters[1].direction_frd.isApprox(Eigen::Vector3d::UnitX(), 1e-12));
}

TEST(ModelYaml, ShippedEstimatorConfigsAcceptTheReplacedSection) {
  const asv_estimation::BoatModelParams m =
      withParameters(asv_estimation::BoatModelParams(), nonTable1());
  for (const char* file : {"mb3d.yaml", "mbcf.yaml"}) {
    const std::string base = readFile(kEstimationConfig + "/" + file);
    // The shipped model section is Table 1.
    const asv_estimation::BoatModelParams table1 = parseModelSection(extractModelSection(base));
    EXPECT_DOUBLE_EQ(table1.damping(0), 80.0) << file;
    EXPECT_DOUBLE_EQ(table1.inertia_kgm2.z(), 190.0) << file;
    const std::string replaced = replaceModelSection(base, modelSectionYaml(m, ""));
    asv_common::StrictConfig config = asv_common::StrictConfig::fromString(replaced, file);
    asv_estimation::BoatModelParams loaded;
    if (std::string(file) == "mb3d.yaml") {
      loaded = asv_estimation::loadMb3dParams(config).model;
    } else {
      loaded = asv_estimation::loadMbcfParams(config).model;
    }
    asv_estimation::loadOutputParams(config);
    EXPECT_NO_THROW(config.finish()) << file;
    EXPECT_TRUE(parametersOf(loaded).isApprox(nonTable1(), 1e-7)) << file;
  }
  EXPECT_THROW(replaceModelSection("gps:\n  x: 1\n", "model:\n"), std::runtime_error);
}

TEST(ModelYaml, AtomicWriteLeavesOnlyTheFinalFile) {
  char dir_template[] = "/tmp/asv_ident_yaml_XXXXXX";
  ASSERT_NE(mkdtemp(dir_template), nullptr);
  const std::string dir = dir_template;
  const std::string path = dir + "/model.yaml";
  writeFileAtomically(path, "old\n");
  writeFileAtomically(path, "model: new\n");
  EXPECT_EQ(readFile(path), "model: new\n");
  int entries = 0;
  DIR* d = opendir(dir.c_str());
  while (dirent* e = readdir(d)) entries += std::string(e->d_name)[0] == '.' ? 0 : 1;
  closedir(d);
  EXPECT_EQ(entries, 1);
  try {
    writeFileAtomically(dir + "/missing/model.yaml", "x");
    FAIL() << "writing into a missing directory succeeded";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("missing/model.yaml"), std::string::npos) << e.what();
  }
  std::remove(path.c_str());
  rmdir(dir.c_str());
}

TEST(Options, ShippedFileLoadsAndBadKeysAreNamed) {
  const std::string path =
      std::string(ASV_MODEL_IDENTIFICATION_CONFIG_DIR) + "/identification.yaml";
  const IdentificationOptions o = loadIdentificationOptionsFile(path);
  EXPECT_DOUBLE_EQ(o.window_s, 2.0);
  std::string text = readFile(path);
  text.replace(text.find("window_s: 2.0"), 13, "window_s: -3.0");
  text += "  windw_s: 1.0\n";
  try {
    asv_common::StrictConfig c = asv_common::StrictConfig::fromString(text, "edited.yaml");
    loadIdentificationOptions(c);
    c.finish();
    FAIL() << "bad options accepted";
  } catch (const asv_common::ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("identification.window_s"), std::string::npos) << what;
    EXPECT_NE(what.find("windw_s"), std::string::npos) << what;
  }
}

TEST(Recording, RejectsAndCountsNonFiniteAndUnorderedSamples) {
  Recording r;
  MotionSample s;
  s.stamp = 1.0;
  EXPECT_TRUE(r.addMotion(s));
  EXPECT_FALSE(r.addMotion(s));  // duplicate stamp
  s.stamp = 0.5;
  EXPECT_FALSE(r.addMotion(s));  // out of order
  s.stamp = 2.0;
  s.state(7) = std::nan("");
  EXPECT_FALSE(r.addMotion(s));
  s.state(7) = 0.0;
  s.stamp = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(r.addMotion(s));
  EXPECT_EQ(r.motion().size(), 1u);
  EXPECT_EQ(r.rejectedMotion(), 4u);

  WrenchSample w;
  w.stamp = 10.0;
  w.wrench(0) = 50.0;
  EXPECT_TRUE(r.addWrench(w));
  w.stamp = 9.0;
  EXPECT_FALSE(r.addWrench(w));
  EXPECT_EQ(r.rejectedWrenches(), 1u);
  EXPECT_DOUBLE_EQ(r.wrenchAt(9.99, 1.0)(0), 0.0);   // before the first command
  EXPECT_DOUBLE_EQ(r.wrenchAt(10.5, 1.0)(0), 50.0);  // held
  EXPECT_DOUBLE_EQ(r.wrenchAt(11.5, 1.0)(0), 0.0);   // timed out
}

}  // namespace
}  // namespace asv_model_identification
