#include "asv_simulation/shore_scene.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace asv_simulation {
namespace {

constexpr double kNoHit = std::numeric_limits<double>::infinity();

// Ray / oriented box (slab method in the box frame); returns the entry distance.
double intersectBox(const ShoreScene::Box& b, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                    Eigen::Vector3d* normal) {
  const double c = b.cos_yaw, s = b.sin_yaw;
  const Eigen::Vector3d rel = o - b.center;
  const Eigen::Vector3d ol(c * rel.x() + s * rel.y(), -s * rel.x() + c * rel.y(), rel.z());
  const Eigen::Vector3d dl(c * d.x() + s * d.y(), -s * d.x() + c * d.y(), d.z());
  double t_near = -kNoHit, t_far = kNoHit;
  int axis_near = 0;
  double sign_near = 1.0;
  for (int a = 0; a < 3; ++a) {
    if (std::abs(dl(a)) < 1e-12) {
      if (std::abs(ol(a)) > b.half_size(a)) return kNoHit;
      continue;
    }
    double t1 = (-b.half_size(a) - ol(a)) / dl(a), t2 = (b.half_size(a) - ol(a)) / dl(a);
    double entry_sign = -1.0;  // entering through the -a face
    if (t1 > t2) {
      std::swap(t1, t2);
      entry_sign = 1.0;
    }
    if (t1 > t_near) {
      t_near = t1;
      axis_near = a;
      sign_near = entry_sign;
    }
    t_far = std::min(t_far, t2);
    if (t_near > t_far || t_far < 0.0) return kNoHit;
  }
  if (t_near < 0.0) return kNoHit;  // origin inside the box: no return from inside
  Eigen::Vector3d nl = Eigen::Vector3d::Zero();
  nl(axis_near) = sign_near;
  *normal = Eigen::Vector3d(c * nl.x() - s * nl.y(), s * nl.x() + c * nl.y(), nl.z());
  return t_near;
}

double intersectCylinder(const ShoreScene::Cylinder& cyl, const Eigen::Vector3d& o,
                         const Eigen::Vector3d& d, Eigen::Vector3d* normal) {
  const Eigen::Vector2d rel = o.head<2>() - cyl.axis_xy;
  const Eigen::Vector2d dh = d.head<2>();
  const double a = dh.squaredNorm();
  if (a < 1e-14) return kNoHit;
  const double b = rel.dot(dh), c = rel.squaredNorm() - cyl.radius_m * cyl.radius_m;
  const double disc = b * b - a * c;
  if (disc < 0.0) return kNoHit;
  const double t = (-b - std::sqrt(disc)) / a;
  if (t < 0.0) return kNoHit;
  const double z = o.z() + t * d.z();
  if (z < cyl.bottom_z_m || z > cyl.top_z_m) return kNoHit;
  const Eigen::Vector2d n = (rel + t * dh) / cyl.radius_m;
  *normal = Eigen::Vector3d(n.x(), n.y(), 0.0);
  return t;
}

double intersectSphere(const ShoreScene::Sphere& sp, const Eigen::Vector3d& o,
                       const Eigen::Vector3d& d, Eigen::Vector3d* normal) {
  const Eigen::Vector3d rel = o - sp.center;
  const double b = rel.dot(d), c = rel.squaredNorm() - sp.radius_m * sp.radius_m;
  const double disc = b * b - c;
  if (disc < 0.0) return kNoHit;
  const double t = -b - std::sqrt(disc);
  if (t < 0.0) return kNoHit;
  *normal = (rel + t * d) / sp.radius_m;
  return t;
}

}  // namespace

int ShoreScene::addMaterial(const SurfaceMaterial& m) {
  materials_.push_back(m);
  return static_cast<int>(materials_.size()) - 1;
}

