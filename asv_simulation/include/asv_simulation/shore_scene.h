// The shore the nodding laser sees, built from analytic primitives (planes, boxes, vertical
// cylinders, spheres) so that ray casting stays fast. Frame: map (ENU), water surface at z = 0.
#pragma once

#include <Eigen/Geometry>
#include <cstddef>
#include <string>
#include <vector>

#include "asv_simulation/random.h"

namespace asv_simulation {

/// What a surface is made of: it sets the return intensity and the range noise.
struct SurfaceMaterial {
  std::string name;
  double intensity = 1000.0;        // return at normal incidence [Hokuyo counts]
  double range_noise_std_m = 0.02;  // [m]
  double hit_probability = 1.0;     // < 1: porous (foliage, hanging branches) [-]
};

struct RayHit {
  bool hit = false;
  bool water = false;  // the ray reached the water first: no return
  double range_m = 0.0;
  Eigen::Vector3d normal_map = Eigen::Vector3d::UnitZ();
  int material = -1;
};

class ShoreScene {
 public:
  /// `session` selects the seasonal variant: "october" (bare willow, boat moored one way) or
  /// "april" (leafy willow, boat swung round); any other label throws std::invalid_argument.
  explicit ShoreScene(const std::string& session);

  /// Nearest surface along origin + t * direction (unit), t in [0, max_range]; porous
  /// surfaces let a ray through with probability 1 - hit_probability (drawn from `rng`).
  /// Indices of the primitives whose bounding spheres come within `radius_m` of `center_map`.
  struct Candidates {
    std::vector<int> boxes, cylinders, spheres;
  };
  Candidates near(const Eigen::Vector3d& center_map, double radius_m) const;
  /// With `candidates` only those primitives are tested (a scan's origin barely moves, so the
  /// laser selects them once per scan); the water and the shore plane are always tested.
  RayHit cast(const Eigen::Vector3d& origin_map, const Eigen::Vector3d& direction_map,
              double max_range_m, Rng* rng, const Candidates* candidates = nullptr) const;
  const SurfaceMaterial& material(int index) const { return materials_[index]; }
  std::size_t materialCount() const { return materials_.size(); }

  /// The surface closest to a point: the truth a map point is scored against (every surface the
  /// laser can return from; the water returns nothing and is not one). The shore counts above
  /// the water only.
  struct NearestSurface {
    double distance_m = 0.0;  // [m] to the closest point of that surface
    int material = -1;        // index into material()
    int box = -1;             // index into boxes() when the surface is a box, else -1
  };
  NearestSurface nearestSurface(const Eigen::Vector3d& point_map) const;
  int materialIndex(const std::string& name) const;

  // Primitives are public so tests can aim at them.
  struct Box {  // oriented box: centre, yaw about map z, half sizes
    Eigen::Vector3d center;
    double yaw_rad;
    Eigen::Vector3d half_size;
    int material;
    double cos_yaw = 1.0, sin_yaw = 0.0;  // cached by the constructor
  };
  struct Cylinder {  // vertical: axis through (x, y), z from bottom to top
    Eigen::Vector2d axis_xy;
    double radius_m, bottom_z_m, top_z_m;
    int material;
  };
  struct Sphere {
    Eigen::Vector3d center;
    double radius_m;
    int material;
  };
  struct SlopedShore {  // z = (y - waterline_y) tan(slope) north of the waterline
    double waterline_north_m, slope_rad;
    int material;
    Eigen::Vector3d normal_map = Eigen::Vector3d::UnitZ();  // cached by the constructor
  };
  const std::vector<Box>& boxes() const { return boxes_; }
  const std::vector<Cylinder>& cylinders() const { return cylinders_; }
  const std::vector<Sphere>& spheres() const { return spheres_; }
  const SlopedShore& shore() const { return shore_; }

 private:
  int addMaterial(const SurfaceMaterial& m);

  std::vector<SurfaceMaterial> materials_;
  std::vector<Box> boxes_;
  std::vector<Cylinder> cylinders_;
  std::vector<Sphere> spheres_;
  SlopedShore shore_{};
};

}  // namespace asv_simulation
