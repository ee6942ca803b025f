// Shared fixtures of the gtests: the shipped scenarios and small state helpers.
#pragma once

#include <string>

#include "asv_simulation/frames.h"
#include "asv_simulation/scenario.h"

namespace asv_simulation {
namespace test_support {

inline std::string scenarioPath(const std::string& name) {
  return std::string(ASV_SCENARIO_DIR) + "/" + name;
}

inline Scenario loadShipped(const std::string& name) {
  return loadScenarioFile(scenarioPath(name));
}

inline double rollOf(const VesselState& s) {
  return frames::eulerZyxFromQuaternion(s.orientation_map_base).x();
}
inline double pitchOf(const VesselState& s) {
  return frames::eulerZyxFromQuaternion(s.orientation_map_base).y();
}

}  // namespace test_support
}  // namespace asv_simulation
