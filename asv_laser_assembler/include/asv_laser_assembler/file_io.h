// Files written by the bag tool and the pole experiment: sweeps as PCD/PLY, TUM trajectories,
// text. Every writer goes through a temporary file and a rename, so a reader never sees half a
// file; readers report the line or field that is wrong instead of guessing.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "asv_laser_assembler/types.h"

namespace asv_laser_assembler {

class FileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Writes `contents` to `path` atomically (temp file in the same folder + rename).
void writeFileAtomically(const std::string& path, const std::string& contents);

/// Binary PCD v0.7 with fields x y z intensity t_offset origin_x origin_y origin_z (float32).
void writeSweepPcd(const std::string& path, const Sweep& sweep);
/// Binary little-endian PLY with the same properties.
void writeSweepPly(const std::string& path, const Sweep& sweep);
/// Reads back a file written by writeSweepPcd (t_offset etc. restored; start_time unknown = 0).
Sweep readSweepPcd(const std::string& path);

struct TrajectorySample {
  double time;                     ///< [s]
  Eigen::Vector3d position;        ///< [m]
  Eigen::Quaterniond orientation;  ///< fixed <- body
  EIGEN_MAKE_ALIGNED_OPERATOR_NEW
};
using Trajectory = std::vector<TrajectorySample, Eigen::aligned_allocator<TrajectorySample>>;

/// TUM format: "t x y z qx qy qz qw" per line, '#' comments. Throws FileError naming the line of
/// a malformed, non-finite or time-disordered entry.
Trajectory readTumTrajectory(const std::string& path);

}  // namespace asv_laser_assembler
