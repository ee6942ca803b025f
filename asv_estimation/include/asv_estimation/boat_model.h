// Thruster input of the model-based filters: generalized force tau_m from thrust commands.
#pragma once

#include "asv_estimation/params.h"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <vector>

namespace asv_estimation {

using Vector6d = Eigen::Matrix<double, 6, 1>;

/// tau_m = sum_i T_i [d_i; r_i x d_i]: forces [N] and moments [N m] about the CoG (FRD).
Vector6d thrusterWrench(const std::vector<ThrusterGeometry>& thrusters,
                        const std::vector<double>& thrust_n);

/// Without thruster commands (model.thrust_commands false) the thrusters' generalised force is
/// an unknown input. It is estimated with the environment-force state (world-frame north/east
/// force, a random walk) that already carries wind and current: that state is enabled, and its
/// random walk and prior are raised to what a thrust does (the configured accelerations times
/// the mass). Body-fixed thrust turns with the hull, which a random walk follows: 0.2 m/s^2/sqrt(s)
/// lets the force turn at the ~0.3 rad/s of a boat's turn. The thruster list is cleared (commands
/// are ignored). The unknown yaw moment is MB3D's (white noise on its yaw rate, which the gyro
/// observes at every sample). No effect with commands.
void carryUnknownThrustInEnvironmentForce(BoatModelParams* model, EnvironmentForceParams* env);

/// Zero-order hold of the last command, falling to zero after the command timeout (a dead
/// command link must not keep the model pushing forever).
class ThrustInput {
 public:
  explicit ThrustInput(double timeout_s = 1.0) : timeout_s_(timeout_s) {}
  void set(double stamp, const Vector6d& wrench) {
    stamp_ = stamp;
    wrench_ = wrench;
    valid_ = true;
  }
  Vector6d at(double stamp) const {
    if (!valid_ || stamp - stamp_ > timeout_s_) return Vector6d::Zero();
    return wrench_;
  }
  void clear() { valid_ = false; }

 private:
  double timeout_s_;
  double stamp_ = 0.0;
  bool valid_ = false;
  Vector6d wrench_ = Vector6d::Zero();
};

}  // namespace asv_estimation
