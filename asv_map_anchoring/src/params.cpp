#include "asv_map_anchoring/params.h"

#include <cmath>
#include <stdexcept>

#include "asv_common/strict_config.h"

namespace asv_map_anchoring {

namespace {

void requirePositive(double value, const char* name, double max_value) {
  if (!std::isfinite(value) || value <= 0.0 || value > max_value)
    throw std::invalid_argument(std::string("smoother parameter ") + name + " = " +
                                std::to_string(value) + " is outside (0, " +
                                std::to_string(max_value) + "]");
}

}  // namespace

SmootherParams readSmootherParams(asv_common::StrictConfig* c) {
  SmootherParams p;
  p.grid_step_s = c->getDouble("smoother.grid_step_s", 0.01, 60.0);
  p.offset_time_constant_s = c->getDouble("smoother.gps_offset.time_constant_s", 1.0, 1e6);
  p.offset_horizontal_std_m = c->getDouble("smoother.gps_offset.horizontal_std_m", 1e-3, 1e3);
  p.offset_vertical_std_m = c->getDouble("smoother.gps_offset.vertical_std_m", 1e-3, 1e3);
  p.gps_white_horizontal_std_m = c->getDouble("smoother.gps_fix.white_horizontal_std_m", 1e-3, 1e3);
  p.gps_white_vertical_std_m = c->getDouble("smoother.gps_fix.white_vertical_std_m", 1e-3, 1e3);
  p.gps_robust_loss_scale = c->getDouble("smoother.gps_fix.robust_loss_scale", 0.5, 1e6);
  p.gps_outlier_gate = c->getDouble("smoother.gps_fix.outlier_gate", 1.0, 1e6);
  p.odometry_horizontal_std_per_step_m =
      c->getDouble("smoother.odometry.horizontal_std_per_step_m", 1e-5, 1e2);
  p.odometry_vertical_std_per_step_m =
      c->getDouble("smoother.odometry.vertical_std_per_step_m", 1e-5, 1e2);
  p.odometry_max_gap_s = c->getDouble("smoother.odometry.max_gap_s", 1e-3, 60.0);
  p.registration_min_std_m = c->getDouble("smoother.registration.min_std_m", 1e-4, 1e2);
  p.map_start_std_m = c->getDouble("smoother.map_start.std_m", 1e-3, 1e2);
  p.solver_max_iterations = c->getInt("smoother.solver.max_iterations", 1, 1000);
  if (p.gps_outlier_gate < p.gps_robust_loss_scale)
    c->addError("smoother.gps_fix.outlier_gate",
                "must not be below smoother.gps_fix.robust_loss_scale");
  if (p.grid_step_s > 0.1 * p.offset_time_constant_s)
    c->addError("smoother.grid_step_s",
                "must be at most a tenth of smoother.gps_offset.time_constant_s (the offset is "
                "taken as constant within a grid cell)");
  return p;
}

void validate(const SmootherParams& p) {
  requirePositive(p.grid_step_s, "grid_step_s [s]", 60.0);
  requirePositive(p.offset_time_constant_s, "offset_time_constant_s [s]", 1e6);
  requirePositive(p.offset_horizontal_std_m, "offset_horizontal_std_m [m]", 1e3);
  requirePositive(p.offset_vertical_std_m, "offset_vertical_std_m [m]", 1e3);
  requirePositive(p.gps_white_horizontal_std_m, "gps_white_horizontal_std_m [m]", 1e3);
  requirePositive(p.gps_white_vertical_std_m, "gps_white_vertical_std_m [m]", 1e3);
  requirePositive(p.gps_robust_loss_scale, "gps_robust_loss_scale [sigma]", 1e6);
  requirePositive(p.gps_outlier_gate, "gps_outlier_gate [sigma]", 1e6);
  if (p.gps_outlier_gate < p.gps_robust_loss_scale)
    throw std::invalid_argument(
        "smoother parameter gps_outlier_gate must not be below gps_robust_loss_scale");
  requirePositive(p.odometry_horizontal_std_per_step_m, "odometry_horizontal_std_per_step_m [m]",
                  1e2);
  requirePositive(p.odometry_vertical_std_per_step_m, "odometry_vertical_std_per_step_m [m]", 1e2);
  requirePositive(p.odometry_max_gap_s, "odometry_max_gap_s [s]", 60.0);
  requirePositive(p.registration_min_std_m, "registration_min_std_m [m]", 1e2);
  requirePositive(p.map_start_std_m, "map_start_std_m [m]", 1e2);
  if (p.solver_max_iterations < 1 || p.solver_max_iterations > 1000)
    throw std::invalid_argument("smoother parameter solver_max_iterations = " +
                                std::to_string(p.solver_max_iterations) + " is outside [1, 1000]");
  if (p.grid_step_s > 0.1 * p.offset_time_constant_s)
    throw std::invalid_argument(
        "smoother parameter grid_step_s must be at most a tenth of offset_time_constant_s (the "
        "offset is taken as constant within a grid cell)");
}

}  // namespace asv_map_anchoring
