// Synthetic scenes with known truth for the unit tests: axis-aligned boxes (a boathouse, sheds,
// pier posts) on a ground plane, seen by a simulated 3D laser through exact ray casting (so that
// occlusion and sampling differ from sweep to sweep like in a real scan).
#pragma once

#include "asv_map_maintenance/sweep.h"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <string>
#include <vector>

namespace asv_test {

struct Box {
  Eigen::Vector3f min;  // [m]
  Eigen::Vector3f max;  // [m]
};

struct Scene {
  std::vector<Box> boxes;
  bool has_ground = true;
  float ground_half_extent_m = 40.f;  // [m] ground is the square |x|,|y| < this at z = 0
};

/// Boathouse-like boxes and posts on ground: well-conditioned for registration.
Scene harbourScene();
/// One wall and nothing else: point-to-plane ICP cannot observe sliding along it.
Scene singleWallScene();

struct ScanPattern {
  float azimuth_step_rad = 0.01f;
  float elevation_min_rad = -0.5f;
  float elevation_max_rad = 0.3f;
  float elevation_step_rad = 0.01f;
  float max_range_m = 40.f;
  float range_noise_m = 0.0f;  // [m] Gaussian noise along the ray (fixed seed)
  unsigned seed = 7;
  bool keep_misses = false;  // misses become Sweep::no_return_* rays ending at max_range_m
};

/// Casts the pattern from a sensor origin that moves linearly from origin_start to origin_end
/// over the sweep (elevation-major order, like a nodding laser). Misses are dropped, or kept as
/// rays without return (pattern.keep_misses).
asv_map_maintenance::Sweep castSweep(const Scene& scene, const Eigen::Vector3f& origin_start,
                                     const Eigen::Vector3f& origin_end, const ScanPattern& pattern,
                                     double stamp_s);

/// Points on the visible surfaces (ground and box sides/tops) on a grid of `spacing_m` [m], with
/// their exact normals: a map of known geometry without ray casting (benchmarks).
void sampleSurfaces(const Scene& scene, float spacing_m, std::vector<Eigen::Vector3f>* points,
                    std::vector<Eigen::Vector3f>* normals);

/// Shared-data folder: $ASV_SHARED_DIR, else the CMake default; empty if absent.
std::string sharedDir();
/// The folder sharedDir() looks for (for messages).
std::string sharedDirCandidate();

}  // namespace asv_test
