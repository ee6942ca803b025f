// Scenario loading: every shipped file loads; unknown keys, out-of-range values, missing keys
// and malformed values stop loading with a message naming the key.
#include <asv_common/strict_config.h>
#include <dirent.h>
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <set>
#include <sstream>
#include <string>

#include "asv_simulation/scenario.h"
#include "test_helpers.h"

using namespace asv_simulation;

namespace {

std::string readText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

std::string replaceOnce(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// The message of the ConfigError thrown by loading `text`, or "" if it loads.
std::string loadError(const std::string& text) {
  try {
    loadScenarioText(text, "edited.yaml");
  } catch (const asv_common::ConfigError& e) {
    return e.what();
  }
  return "";
}

const std::string kWindy = test_support::scenarioPath("windy_waves.yaml");

}  // namespace

// Every scenario file shipped in config/scenarios/; EveryScenarioFileIsListed keeps it complete.
const char* const kShipped[] = {"windy_waves.yaml", "calm_day.yaml", "drift.yaml",
                                "pole_drift.yaml",  "rough.yaml",    "ship_swell.yaml"};

TEST(Config, EveryShippedScenarioLoads) {
  for (const char* name : kShipped) {
    SCOPED_TRACE(name);
    Scenario s;
    ASSERT_NO_THROW(s = test_support::loadShipped(name));
    EXPECT_EQ(s.vessel.thrusters.size(), 2u);
    EXPECT_EQ(s.vessel.thrusters[0].name, "port");
    EXPECT_EQ(s.vessel.thrusters[1].name, "starboard");
    EXPECT_EQ(s.mounts.size(), 5u);
    EXPECT_FALSE(s.mission.empty());
    EXPECT_EQ(s.start_epoch_unix_s, 1381399200);  // 2013-10-10T10:00:00Z
    const std::string file(name);
    if (file == "rough.yaml") {
      EXPECT_DOUBLE_EQ(s.vessel.mass_kg, 155.0 * 1.15);
    } else if (file == "ship_swell.yaml") {
      EXPECT_DOUBLE_EQ(s.vessel.mass_kg, 800000.0);
    } else {
      EXPECT_DOUBLE_EQ(s.vessel.mass_kg, 155.0);
    }
    // Only the ship has no thrust log, and only its tender hull needs the side pressures.
    EXPECT_EQ(s.thruster_command_enabled, file != "ship_swell.yaml");
    EXPECT_EQ(s.vessel.wave_slope_force, file == "ship_swell.yaml");
  }
  const Scenario drift = test_support::loadShipped("drift.yaml");
  ASSERT_EQ(drift.mission.size(), 1u);
  EXPECT_EQ(drift.mission[0].type, MissionSegment::Type::kDrift);
  // The pole experiment: thrusters off for the whole run, laser on.
  const Scenario pole_drift = test_support::loadShipped("pole_drift.yaml");
  ASSERT_EQ(pole_drift.mission.size(), 1u);
  EXPECT_EQ(pole_drift.mission[0].type, MissionSegment::Type::kDrift);
  EXPECT_TRUE(pole_drift.laser.enabled);
}

TEST(Config, EveryScenarioFileIsListed) {
  DIR* dir = ::opendir(ASV_SCENARIO_DIR);
  ASSERT_NE(dir, nullptr) << ASV_SCENARIO_DIR;
  std::set<std::string> files;
  while (const dirent* entry = ::readdir(dir)) {
    const std::string name = entry->d_name;
    if (name.size() > 5 && name.compare(name.size() - 5, 5, ".yaml") == 0) files.insert(name);
  }
  ::closedir(dir);
  const std::set<std::string> listed(std::begin(kShipped), std::end(kShipped));
  EXPECT_EQ(files, listed) << "add a new scenario to kShipped";
}

// rough.yaml is windy_waves.yaml with rougher water, a compass bias and a heavier, more damped
// boat than the estimators assume; nothing else may differ.
TEST(Config, RoughIsWindyWavesWithTheStatedChanges) {
  const Scenario windy = test_support::loadShipped("windy_waves.yaml");
  const Scenario rough = test_support::loadShipped("rough.yaml");
  EXPECT_DOUBLE_EQ(rough.waves.significant_height_m, 0.45);
  EXPECT_DOUBLE_EQ(rough.waves.peak_period_s, windy.waves.peak_period_s);
  EXPECT_DOUBLE_EQ(rough.wind.mean_speed_mps, 9.0);
  EXPECT_NEAR(rough.compass.bias_rad, 2.0 * frames::kPi / 180.0, 1e-4);
  EXPECT_DOUBLE_EQ(windy.compass.bias_rad, 0.0);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(rough.vessel.inertia_kgm2(i), 1.15 * windy.vessel.inertia_kgm2(i), 1e-9);
  }
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(rough.vessel.added_mass(i), 1.15 * windy.vessel.added_mass(i), 1e-9);
    EXPECT_NEAR(rough.vessel.linear_damping(i), 1.3 * windy.vessel.linear_damping(i), 1e-9);
    EXPECT_NEAR(rough.vessel.quadratic_damping(i), 1.3 * windy.vessel.quadratic_damping(i), 1e-9);
  }
  EXPECT_EQ(rough.laser.enabled, windy.laser.enabled);
  EXPECT_EQ(rough.imu.clock.rate_hz, windy.imu.clock.rate_hz);
  EXPECT_EQ(rough.vessel.hull_length_m, windy.vessel.hull_length_m);
  EXPECT_EQ(rough.vessel.cog_from_keel_center_m, windy.vessel.cog_from_keel_center_m);
}

