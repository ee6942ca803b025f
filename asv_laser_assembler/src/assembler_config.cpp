#include "asv_laser_assembler/assembler_config.h"

#include <cmath>
#include <sstream>
#include <vector>

#include "asv_common/strict_config.h"

namespace asv_laser_assembler {

Eigen::Matrix3d rotationFromRpy(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

std::string AssemblerConfig::validate() const {
  std::ostringstream err;
  if (!base_to_mount.matrix().allFinite()) err << "base_to_mount not finite; ";
  if (!axis_to_laser.matrix().allFinite()) err << "axis_to_laser not finite; ";
  if (!nod_axis_in_mount.allFinite() || std::abs(nod_axis_in_mount.norm() - 1.0) > 1e-9) {
    err << "nod_axis_in_mount must be a unit vector; ";
  }
  if (!std::isfinite(encoder_zero)) err << "encoder_zero not finite; ";
  if (!std::isfinite(encoder_scale) || encoder_scale == 0.0)
    err << "encoder_scale must be non-zero; ";
  if (!std::isfinite(encoder_time_offset)) err << "encoder_time_offset not finite; ";
  if (!(max_scan_duration > 0.0)) err << "max_scan_duration must be > 0; ";
  if (!(range_min >= 0.0) || !(range_max > range_min)) err << "need 0 <= range_min < range_max; ";
  if (!(max_encoder_gap > 0.0)) err << "max_encoder_gap must be > 0; ";
  if (!(stall_timeout > 0.0)) err << "stall_timeout must be > 0; ";
  if (!(stall_tolerance >= 0.0)) err << "stall_tolerance must be >= 0; ";
  if (!(max_encoder_rate > 0.0)) err << "max_encoder_rate must be > 0; ";
  if (!(max_pose_gap > 0.0)) err << "max_pose_gap must be > 0; ";
  if (!(reversal_hysteresis > 0.0)) err << "reversal_hysteresis must be > 0; ";
  if (min_sweep_points < 1) err << "min_sweep_points must be >= 1; ";
  if (!(max_sweep_gap > 0.0)) err << "max_sweep_gap must be > 0; ";
  if (!(max_sweep_duration > 0.0)) err << "max_sweep_duration must be > 0; ";
  return err.str();
}

namespace {

Eigen::Isometry3d readTransform(asv_common::StrictConfig* cfg, const std::string& key) {
  const std::vector<double> t = cfg->getDoubleVector(key + ".translation", 3, -100.0, 100.0);
  const std::vector<double> rpy = cfg->getDoubleVector(key + ".rpy", 3, -M_PI, M_PI);
  Eigen::Isometry3d transform = Eigen::Isometry3d::Identity();
  if (t.size() == 3 && rpy.size() == 3) {
    transform.translation() = Eigen::Vector3d(t[0], t[1], t[2]);
    transform.linear() = rotationFromRpy(rpy[0], rpy[1], rpy[2]);
  }
  return transform;
}

}  // namespace

AssemblerConfig readAssemblerConfig(asv_common::StrictConfig* cfg) {
  AssemblerConfig c;
  c.base_to_mount = readTransform(cfg, "calibration.base_to_mount");
  const std::vector<double> axis =
      cfg->getDoubleVector("calibration.nod_axis_in_mount", 3, -1.0, 1.0);
  if (axis.size() == 3) {
    const Eigen::Vector3d a(axis[0], axis[1], axis[2]);
    if (a.norm() < 0.5) {
      cfg->addError("calibration.nod_axis_in_mount", "must be a (near) unit vector");
    } else {
      c.nod_axis_in_mount = a.normalized();
    }
  }
  c.encoder_zero = cfg->getDouble("calibration.encoder_zero", -2.0 * M_PI, 2.0 * M_PI);
  c.encoder_scale = cfg->getDouble("calibration.encoder_scale", -10.0, 10.0);
  if (c.encoder_scale == 0.0) cfg->addError("calibration.encoder_scale", "must not be 0");
  c.encoder_time_offset = cfg->getDouble("calibration.encoder_time_offset", -1.0, 1.0);
  c.axis_to_laser = readTransform(cfg, "calibration.axis_to_laser");

  c.max_scan_duration = cfg->getDouble("scan.max_duration", 1e-4, 1.0);
  c.range_min = cfg->getDouble("scan.range_min", 0.0, 1000.0);
  c.range_max = cfg->getDouble("scan.range_max", 0.0, 1000.0);
  if (c.range_max <= c.range_min) cfg->addError("scan.range_max", "must exceed scan.range_min");
  c.no_return_rays = cfg->getBool("scan.no_return_rays");

  c.max_encoder_gap = cfg->getDouble("encoder.max_gap", 1e-4, 10.0);
  c.stall_timeout = cfg->getDouble("encoder.stall_timeout", 1e-3, 100.0);
  c.stall_tolerance = cfg->getDouble("encoder.stall_tolerance", 0.0, 0.1);
  c.max_encoder_rate = cfg->getDouble("encoder.max_rate", 1e-3, 1000.0);
  c.max_pose_gap = cfg->getDouble("pose.max_gap", 1e-4, 10.0);

  c.sweep_mode = cfg->getString("sweep.mode", {"half", "full"}) == "full" ? SweepMode::kFull
                                                                          : SweepMode::kHalf;
  c.reversal_hysteresis = cfg->getDouble("sweep.reversal_hysteresis", 1e-6, 1.0);
  c.min_sweep_points = cfg->getInt("sweep.min_points", 1, 100000000);
  c.max_sweep_gap = cfg->getDouble("sweep.max_gap", 1e-3, 3600.0);
  c.max_sweep_duration = cfg->getDouble("sweep.max_duration", 0.1, 3600.0);
  return c;
}

NodeOptions readNodeOptions(asv_common::StrictConfig* cfg) {
  NodeOptions o;
  o.fixed_frame = cfg->getString("ros.fixed_frame");
  o.base_frame = cfg->getString("ros.base_frame");
  o.mount_frame = cfg->getString("ros.mount_frame");
  o.mount_from_tf = cfg->getBool("ros.mount_from_tf");
  o.tf_sample_period = cfg->getDouble("ros.tf_sample_period", 1e-4, 0.1);
  o.tf_wait = cfg->getDouble("ros.tf_wait", 0.0, 10.0);
  o.buffer_duration = cfg->getDouble("ros.buffer_duration", 0.5, 3600.0);
  o.max_stamp_lead = cfg->getDouble("ros.max_stamp_lead", 1e-3, 3600.0);
  o.max_backward_jump = cfg->getDouble("ros.max_backward_jump", 1e-3, 3600.0);
  o.diagnostics_period = cfg->getDouble("ros.diagnostics_period", 0.01, 3600.0);
  for (const char* key : {"ros.fixed_frame", "ros.base_frame", "ros.mount_frame"}) {
    if (cfg->has(key) && cfg->getString(key).empty()) cfg->addError(key, "must not be empty");
  }
  return o;
}

}  // namespace asv_laser_assembler
