#include "asv_estimation/boat_model.h"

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

}  // namespace asv_estimation
