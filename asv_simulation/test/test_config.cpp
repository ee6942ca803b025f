// Scenario loading: every shipped file loads; unknown keys, out-of-range values, missing keys
// and malformed values stop loading with a message naming the key.
#include <asv_common/strict_config.h>
#include <gtest/gtest.h>

#include <fstream>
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

TEST(Config, EveryShippedScenarioLoads) {
  for (const char* name : {"windy_waves.yaml", "calm_day.yaml", "drift.yaml", "pole_drift.yaml"}) {
    SCOPED_TRACE(name);
    Scenario s;
    ASSERT_NO_THROW(s = test_support::loadShipped(name));
    EXPECT_EQ(s.vessel.thrusters.size(), 2u);
    EXPECT_EQ(s.vessel.thrusters[0].name, "port");
    EXPECT_EQ(s.vessel.thrusters[1].name, "starboard");
    EXPECT_DOUBLE_EQ(s.vessel.mass_kg, 155.0);
    EXPECT_EQ(s.mounts.size(), 5u);
    EXPECT_FALSE(s.mission.empty());
    EXPECT_EQ(s.start_epoch_unix_s, 1381399200);  // 2013-10-10T10:00:00Z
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
