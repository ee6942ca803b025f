// libFuzzer target: the encoder / pose / scan path of asv_laser_assembler::LaserAssembler.
//
// The bytes are decoded into a sequence of operations (encoder samples, pose samples, scans,
// flush, discard, new mount) with arbitrary values, including NaN/Inf, huge time increments and
// intensity arrays of the wrong size. The core must neither crash nor throw.
#include <fuzzer/FuzzedDataProvider.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "asv_laser_assembler/laser_assembler.h"

namespace {

using asv_laser_assembler::AssemblerConfig;
using asv_laser_assembler::LaserAssembler;
using asv_laser_assembler::ScanView;

double pickDouble(FuzzedDataProvider* in, double lo, double hi) {
  switch (in->ConsumeIntegralInRange<int>(0, 11)) {
    case 0:
      return std::numeric_limits<double>::quiet_NaN();
    case 1:
      return std::numeric_limits<double>::infinity();
    case 2:
      return -std::numeric_limits<double>::infinity();
    case 3:
      return 0.0;
    case 4:
      return -0.0;
    case 5:
      return std::numeric_limits<double>::max();
    case 6:
      return std::numeric_limits<double>::denorm_min();
    case 7:
      return in->ConsumeFloatingPoint<double>();  // any finite value
    default:
      return in->ConsumeFloatingPointInRange<double>(lo, hi);
  }
}

float pickFloat(FuzzedDataProvider* in, float lo, float hi) {
  switch (in->ConsumeIntegralInRange<int>(0, 7)) {
    case 0:
      return std::numeric_limits<float>::quiet_NaN();
    case 1:
      return std::numeric_limits<float>::infinity();
    case 2:
      return -std::numeric_limits<float>::infinity();
    case 3:
      return std::numeric_limits<float>::max();
    default:
      return in->ConsumeFloatingPointInRange<float>(lo, hi);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzedDataProvider in(data, size);
  AssemblerConfig config;
  config.sweep_mode = in.ConsumeBool() ? asv_laser_assembler::SweepMode::kHalf
                                       : asv_laser_assembler::SweepMode::kFull;
  config.min_sweep_points = in.ConsumeIntegralInRange<int>(0, 50);
  if (in.ConsumeBool()) {
    config.encoder_scale = pickDouble(&in, -2.0, 2.0);
    config.encoder_zero = pickDouble(&in, -1.0, 1.0);
    config.encoder_time_offset = pickDouble(&in, -1.0, 1.0);
    config.max_scan_duration = pickDouble(&in, 0.0, 1.0);
    config.max_encoder_gap = pickDouble(&in, 0.0, 1.0);
    config.max_pose_gap = pickDouble(&in, 0.0, 1.0);
    config.stall_timeout = pickDouble(&in, 0.0, 1.0);
    config.stall_tolerance = pickDouble(&in, 0.0, 0.1);
    config.reversal_hysteresis = pickDouble(&in, 0.0, 0.1);
    config.range_min = pickDouble(&in, 0.0, 1.0);
    config.range_max = pickDouble(&in, 0.0, 50.0);
  }
  if (!config.validate().empty()) return 0;  // the constructor documents invalid_argument
  LaserAssembler assembler(config);

  std::vector<float> ranges, intensities;
  while (in.remaining_bytes() > 0) {
    switch (in.ConsumeIntegralInRange<int>(0, 9)) {
      case 0:
      case 1:
      case 2:
        assembler.addEncoderSample(pickDouble(&in, 0.0, 10.0), pickDouble(&in, -1.0, 1.0));
        break;
      case 3:
      case 4: {
        const double t = pickDouble(&in, 0.0, 10.0);
        const Eigen::Vector3d p(pickDouble(&in, -100, 100), pickDouble(&in, -100, 100),
                                pickDouble(&in, -100, 100));
        const Eigen::Quaterniond q(pickDouble(&in, -1, 1), pickDouble(&in, -1, 1),
                                   pickDouble(&in, -1, 1), pickDouble(&in, -1, 1));
        assembler.addPoseSample(t, p, q);
        break;
      }
      case 5:
      case 6:
      case 7: {
        ScanView scan;
        scan.stamp = pickDouble(&in, 0.0, 10.0);
        scan.angle_min = pickDouble(&in, -3.2, 3.2);
        scan.angle_increment = pickDouble(&in, -0.01, 0.01);
        scan.time_increment = pickDouble(&in, 0.0, 1e-4);
        scan.range_min = pickDouble(&in, 0.0, 1.0);
        scan.range_max = pickDouble(&in, 0.0, 60.0);
        const std::size_t n = in.ConsumeIntegralInRange<std::size_t>(0, 1100);
        ranges.assign(n, 0.f);
        for (std::size_t i = 0; i < n && in.remaining_bytes() > 0; ++i)
          ranges[i] = pickFloat(&in, 0.f, 40.f);
        // Intensities: none, one per beam, or a mismatched count.
        std::size_t ni = 0;
        switch (in.ConsumeIntegralInRange<int>(0, 2)) {
          case 0:
            ni = 0;
            break;
          case 1:
            ni = n;
            break;
          default:
            ni = in.ConsumeIntegralInRange<std::size_t>(0, 1200);
        }
        intensities.assign(ni, 0.f);
        for (std::size_t i = 0; i < ni && in.remaining_bytes() > 0; ++i)
          intensities[i] = pickFloat(&in, 0.f, 1e4f);
        scan.ranges = ranges.data();
        scan.num_ranges = n;
        scan.intensities = intensities.empty() ? nullptr : intensities.data();
        scan.num_intensities = ni;
        assembler.addScan(scan);
        break;
      }
      case 8:
        if (in.ConsumeBool()) assembler.flush();
        for (const auto& sweep : assembler.takeSweeps()) (void)sweep.points.size();
        break;
      default:
        if (in.ConsumeBool()) {
          assembler.discardBefore(pickDouble(&in, 0.0, 10.0));
        } else {
          Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
          t.translation() = Eigen::Vector3d(pickDouble(&in, -2, 2), 0.0, pickDouble(&in, -2, 2));
          t.linear() = asv_laser_assembler::rotationFromRpy(
              pickDouble(&in, -3, 3), pickDouble(&in, -3, 3), pickDouble(&in, -3, 3));
          assembler.setBaseToMount(t);
        }
    }
  }
  assembler.flush();
  for (const auto& sweep : assembler.takeSweeps()) (void)sweep.points.size();
  return 0;
}
