#include "test_scenes.h"

#include <sys/stat.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <random>

namespace asv_test {

Scene harbourScene() {
  Scene s;
  // Boathouse, shed, workshop, and posts of a pier: walls facing every horizontal direction.
  s.boxes.push_back({{6.f, 3.f, 0.f}, {16.f, 9.f, 4.f}});
  s.boxes.push_back({{-9.f, 6.f, 0.f}, {-5.f, 10.f, 3.f}});
  s.boxes.push_back({{-12.f, -10.f, 0.f}, {-4.f, -7.f, 5.f}});
  s.boxes.push_back({{4.f, -12.f, 0.f}, {7.f, -6.f, 2.5f}});
  for (int i = 0; i < 5; ++i) {
    const float x = -2.f + 2.5f * static_cast<float>(i);
    s.boxes.push_back({{x, -3.f, 0.f}, {x + 0.3f, -2.7f, 1.5f}});
  }
  return s;
}

Scene singleWallScene() {
  Scene s;
  s.has_ground = false;
  s.boxes.push_back({{8.f, -30.f, -5.f}, {8.5f, 30.f, 10.f}});
  return s;
}

namespace {
// Slab test; returns the entry distance along the ray or +inf.
float hitBox(const Box& b, const Eigen::Vector3f& o, const Eigen::Vector3f& d) {
  float t0 = 0.f;
  float t1 = std::numeric_limits<float>::infinity();
  for (int a = 0; a < 3; ++a) {
    if (std::fabs(d[a]) < 1e-9f) {
      if (o[a] < b.min[a] || o[a] > b.max[a]) return std::numeric_limits<float>::infinity();
      continue;
    }
    float ta = (b.min[a] - o[a]) / d[a];
    float tb = (b.max[a] - o[a]) / d[a];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return std::numeric_limits<float>::infinity();
  }
  return t0 > 1e-4f ? t0 : std::numeric_limits<float>::infinity();
}
}  // namespace

asv_map_maintenance::Sweep castSweep(const Scene& scene, const Eigen::Vector3f& origin_start,
                                     const Eigen::Vector3f& origin_end, const ScanPattern& p,
                                     double stamp_s) {
  asv_map_maintenance::Sweep sweep;
  sweep.stamp_s = stamp_s;
  std::mt19937 rng(p.seed);
  std::normal_distribution<float> noise(0.f, 1.f);
  const int n_el = static_cast<int>(std::floor((p.elevation_max_rad - p.elevation_min_rad) /
                                               p.elevation_step_rad)) +
                   1;
  const int n_az =
      static_cast<int>(std::floor(2.f * static_cast<float>(M_PI) / p.azimuth_step_rad));
  const float sweep_duration_s = 2.f;
  for (int ie = 0; ie < n_el; ++ie) {
    const float el = p.elevation_min_rad + p.elevation_step_rad * static_cast<float>(ie);
    const float frac = n_el > 1 ? static_cast<float>(ie) / static_cast<float>(n_el - 1) : 0.f;
    const Eigen::Vector3f o = origin_start + frac * (origin_end - origin_start);
    for (int ia = 0; ia < n_az; ++ia) {
      const float az = p.azimuth_step_rad * static_cast<float>(ia);
      const Eigen::Vector3f d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az),
                              std::sin(el));
      float best = std::numeric_limits<float>::infinity();
      for (const auto& b : scene.boxes) best = std::min(best, hitBox(b, o, d));
      if (scene.has_ground && d.z() < -1e-6f) {
        const float t = -o.z() / d.z();
        const Eigen::Vector3f g = o + t * d;
        if (t > 0.f && std::fabs(g.x()) < scene.ground_half_extent_m &&
            std::fabs(g.y()) < scene.ground_half_extent_m) {
          best = std::min(best, t);
        }
      }
      if (!(best <= p.max_range_m)) {
        if (p.keep_misses) {
          sweep.no_return_ends.push_back(o + p.max_range_m * d);
          sweep.no_return_origins.push_back(o);
        }
        continue;
      }
      const float r = best + (p.range_noise_m > 0.f ? p.range_noise_m * noise(rng) : 0.f);
      sweep.points.push_back(o + r * d);
      sweep.origins.push_back(o);
      sweep.time_offsets_s.push_back(frac * sweep_duration_s);
    }
  }
  return sweep;
}

void sampleSurfaces(const Scene& scene, float spacing_m, std::vector<Eigen::Vector3f>* points,
                    std::vector<Eigen::Vector3f>* normals) {
  const auto grid = [&](const Eigen::Vector3f& corner, const Eigen::Vector3f& u, float lu,
                        const Eigen::Vector3f& v, float lv, const Eigen::Vector3f& n) {
    for (float a = 0.5f * spacing_m; a < lu; a += spacing_m) {
      for (float b = 0.5f * spacing_m; b < lv; b += spacing_m) {
        points->push_back(corner + a * u + b * v);
        normals->push_back(n);
      }
    }
  };
  const Eigen::Vector3f X = Eigen::Vector3f::UnitX(), Y = Eigen::Vector3f::UnitY(),
                        Z = Eigen::Vector3f::UnitZ();
  if (scene.has_ground) {
    const float h = scene.ground_half_extent_m;
    grid({-h, -h, 0.f}, X, 2 * h, Y, 2 * h, Z);
  }
  for (const auto& b : scene.boxes) {
    const Eigen::Vector3f e = b.max - b.min;
    grid(b.min, X, e.x(), Z, e.z(), -Y);
    grid({b.min.x(), b.max.y(), b.min.z()}, X, e.x(), Z, e.z(), Y);
    grid(b.min, Y, e.y(), Z, e.z(), -X);
    grid({b.max.x(), b.min.y(), b.min.z()}, Y, e.y(), Z, e.z(), X);
    grid({b.min.x(), b.min.y(), b.max.z()}, X, e.x(), Y, e.y(), Z);
  }
}

std::string sharedDirCandidate() {
  const char* env = std::getenv("ASV_SHARED_DIR");
  return env && *env ? std::string(env) : std::string(ASV_SHARED_DIR_DEFAULT);
}

std::string sharedDir() {
  const std::string dir = sharedDirCandidate();
  struct stat st;
  if (stat(dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode)) return "";
  return dir;
}

}  // namespace asv_test