int ShoreScene::materialIndex(const std::string& name) const {
  for (std::size_t i = 0; i < materials_.size(); ++i) {
    if (materials_[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

// The harbour of the paper's Fig. 7, laid out north of the simulated round trip (map ENU).
ShoreScene::ShoreScene(const std::string& session) {
  const bool april = session == "april";
  if (!april && session != "october") {
    throw std::invalid_argument("ShoreScene: unknown session '" + session + "' (october or april)");
  }
  // Intensities in Hokuyo counts; the retro-reflective tape returns about ten times more.
  const int grass = addMaterial({"shore", 1800.0, 0.025, 1.0});
  const int wall = addMaterial({"boathouse", 3000.0, 0.015, 1.0});
  const int bark = addMaterial({"tree_trunk", 1500.0, 0.02, 1.0});
  const int foliage = addMaterial({"tree_crown", 1200.0, 0.05, 0.6});
  // Bare in October the willow shows only its hanging branches; leafy in April it is dense.
  const int willow = addMaterial({"willow", 1100.0, 0.05, april ? 0.85 : 0.15});
  const int hull = addMaterial({"moored_boat", 2500.0, 0.015, 1.0});
  const int pontoon = addMaterial({"pontoon", 2000.0, 0.015, 1.0});
  const int tape = addMaterial({"reflective_pole", 20000.0, 0.008, 1.0});

  shore_ = SlopedShore{78.0, 12.0 * 3.14159265358979323846 / 180.0, grass};
  // Boathouse on the waterline: straight walls, square corners, 10 x 6 x 4 m.
  boxes_.push_back({Eigen::Vector3d(110.0, 81.0, 2.0), 0.0, Eigen::Vector3d(5.0, 3.0, 2.0), wall});
  // Moored boat (3 x 1.4 x 0.8 m, 0.3 m above the water), swung by the wind between sessions.
  if (april) {
    boxes_.push_back(
        {Eigen::Vector3d(138.0, 74.0, 0.3), -0.5, Eigen::Vector3d(1.5, 0.7, 0.4), hull});
  } else {
    boxes_.push_back(
        {Eigen::Vector3d(132.0, 74.5, 0.3), 0.3, Eigen::Vector3d(1.5, 0.7, 0.4), hull});
  }
  // Pontoon with the pole of the pole experiment, wrapped in reflective tape.
  boxes_.push_back(
      {Eigen::Vector3d(45.0, 70.0, 0.15), 0.0, Eigen::Vector3d(1.5, 1.0, 0.15), pontoon});
  cylinders_.push_back({Eigen::Vector2d(45.0, 70.0), 0.05, 0.3, 2.8, tape});
  // Large trees behind the harbour (the GPS shading of the paper) and the willow at the front.
  const double trees[][3] = {{85.0, 90.0, 6.0},
                             {95.0, 94.0, 7.0},
                             {125.0, 92.0, 6.5},
                             {150.0, 88.0, 5.5},
                             {175.0, 94.0, 7.5}};
  for (const auto& t : trees) {
    const double ground = (t[1] - shore_.waterline_north_m) * std::tan(shore_.slope_rad);
    cylinders_.push_back({Eigen::Vector2d(t[0], t[1]), 0.3, ground - 0.5, ground + t[2], bark});
    spheres_.push_back({Eigen::Vector3d(t[0], t[1], ground + t[2] + 2.5), 3.5, foliage});
  }
  cylinders_.push_back({Eigen::Vector2d(165.0, 80.0), 0.4, -0.5, 4.5, bark});
  spheres_.push_back({Eigen::Vector3d(165.0, 79.0, 4.0), 4.0, willow});
  for (Box& b : boxes_) {
    b.cos_yaw = std::cos(b.yaw_rad);
    b.sin_yaw = std::sin(b.yaw_rad);
  }
  shore_.normal_map = Eigen::Vector3d(0.0, -std::sin(shore_.slope_rad), std::cos(shore_.slope_rad));
}

namespace {

Eigen::Vector3d cylinderCenter(const ShoreScene::Cylinder& c) {
  return Eigen::Vector3d(c.axis_xy.x(), c.axis_xy.y(), 0.5 * (c.bottom_z_m + c.top_z_m));
}
double cylinderRadius(const ShoreScene::Cylinder& c) {
  return std::hypot(c.radius_m, 0.5 * (c.top_z_m - c.bottom_z_m));
}

}  // namespace

ShoreScene::Candidates ShoreScene::near(const Eigen::Vector3d& center, double radius_m) const {
  Candidates c;
  for (std::size_t i = 0; i < boxes_.size(); ++i) {
    if ((boxes_[i].center - center).norm() <= radius_m + boxes_[i].half_size.norm())
      c.boxes.push_back(i);
  }
  for (std::size_t i = 0; i < cylinders_.size(); ++i) {
    if ((cylinderCenter(cylinders_[i]) - center).norm() <=
        radius_m + cylinderRadius(cylinders_[i])) {
      c.cylinders.push_back(i);
    }
  }
  for (std::size_t i = 0; i < spheres_.size(); ++i) {
    if ((spheres_[i].center - center).norm() <= radius_m + spheres_[i].radius_m)
      c.spheres.push_back(i);
  }
  return c;
}

RayHit ShoreScene::cast(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double max_range_m,
                        Rng* rng, const Candidates* candidates) const {
  RayHit best;
  double best_t = max_range_m;
  auto consider = [&](double t, const Eigen::Vector3d& normal, int material) {
    if (t < best_t) {
      best_t = t;
      best.hit = true;
      best.water = false;
      best.normal_map = normal;
      best.material = material;
    }
  };
  Eigen::Vector3d n = Eigen::Vector3d::UnitZ();
  // Bounding spheres skip what is out of reach or behind the scanner.
  auto reachable = [&](const Eigen::Vector3d& center, double radius) {
    const Eigen::Vector3d rel = center - o;
    const double along = rel.dot(d);
    if (along < -radius) return false;
    const double reach = best_t + radius;
    return rel.squaredNorm() <= reach * reach && (rel - along * d).squaredNorm() <= radius * radius;
  };
  const Candidates* all = candidates;
  Candidates everything;
  if (all == nullptr) {
    everything = near(o, 1e9);
    all = &everything;
  }
  for (int i : all->boxes) {
    const Box& b = boxes_[i];
    if (reachable(b.center, b.half_size.norm())) consider(intersectBox(b, o, d, &n), n, b.material);
  }
  for (int i : all->cylinders) {
    const Cylinder& c = cylinders_[i];
    if (reachable(cylinderCenter(c), cylinderRadius(c))) {
      consider(intersectCylinder(c, o, d, &n), n, c.material);
    }
  }
  // Shore plane through the waterline: normal (0, -sin, cos); only above the water counts.
  const Eigen::Vector3d& shore_normal = shore_.normal_map;
  const Eigen::Vector3d shore_point(0.0, shore_.waterline_north_m, 0.0);
  const double denominator = shore_normal.dot(d);
  if (denominator < -1e-12) {
    const double t = shore_normal.dot(shore_point - o) / denominator;
    if (t >= 0.0 && o.z() + t * d.z() >= 0.0) consider(t, shore_normal, shore_.material);
  }
  // Water: a diffuse return never comes back from a calm surface at grazing angles.
  if (d.z() < -1e-12) {
    const double t = -o.z() / d.z();
    if (t >= 0.0 && t < best_t) {
      best_t = t;
      best.hit = false;
      best.water = true;
    }
  }
  // Porous crowns: each is a chance to stop the ray in front of the solid hit found so far.
  for (int i : all->spheres) {
    const Sphere& s = spheres_[i];
    if (!reachable(s.center, s.radius_m)) continue;
    const double t = intersectSphere(s, o, d, &n);
    if (t < best_t && rng->uniform() < materials_[s.material].hit_probability)
      consider(t, n, s.material);
  }
  best.range_m = best_t;
  if (!best.hit) best.range_m = best.water ? best_t : max_range_m;
  return best;
}

namespace {

// Distance from p to the surface of a solid oriented box (inside points: to the nearest face).
double distanceToBox(const ShoreScene::Box& b, const Eigen::Vector3d& p) {
  const Eigen::Vector3d rel = p - b.center;
  const Eigen::Vector3d local(b.cos_yaw * rel.x() + b.sin_yaw * rel.y(),
                              -b.sin_yaw * rel.x() + b.cos_yaw * rel.y(), rel.z());
  const Eigen::Vector3d outside = (local.cwiseAbs() - b.half_size).cwiseMax(0.0);
  if (outside.squaredNorm() > 0.0) return outside.norm();
  return (b.half_size - local.cwiseAbs()).minCoeff();
}

// Distance from p to the surface of a solid vertical cylinder.
double distanceToCylinder(const ShoreScene::Cylinder& c, const Eigen::Vector3d& p) {
  const double radial = (p.head<2>() - c.axis_xy).norm() - c.radius_m;  // < 0 inside
  const double below = c.bottom_z_m - p.z(), above = p.z() - c.top_z_m;
  const double axial = std::max(below, above);  // < 0 between the caps
  if (radial <= 0.0 && axial <= 0.0) return -std::max(radial, axial);
  return std::hypot(std::max(radial, 0.0), std::max(axial, 0.0));
}

}  // namespace

ShoreScene::NearestSurface ShoreScene::nearestSurface(const Eigen::Vector3d& p) const {
  NearestSurface best;
  best.distance_m = std::numeric_limits<double>::infinity();
  const auto consider = [&](double distance_m, int material, int box) {
    if (distance_m < best.distance_m) best = NearestSurface{distance_m, material, box};
  };
  // The shore above the water: the half-plane north of the waterline.
  const Eigen::Vector3d waterline_point(p.x(), shore_.waterline_north_m, 0.0);
  const double along_slope =
      (p - waterline_point)
          .dot(Eigen::Vector3d(0.0, std::cos(shore_.slope_rad), std::sin(shore_.slope_rad)));
  consider(along_slope >= 0.0 ? std::abs(shore_.normal_map.dot(p - waterline_point))
                              : (p - waterline_point).norm(),
           shore_.material, -1);
  for (std::size_t i = 0; i < boxes_.size(); ++i) {
    consider(distanceToBox(boxes_[i], p), boxes_[i].material, static_cast<int>(i));
  }
  for (const Cylinder& c : cylinders_) consider(distanceToCylinder(c, p), c.material, -1);
  for (const Sphere& s : spheres_)
    consider(std::abs((p - s.center).norm() - s.radius_m), s.material, -1);
  return best;
}

}  // namespace asv_simulation
