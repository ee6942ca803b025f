#include "map_truth_score.h"

#include <asv_simulation/shore_scene.h>

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>

namespace asv_headless {

namespace mm = asv_map_maintenance;
using asv_simulation::ShoreScene;

const char* truthClassName(TruthClass truth) {
  switch (truth) {
    case TruthClass::kStatic:
      return "static";
    case TruthClass::kChanged:
      return "changed";
    case TruthClass::kMovedPresent:
      return "moved, present";
    case TruthClass::kSeasonal:
      return "seasonal";
    case TruthClass::kNoSurface:
      break;
  }
  return "no surface";
}

namespace {

// The distinct scenes of a chain of sessions, the latest first.
struct SceneChain {
  std::vector<std::string> labels;                  // latest first, distinct
  std::vector<std::unique_ptr<ShoreScene>> scenes;  // same order
  std::vector<bool> box_moved;                      // per box of the latest scene
  std::vector<bool> material_seasonal;              // per material
};

bool sameBox(const ShoreScene::Box& a, const ShoreScene::Box& b) {
  return (a.center - b.center).norm() < 1e-9 && std::abs(a.yaw_rad - b.yaw_rad) < 1e-12 &&
         (a.half_size - b.half_size).norm() < 1e-9;
}

SceneChain makeChain(const std::vector<std::string>& sessions) {
  if (sessions.empty()) throw std::invalid_argument("score: no session given");
  SceneChain chain;
  for (auto it = sessions.rbegin(); it != sessions.rend(); ++it) {
    if (std::find(chain.labels.begin(), chain.labels.end(), *it) != chain.labels.end()) continue;
    chain.scenes.emplace_back(new ShoreScene(*it));  // throws for an unknown label
    chain.labels.push_back(*it);
  }
  const ShoreScene& latest = *chain.scenes.front();
  chain.box_moved.assign(latest.boxes().size(), false);
  chain.material_seasonal.assign(latest.materialCount(), false);
  for (const auto& scene : chain.scenes) {
    if (scene->boxes().size() != latest.boxes().size())
      throw std::invalid_argument("score: scenes with different objects");
    for (std::size_t b = 0; b < latest.boxes().size(); ++b)
      chain.box_moved[b] = chain.box_moved[b] || !sameBox(scene->boxes()[b], latest.boxes()[b]);
    for (std::size_t m = 0; m < latest.materialCount(); ++m) {
      const double change = std::abs(scene->material(static_cast<int>(m)).hit_probability -
                                     latest.material(static_cast<int>(m)).hit_probability);
      chain.material_seasonal[m] = chain.material_seasonal[m] || change > 1e-12;
    }
  }
  return chain;
}

struct Label {
  TruthClass truth = TruthClass::kNoSurface;
  std::string object;
  double distance_m = std::numeric_limits<double>::infinity();
};

// The surface nearest to a scene-frame point over all the chain's scenes (the latest wins ties).
Label labelPoint(const SceneChain& chain, const Eigen::Vector3d& p, double tolerance_m) {
  Label best;
  std::size_t best_scene = 0;
  ShoreScene::NearestSurface best_surface;
  for (std::size_t s = 0; s < chain.scenes.size(); ++s) {
    const ShoreScene::NearestSurface n = chain.scenes[s]->nearestSurface(p);
    if (n.distance_m < best.distance_m) {
      best.distance_m = n.distance_m;
      best_scene = s;
      best_surface = n;
    }
  }
  if (!(best.distance_m <= tolerance_m)) return best;
  const ShoreScene& latest = *chain.scenes.front();
  best.object = latest.material(best_surface.material).name;
  if (best_surface.box >= 0 && chain.box_moved[best_surface.box]) {
    best.object += " (" + chain.labels[best_scene] + " place)";
    best.truth = best_scene == 0 ? TruthClass::kMovedPresent : TruthClass::kChanged;
  } else if (chain.material_seasonal[best_surface.material]) {
    best.truth = TruthClass::kSeasonal;
  } else {
    best.truth = TruthClass::kStatic;
  }
  return best;
}

double unsignedDistance(const SceneChain& chain, const Eigen::Vector3d& p) {
  return chain.scenes.front()->nearestSurface(p).distance_m;
}

// The map frame's offset from the scene's: Gauss-Newton on the point-to-surface distances of the
// points labelled static, over a shrinking labelling distance (metres of offset first, then the
// tolerance, so that neighbouring surfaces cannot capture each other's points). Each object
// weighs the same: the sloped bank, most of the points, is ambiguous along its slope and along
// the shore, and the boathouse, the trees and the pole pin those directions.
Eigen::Vector3d estimateOffset(const SceneChain& chain, const std::vector<Eigen::Vector3f>& pos,
                               const TruthScoreParams& params) {
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  const std::size_t stride =
      std::max<std::size_t>(1, pos.size() / std::max<std::size_t>(1, params.alignment_points));
  const double h = 1e-4;  // [m] central differences of the distance field
  struct Normal {
    Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
    Eigen::Vector3d b = Eigen::Vector3d::Zero();
    std::size_t n = 0;
  };
  for (int it = 0; it < 40; ++it) {
    const double tolerance =
        std::max(params.surface_tolerance_m, params.alignment_start_m * std::pow(0.75, it));
    std::map<std::string, Normal> per_object;
    std::size_t used = 0;
    for (std::size_t i = 0; i < pos.size(); i += stride) {
      const Eigen::Vector3d p = pos[i].cast<double>() - offset;
      const Label label = labelPoint(chain, p, tolerance);
      if (label.truth != TruthClass::kStatic) continue;
      Eigen::Vector3d grad;
      for (int a = 0; a < 3; ++a) {
        const Eigen::Vector3d step = h * Eigen::Vector3d::Unit(a);
        grad(a) = (unsignedDistance(chain, p + step) - unsignedDistance(chain, p - step)) / (2 * h);
      }
      // d(p - offset) decreases along +grad of the offset: step = H^-1 sum(g d).
      Normal& o = per_object[label.object];
      o.H += grad * grad.transpose();
      o.b += grad * label.distance_m;
      ++o.n;
      ++used;
    }
    if (used < 10) break;
    Eigen::Matrix3d H = 1e-9 * Eigen::Matrix3d::Identity();
    Eigen::Vector3d b = Eigen::Vector3d::Zero();
    for (const auto& o : per_object) {
      H += o.second.H / static_cast<double>(o.second.n);
      b += o.second.b / static_cast<double>(o.second.n);
    }
    const Eigen::Vector3d step = H.ldlt().solve(b);
    if (!step.allFinite()) break;
    offset += step;
    if (step.norm() < 1e-4 && tolerance <= params.surface_tolerance_m) break;
  }
  return offset;
}

}  // namespace

ObjectScore MapTruthScore::total(TruthClass truth) const {
  ObjectScore sum;
  sum.object = truthClassName(truth);
  sum.truth = truth;
  double sq = 0.0;
  for (const ObjectScore& o : objects) {
    if (o.truth != truth) continue;
    sum.points += o.points;
    sum.static_points += o.static_points;
    sum.dynamic_points += o.dynamic_points;
    sum.unknown_points += o.unknown_points;
    sq += o.rms_distance_m * o.rms_distance_m * static_cast<double>(o.points);
  }
  sum.rms_distance_m = sum.points ? std::sqrt(sq / static_cast<double>(sum.points)) : 0.0;
  return sum;
}

namespace {
double share(std::size_t part, std::size_t whole) {
  return whole ? static_cast<double>(part) / static_cast<double>(whole)
               : std::numeric_limits<double>::quiet_NaN();
}
}  // namespace

double MapTruthScore::staticAccuracy() const {
  const ObjectScore s = total(TruthClass::kStatic);
  return share(s.static_points, s.static_points + s.dynamic_points);
}

double MapTruthScore::dynamicAccuracy() const {
  const ObjectScore c = total(TruthClass::kChanged);
  return share(c.dynamic_points, c.static_points + c.dynamic_points);
}

double MapTruthScore::boathouseRmsM() const {
  for (const ObjectScore& o : objects) {
    if (o.object == "boathouse" && o.points > 0) return o.rms_distance_m;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

MapTruthScore scoreMapAgainstScenes(const std::vector<Eigen::Vector3f>& positions,
                                    const std::vector<mm::PointState>& states,
                                    const std::vector<std::string>& sessions,
                                    const TruthScoreParams& params) {
  if (positions.size() != states.size())
    throw std::invalid_argument("score: positions and states differ in size");
  const SceneChain chain = makeChain(sessions);
  MapTruthScore score;
  score.points = positions.size();
  score.map_offset_m = estimateOffset(chain, positions, params);
  std::map<std::string, ObjectScore> objects;
  std::map<std::string, double> squared;
  for (std::size_t i = 0; i < positions.size(); ++i) {
    const Eigen::Vector3d p = positions[i].cast<double>() - score.map_offset_m;
    const Label label = labelPoint(chain, p, params.surface_tolerance_m);
    const std::string name = label.truth == TruthClass::kNoSurface ? "(no surface)" : label.object;
    ObjectScore& o = objects[name];
    o.object = name;
    o.truth = label.truth;
    ++o.points;
    o.static_points += states[i] == mm::PointState::kStatic ? 1 : 0;
    o.dynamic_points += states[i] == mm::PointState::kDynamic ? 1 : 0;
    o.unknown_points += states[i] == mm::PointState::kUnknown ? 1 : 0;
    if (label.truth != TruthClass::kNoSurface) squared[name] += label.distance_m * label.distance_m;
    if (label.truth == TruthClass::kNoSurface) ++score.no_surface_points;
  }
  for (auto& kv : objects) {
    kv.second.rms_distance_m =
        kv.second.truth == TruthClass::kNoSurface
            ? std::numeric_limits<double>::quiet_NaN()
            : std::sqrt(squared[kv.first] / static_cast<double>(kv.second.points));
    score.objects.push_back(kv.second);
  }
  return score;
}

namespace {
std::string percent(double x) {
  if (!std::isfinite(x)) return "-";
  std::ostringstream s;
  s << std::fixed << std::setprecision(2) << 100.0 * x << " %";
  return s.str();
}

void row(std::ostringstream& md, const ObjectScore& o) {
  md << "| " << o.object << " | " << truthClassName(o.truth) << " | " << o.points << " | "
     << percent(share(o.static_points, o.points)) << " | "
     << percent(share(o.dynamic_points, o.points)) << " | "
     << percent(share(o.unknown_points, o.points)) << " | ";
  if (std::isfinite(o.rms_distance_m)) {
    md << std::fixed << std::setprecision(1) << 100.0 * o.rms_distance_m;
  } else {
    md << "-";
  }
  md << " |\n";
}
}  // namespace

std::string toMarkdown(const MapTruthScore& score) {
  std::ostringstream md;
  md << "| object | truth | points | static | dynamic | unknown | RMS to surface [cm] |\n"
     << "|---|---|---|---|---|---|---|\n";
  for (const ObjectScore& o : score.objects) row(md, o);
  for (TruthClass t : {TruthClass::kStatic, TruthClass::kChanged}) {
    ObjectScore sum = score.total(t);
    sum.object = "**all " + sum.object + "**";
    row(md, sum);
  }
  md << "\nSA (static classified static, of the decided) " << percent(score.staticAccuracy())
     << ", DA (changed classified dynamic, of the decided) " << percent(score.dynamicAccuracy())
     << "; " << percent(share(score.no_surface_points, score.points))
     << " of the points on no true surface; map offset (" << std::fixed << std::setprecision(3)
     << score.map_offset_m.x() << ", " << score.map_offset_m.y() << ", " << score.map_offset_m.z()
     << ") m.\n";
  return md.str();
}

std::string toYaml(const MapTruthScore& score) {
  const ObjectScore s = score.total(TruthClass::kStatic);
  const ObjectScore c = score.total(TruthClass::kChanged);
  std::ostringstream y;
  y << std::setprecision(6);
  const auto number = [&](const char* key, double v) {
    y << key << ": ";
    if (std::isfinite(v)) {
      y << v;
    } else {
      y << ".nan";
    }
    y << "\n";
  };
  y << "points: " << score.points << "\n";
  number("static_accuracy", score.staticAccuracy());
  number("dynamic_accuracy", score.dynamicAccuracy());
  number("static_unknown_share", share(s.unknown_points, s.points));
  number("changed_unknown_share", share(c.unknown_points, c.points));
  y << "static_points: " << s.points << "\nchanged_points: " << c.points << "\n";
  number("changed_dynamic_share", share(c.dynamic_points, c.points));
  number("no_surface_share", share(score.no_surface_points, score.points));
  number("boathouse_rms_m", score.boathouseRmsM());
  y << "map_offset_m: [" << score.map_offset_m.x() << ", " << score.map_offset_m.y() << ", "
    << score.map_offset_m.z() << "]\n";
  return y.str();
}

}  // namespace asv_headless