// ship_swell.yaml: the sensors of the other vessel in issue 17.
TEST(Config, ShipSwellHasTheOtherVesselsSensors) {
  const Scenario s = test_support::loadShipped("ship_swell.yaml");
  EXPECT_GE(s.vessel.hull_length_m, 10.0);
  EXPECT_GE(s.vessel.mass_kg, 1e4);
  EXPECT_DOUBLE_EQ(s.imu.clock.rate_hz, 10.0);
  EXPECT_DOUBLE_EQ(s.gps.white_horizontal_std_m, 0.05);
  EXPECT_DOUBLE_EQ(s.gps.reported_horizontal_std_m, 0.05);
  EXPECT_DOUBLE_EQ(s.gps.offset_horizontal_std_m, 0.0);
  EXPECT_DOUBLE_EQ(s.gps.step_mean_interval_s, 0.0);
  EXPECT_DOUBLE_EQ(s.gps.multipath_probability, 0.0);
  EXPECT_DOUBLE_EQ(s.gps.dropout_mean_interval_s, 0.0);
  EXPECT_NEAR(s.compass.noise_std_rad, 0.1 * frames::kPi / 180.0, 1e-5);
  EXPECT_FALSE(s.thruster_command_enabled);
  EXPECT_FALSE(s.laser.enabled);
  EXPECT_GE(s.waves.significant_height_m, 2.5);
}

TEST(Config, ThrusterCommandEnabledIsRequiredAndBoolean) {
  const std::string key = "  enabled: true                          # log the autopilot's commands";
  const std::string missing = replaceOnce(readText(kWindy), key, "  # enabled removed");
  EXPECT_NE(loadError(missing).find("thruster_command.enabled"), std::string::npos);
  const std::string not_bool = replaceOnce(readText(kWindy), key, "  enabled: 3 #");
  EXPECT_NE(loadError(not_bool).find("thruster_command.enabled"), std::string::npos);
}

TEST(Config, UnknownKeyStopsLoadingNamingIt) {
  const std::string text = readText(kWindy) + "\nwaves_typo:\n  hs: 0.3\n";
  const std::string error = loadError(text);
  EXPECT_NE(error.find("waves_typo.hs"), std::string::npos) << error;
  const std::string nested = replaceOnce(
      readText(kWindy),
      "  enabled: true                          # [-] (default: true)\n  significant_height",
      "  enabled: true\n  significant_heigth: 0.3\n  significant_height");
  const std::string nested_error = loadError(nested);
  EXPECT_NE(nested_error.find("waves.significant_heigth"), std::string::npos) << nested_error;
}

TEST(Config, OutOfRangeValueStopsLoadingNamingIt) {
  const std::string text =
      replaceOnce(readText(kWindy), "significant_height: 0.22", "significant_height: -1.0");
  const std::string error = loadError(text);
  EXPECT_NE(error.find("waves.significant_height"), std::string::npos) << error;
  const std::string nan_text = replaceOnce(readText(kWindy), "mass: 155.0", "mass: .nan");
  EXPECT_NE(loadError(nan_text).find("vessel.mass"), std::string::npos);
  // A hull that cannot carry the mass is absurd even though each number is in range.
  const std::string heavy = replaceOnce(readText(kWindy), "mass: 155.0", "mass: 3900.0");
  EXPECT_NE(loadError(heavy).find("vessel.mass"), std::string::npos);
}

TEST(Config, MissingKeyAndMalformedValuesAreNamed) {
  const std::string missing = replaceOnce(readText(kWindy), "  noise_std: 0.002", "");
  EXPECT_NE(loadError(missing).find("theodolite.noise_std"), std::string::npos);
  const std::string epoch =
      replaceOnce(readText(kWindy), "2013-10-10T10:00:00Z", "2013-13-10T10:00:00Z");
  EXPECT_NE(loadError(epoch).find("scenario.start_epoch_utc"), std::string::npos);
  // 7 Hz is not a whole number of 5 ms steps: the sampling would beat against the step grid.
  const std::string rate = replaceOnce(readText(kWindy), "  rate: 5.0  ", "  rate: 7.0  ");
  EXPECT_NE(loadError(rate).find("gps.rate"), std::string::npos);
  const std::string waypoints = replaceOnce(
      readText(kWindy), "[20.0, 50.0, 60.0, 58.0, 110.0, 60.0, 165.0, 62.0, 210.0, 55.0]",
      "[20.0, 50.0, 60.0]");
  EXPECT_NE(loadError(waypoints).find("mission.outbound.waypoints"), std::string::npos);
  const std::string session =
      replaceOnce(readText(kWindy), "session: october", "session: \"Oct 10\"");
  EXPECT_NE(loadError(session).find("scenario.session"), std::string::npos);
  EXPECT_THROW(loadScenarioFile("/nonexistent/scenario.yaml"), asv_common::ConfigError);
  EXPECT_THROW(loadScenarioText("vessel: [unclosed", "corrupt.yaml"), asv_common::ConfigError);
}

TEST(Config, UtcTimestampsParseToUnixSeconds) {
  std::int64_t t = 0;
  ASSERT_TRUE(parseUtcTimestamp("2013-10-10T10:00:00Z", &t));
  EXPECT_EQ(t, 1381399200);
  ASSERT_TRUE(parseUtcTimestamp("2014-04-16T00:00:00Z", &t));
  EXPECT_EQ(t, 1397606400);
  ASSERT_TRUE(parseUtcTimestamp("2000-02-29T23:59:59Z", &t));
  EXPECT_EQ(t, 951868799);
  EXPECT_FALSE(parseUtcTimestamp("2013-10-10 10:00:00", &t));
  EXPECT_FALSE(parseUtcTimestamp("2013-10-10T25:00:00Z", &t));
  EXPECT_FALSE(parseUtcTimestamp("", &t));
}
