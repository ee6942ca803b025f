#include "asv_estimation/boat_model.h"

#include <algorithm>

namespace asv_estimation {

Vector6d thrusterWrench(const std::vector<ThrusterGeometry>& thrusters,
                        const std::vector<double>& thrust_n) {
  Vector6d tau = Vector6d::Zero();
  const std::size_t n = std::min(thrusters.size(), thrust_n.size());
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d force = thrust_n[i] * thrusters[i].direction_frd;
    tau.head<3>() += force;
    tau.tail<3>() += thrusters[i].position_frd.cross(force);
  }
  return tau;
}

void carryUnknownThrustInEnvironmentForce(BoatModelParams* model, EnvironmentForceParams* env) {
  if (model->thrust_commands) return;
  env->enabled = true;
  env->random_walk_n_per_sqrt_s =
      std::max(env->random_walk_n_per_sqrt_s,
               model->mass_kg * model->unknown_thrust_accel_random_walk_mps2_per_sqrt_s);
  env->initial_std_n =
      std::max(env->initial_std_n, model->mass_kg * model->unknown_thrust_initial_accel_std_mps2);
  model->thrusters.clear();
}

}  // namespace asv_estimation
