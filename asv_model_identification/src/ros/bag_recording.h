// Bag -> Recording for the identification (the only place that touches ROS messages).
#pragma once

#include "asv_model_identification/recording.h"

#include <asv_estimation/params.h>

#include <cstddef>
#include <string>

namespace asv_model_identification {

struct BagReadReport {
  std::size_t odometry_messages = 0;
  std::size_t thrust_messages = 0;
  std::size_t rejected_thrust = 0;  // unknown names, wrong count, non-finite or absurd values
};

/// Motion from /ground_truth/odometry (base_link pose in map ENU, twist in base_link FLU),
/// converted to the MB3D frames (NED, ZYX Euler, FRD), and tau_m from /thrusters/command with the
/// thruster geometry of `model`. Throws IdentificationError for an unreadable bag or a missing
/// topic.
Recording readTruthRecording(const std::string& bag_path,
                             const asv_estimation::BoatModelParams& model, BagReadReport* report);

}  // namespace asv_model_identification
