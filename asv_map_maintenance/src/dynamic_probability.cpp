#include "asv_map_maintenance/dynamic_probability.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace asv_map_maintenance {

namespace {

constexpr float kEps = 1e-4f;  // keeps every weight above zero (as in the reference)
constexpr float kPi = static_cast<float>(M_PI);

// Spherical grid of one origin chunk: cells of about max_angle in elevation and in azimuth, stored
// densely over the rows the chunk covers (O(1) cell look-up).
struct Chunk {
  Eigen::Vector3f origin = Eigen::Vector3f::Zero();  // [m] mean origin
  float origin_spread_m = 0.f;                       // [m] max distance of an origin to the mean
  float sin_el_min = 1.f;                            // elevation band of the chunk (sine)
  float sin_el_max = -1.f;
  float max_range_m = 0.f;                 // [m] farthest reading from the mean origin
  int row_lo = 0, row_hi = -1;             // rows covered
  std::vector<std::int32_t> row_offset;    // first cell of each covered row
  std::vector<std::int32_t> cell_start;    // first item of each cell (size cells + 1)
  std::vector<std::int32_t> items;         // reading indices grouped by cell
  std::vector<Eigen::Vector3f> item_dirs;  // their unit directions from `origin`
};

// static_cast<int>(std::floor(x)) without the libm call (no SSE4.1 round on the baseline x86-64
// target): identical for finite |x| < 2^31, which column numbers always are.
inline int floorToInt(float x) {
  const int i = static_cast<int>(x);
  return x < static_cast<float>(i) ? i - 1 : i;
}

// k-d tree nodes of at most this many map points are searched point by point once a chunk may
// reach them (smaller nodes cost more box tests than they save; never changes a result).
constexpr std::int32_t kWalkNodePoints = 192;
// [rad] float rounding of cell look-ups and of cos_pre: far below any angle the rule uses.
constexpr float kAngleSlack = 1e-3f;

// Whether any ray of chunk `c` may be the nearest one of a map point inside the ball (centre,
// radius_m): conservative, so skipping a ball never changes a result. A ray is only taken when
// its angle to the map point, seen from the chunk's mean origin, is below margin = bin + spread /
// range; every point of the ball is within asin(radius / distance) of the centre direction, so
// only cells within theta = that + the largest margin (+ slack) of it can hold such a ray.
template <typename RowOf>
bool chunkMayReach(const Chunk& c, const Eigen::Vector3f& center, float radius_m, float cutoff_m,
                   float bin, const std::vector<int>& row_cols,
                   const std::vector<float>& row_cos_min, const RowOf& rowOf) {
  const Eigen::Vector3f v = center - c.origin;
  const float distance = v.norm();
  if (distance - radius_m > cutoff_m * 1.0001f + 1e-3f) return false;  // all beyond the cutoff
  if (distance <= radius_m * 1.01f + 1e-3f) return true;  // the origin is (nearly) inside
  const float nearest_m = distance - radius_m;
  const float theta = std::asin(std::min(1.f, radius_m / distance)) + bin +
                      c.origin_spread_m / nearest_m + kAngleSlack;
  if (theta >= 0.5f * kPi) return true;
  const float el = std::asin(std::max(-1.f, std::min(1.f, v.z() / distance)));
  const float az = std::atan2(v.y(), v.x());
  const int row_first = std::max(c.row_lo, rowOf(el - theta));
  const int row_last = std::min(c.row_hi, rowOf(el + theta));
  // Haversine: hav(angle) = hav(d_el) + cos(el1) cos(el2) hav(d_az) >= cos(el1) cos(el2) hav(d_az).
  const float hav_theta = std::sin(0.5f * theta) * std::sin(0.5f * theta);
  const float cos_el = std::cos(el);
  for (int row = row_first; row <= row_last; ++row) {
    const int cols = row_cols[row];
    const std::int32_t base = c.row_offset[row - c.row_lo];
    const float bound = cos_el * row_cos_min[row];
    const float hav_az_max = bound > 0.f ? hav_theta / bound : 2.f;
    if (hav_az_max >= 1.f) {  // every azimuth of the row
      if (c.cell_start[base + cols] > c.cell_start[base]) return true;
      continue;
    }
    const float d_az = 2.f * std::asin(std::sqrt(hav_az_max)) + kAngleSlack;
    const float col_width = 2.f * kPi / static_cast<float>(cols);
    const int col_a = floorToInt((az - d_az + kPi) / col_width) - 1;
    const int col_b = floorToInt((az + d_az + kPi) / col_width) + 1;
    if (col_b - col_a + 1 >= cols) {
      if (c.cell_start[base + cols] > c.cell_start[base]) return true;
      continue;
    }
    // Items in columns [a, b] of the row (wrapped at +-pi): prefix sums of cell_start.
    const auto itemsIn = [&](int a, int b) {
      return c.cell_start[base + b + 1] - c.cell_start[base + a];
    };
    std::int32_t n = 0;
    if (col_a < 0) {
      n = itemsIn(0, col_b) + itemsIn(col_a + cols, cols - 1);
    } else if (col_b >= cols) {
      n = itemsIn(col_a, cols - 1) + itemsIn(0, col_b - cols);
    } else {
      n = itemsIn(col_a, col_b);
    }
    if (n > 0) return true;
  }
  return false;
}
// The occlusion test of updatedDynamicProbability(), shared so that the updater can skip the
// angle (acos) of the many occluded pairs with exactly the same decision.
inline bool occludedByReading(const DynamicParams& p, float read_range_m, float map_range_m) {
  const float eps_d = static_cast<float>(p.eps_d);
  const float d_max = static_cast<float>(p.eps_a) * read_range_m;
  return read_range_m + eps_d + d_max < map_range_m;
}
}  // namespace

float updatedDynamicProbability(const DynamicParams& p, float p_dynamic,
                                const Eigen::Vector3f& read_rel, const Eigen::Vector3f& map_rel,
                                float angle_rad, const Eigen::Vector3f& normal, bool* updated,
                                bool* confirmed) {
  const float read_range = read_rel.norm();
  const float map_range = map_rel.norm();
  const float delta = (read_rel - map_rel).norm();
  const float eps_d = static_cast<float>(p.eps_d);
  const float d_max = static_cast<float>(p.eps_a) * read_range;
  *confirmed = delta < eps_d;
  // Map points behind the reading were not observed (occluded): no update.
  if (occludedByReading(p, read_range, map_range)) {
    *updated = false;
    return p_dynamic;
  }
  *updated = true;
  const float w_v =
      normal.allFinite() ? kEps + (1.f - kEps) * std::fabs(normal.dot(map_rel / map_range)) : 1.f;
  const float max_angle = static_cast<float>(p.max_angle_rad);
  const float w_d1 = kEps + (1.f - kEps) * std::max(0.f, 1.f - angle_rad / max_angle);
  const float offset = delta - eps_d;
  float w_d2 = 1.f;  // the reading lies beyond the map point: seen through
  if (delta < eps_d || map_range > read_range) {
    w_d2 = kEps;
  } else if (offset < d_max) {
    w_d2 = kEps + (1.f - kEps) * offset / d_max;
  }
  float w_p2 = kEps;  // the reading lies on the map point: confirmed
  if (delta < eps_d) {
    w_p2 = 1.f;
  } else if (offset < d_max) {
    w_p2 = kEps + (1.f - kEps) * (1.f - offset / d_max);
  }
  const float max_dynamic = static_cast<float>(p.max_dynamic);
  if (p_dynamic >= max_dynamic) return max_dynamic;  // latched
  // The evidence weight grows as the reading gets closer in angle (w_d1 -> 1) and as the surface
  // faces the sensor (w_v -> 1); ethzasl's first release used (1 - w_d1) here, its later
  // DynamicMapper (and the ICRA 2014 text) w_d1.
  const float c2 = w_v * w_d1;
  const float c1 = 1.f - c2;
  const float alpha = static_cast<float>(p.alpha);
  const float beta = static_cast<float>(p.beta);
  const float last_dyn = p_dynamic;
  const float last_static = 1.f - p_dynamic;
  const float dyn = c1 * last_dyn + c2 * w_d2 * ((1.f - alpha) * last_static + beta * last_dyn);
  const float stat = c1 * last_static + c2 * w_p2 * (alpha * last_static + (1.f - beta) * last_dyn);
  const float sum = dyn + stat;
  if (!(sum > 0.f)) return p_dynamic;
  return dyn / sum;
}

DynamicProbabilityUpdater::DynamicProbabilityUpdater(const DynamicParams& params) : p_(params) {}

std::size_t DynamicProbabilityUpdater::scratchBytes() const {
  return best_cos_.capacity() * sizeof(float) + best_reading_.capacity() * sizeof(std::int32_t) +
         candidates_.capacity() * sizeof(std::int32_t) +
         ray_dirs_.capacity() * sizeof(Eigen::Vector3f);
}

DynamicUpdateStats DynamicProbabilityUpdater::update(const Sweep& sweep, PointMap* map) {
  return updateImpl(sweep, map, true);
}

DynamicUpdateStats DynamicProbabilityUpdater::updateExhaustive(const Sweep& sweep, PointMap* map) {
  return updateImpl(sweep, map, false);
}

namespace {

// Rows x columns layout; `inv_two_pi` multiplication kept as in the first implementation so that
// cells (and thus tie-breaking between equally near rays) are bit-identical.
int colOfRow(const std::vector<int>& row_cols, int row, float azimuth) {
  const int cols = row_cols[row];
  const float inv_two_pi = 1.f / (2.f * kPi);
  return std::min(cols - 1, std::max(0, static_cast<int>((azimuth + kPi) * inv_two_pi * cols)));
}

}  // namespace

DynamicUpdateStats DynamicProbabilityUpdater::updateImpl(const Sweep& sweep, PointMap* map,
                                                         bool indexed) {
  DynamicUpdateStats stats;
  const std::size_t n_read = sweep.points.size();
  const std::size_t n_map = map->size();
  if (n_read == 0 || n_map == 0) return stats;

  const float bin = static_cast<float>(p_.max_angle_rad);
  const int n_rows = static_cast<int>(std::ceil(kPi / bin));
  std::vector<int> row_cols(n_rows);
  std::vector<float> row_cos_min(n_rows);
  std::vector<float> row_bottom_rad(n_rows);  // lower elevation edge of each row
  std::vector<float> row_col_width_rad(n_rows);
  for (int r = 0; r < n_rows; ++r) {
    const float lo = -kPi / 2 + bin * static_cast<float>(r);
    const float hi = std::min(kPi / 2, lo + bin);
    const float cos_min = std::max(0.f, std::min(std::cos(lo), std::cos(hi)));
    row_cos_min[r] = cos_min;
    row_cols[r] = std::max(1, static_cast<int>(std::floor(2.f * kPi * cos_min / bin)));
    // The same float expressions the search evaluated per row before, computed once.
    row_bottom_rad[r] = -kPi / 2 + bin * static_cast<float>(r);
    row_col_width_rad[r] = 2.f * kPi / static_cast<float>(row_cols[r]);
  }
  const float inv_bin = 1.f / bin;
  const auto rowOf = [&](float elevation) {
    return std::min(n_rows - 1, std::max(0, static_cast<int>((elevation + kPi / 2) * inv_bin)));
  };
  const auto colOf = [&](int row, float azimuth) { return colOfRow(row_cols, row, azimuth); };
  // Chunks of consecutive reading points whose origins stay within origin_chunk_m of the first.
  std::vector<Chunk> chunks;
  const float chunk_m = static_cast<float>(p_.origin_chunk_m);
  for (std::size_t i = 0; i < n_read;) {
    Chunk c;
    const std::size_t begin = i;
    const Eigen::Vector3f first = sweep.origins[i];
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    while (i < n_read && (sweep.origins[i] - first).norm() <= chunk_m) {
      sum += sweep.origins[i].cast<double>();
      ++i;
    }
    const std::size_t end = i;
    c.origin = (sum / static_cast<double>(end - begin)).cast<float>();
    std::vector<std::pair<int, int>> row_col(end - begin, std::make_pair(-1, -1));
    for (std::size_t j = begin; j < end; ++j) {
      c.origin_spread_m = std::max(c.origin_spread_m, (sweep.origins[j] - c.origin).norm());
      const Eigen::Vector3f v = sweep.points[j] - c.origin;
      const float r = v.norm();
      if (r <= 0.f) continue;
      c.max_range_m = std::max(c.max_range_m, r);
      const float s = std::max(-1.f, std::min(1.f, v.z() / r));
      c.sin_el_min = std::min(c.sin_el_min, s);
      c.sin_el_max = std::max(c.sin_el_max, s);
      const int row = rowOf(std::asin(s));
      row_col[j - begin] = std::make_pair(row, colOf(row, std::atan2(v.y(), v.x())));
    }
    if (c.max_range_m <= 0.f) continue;
    c.row_lo = n_rows;
    for (const auto& rc : row_col) {
      if (rc.first < 0) continue;
      c.row_lo = std::min(c.row_lo, rc.first);
      c.row_hi = std::max(c.row_hi, rc.first);
    }
    c.row_offset.resize(static_cast<std::size_t>(c.row_hi - c.row_lo + 2));
    c.row_offset[0] = 0;
    for (int row = c.row_lo; row <= c.row_hi; ++row) {
      c.row_offset[row - c.row_lo + 1] = c.row_offset[row - c.row_lo] + row_cols[row];
    }
    const std::int32_t n_cells = c.row_offset.back();
    c.cell_start.assign(static_cast<std::size_t>(n_cells) + 1, 0);
    for (const auto& rc : row_col) {
      if (rc.first >= 0) ++c.cell_start[c.row_offset[rc.first - c.row_lo] + rc.second + 1];
    }
    for (std::int32_t k = 0; k < n_cells; ++k) c.cell_start[k + 1] += c.cell_start[k];
    std::vector<std::int32_t> fill(c.cell_start.begin(), c.cell_start.end() - 1);
    c.items.resize(static_cast<std::size_t>(c.cell_start.back()));
    c.item_dirs.resize(c.items.size());
    for (std::size_t j = begin; j < end; ++j) {
      const auto& rc = row_col[j - begin];
      if (rc.first < 0) continue;
      const std::int32_t slot = fill[c.row_offset[rc.first - c.row_lo] + rc.second]++;
      c.items[slot] = static_cast<std::int32_t>(j);
      c.item_dirs[slot] = (sweep.points[j] - c.origin).normalized();
    }
    chunks.push_back(std::move(c));
  }
  stats.chunks = chunks.size();

  // The per-point scratch is kept between sweeps with every entry reset ("no ray"): only the
  // index range a sweep touched is scanned and reset afterwards, so that the far part of a long
  // shore map costs nothing per sweep. After an interrupted update it is rebuilt whole.
  if (scratch_clean_) {
    best_cos_.resize(n_map, -2.f);
    best_reading_.resize(n_map, -1);
  } else {
    best_cos_.assign(n_map, -2.f);
    best_reading_.assign(n_map, -1);
  }
  scratch_clean_ = false;
  std::int32_t touched_first = static_cast<std::int32_t>(n_map), touched_last = -1;
  const float cos_max_angle = std::cos(bin);
  const float range2 = static_cast<float>(p_.sensor_range_m * p_.sensor_range_m);
  const auto& pos = map->positions();
  const float eps_d = static_cast<float>(p_.eps_d);
  const float eps_a = static_cast<float>(p_.eps_a);
  // Unit ray directions from each reading point's own origin.
  ray_dirs_.resize(n_read);
  for (std::size_t j = 0; j < n_read; ++j) {
    const Eigen::Vector3f u = sweep.points[j] - sweep.origins[j];
    const float n = u.norm();
    ray_dirs_[j] = n > 0.f ? Eigen::Vector3f(u / n) : Eigen::Vector3f::Zero();
  }
  // Map points that any chunk could update: within the farthest chunk cutoff of the sweep centre.
  Eigen::Vector3d centre_sum = Eigen::Vector3d::Zero();
  for (const Chunk& c : chunks) centre_sum += c.origin.cast<double>();
  const Eigen::Vector3f centre =
      (centre_sum / std::max<std::size_t>(1, chunks.size())).cast<float>();
  float reach = 0.f;
  for (const Chunk& c : chunks) {
    reach =
        std::max(reach, (c.origin - centre).norm() +
                            std::min(static_cast<float>(p_.sensor_range_m),
                                     c.max_range_m * (1.f + eps_a) + eps_d + c.origin_spread_m));
  }
  // The tree holds map points [0, tree.size()) in the same order (PointMap appends only).
  const KdTree& tree = map->index();
  const bool use_tree = indexed && tree.size() == map->indexedCount() && tree.size() <= n_map;
  candidates_.clear();
  for (std::size_t m = 0; m < (use_tree ? 0 : n_map); ++m) {
    if ((pos[m] - centre).squaredNorm() <= reach * reach)
      candidates_.push_back(static_cast<std::int32_t>(m));
  }
  // The rule for one map point and one chunk: the nearest ray of the chunk within max_angle (plus
  // the origin parallax) replaces the point's best so far when nearer in angle.
  const auto searchChunk = [&](const Chunk& c, float cutoff2, std::int32_t m,
                               const Eigen::Vector3f& q) {
    const Eigen::Vector3f v = q - c.origin;
    const float r2 = v.squaredNorm();
    if (r2 > cutoff2 || r2 < 1e-8f) return;
    const float r = std::sqrt(r2);
    const float s = v.z() / r;
    // Direction error of using the chunk's mean origin instead of the point's own.
    const float margin = bin + c.origin_spread_m / r;
    if (s < c.sin_el_min - margin || s > c.sin_el_max + margin) return;
    const float el = std::asin(std::max(-1.f, std::min(1.f, s)));
    const float az = std::atan2(v.y(), v.x());
    // Exactly the cells that overlap [el - margin, el + margin] x [az - span, az + span].
    const int row_first = std::max(c.row_lo, rowOf(el - margin));
    const int row_last = std::min(c.row_hi, rowOf(el + margin));
    // The nearest ray is picked in the chunk's frame (unit directions about the mean origin,
    // one dot product per candidate); its angle is then recomputed from its own origin.
    const Eigen::Vector3f map_dir = v / r;
    // cos(margin) to fourth order: margin is a few hundredths of a radian.
    const float margin2 = margin * margin;
    float best_pre = 1.f - 0.5f * margin2 + margin2 * margin2 / 24.f;
    std::int32_t best_k = -1;
    const auto scanCell = [&](std::int32_t cell) {
      for (std::int32_t k = c.cell_start[cell]; k < c.cell_start[cell + 1]; ++k) {
        const float cos_pre = c.item_dirs[k].dot(map_dir);
        if (cos_pre > best_pre) {
          best_pre = cos_pre;
          best_k = k;
        }
      }
    };
    // The point's own cell first: its best ray usually bounds the search so tightly that the
    // neighbouring cells are skipped by their distance lower bound.
    const int own_row = rowOf(el);
    const bool own_in_chunk = own_row >= c.row_lo && own_row <= c.row_hi;
    const int own_col = own_in_chunk ? colOf(own_row, az) : -1;
    if (own_in_chunk) scanCell(c.row_offset[own_row - c.row_lo] + own_col);
    // One row of cells at elevation gap d_el: skipped whole when that alone reaches the
    // threshold, else its cells within az_span in ascending column order, each when its bound is
    // below the (shrinking) threshold.
    const auto scanRow = [&](int row, float d_el, bool is_own_row) {
      // Every cell of the row has at least this bound: all would be skipped below (best_pre
      // only grows), so the row is skipped at once with the same outcome.
      const float d_el2 = std::max(0.f, d_el) * std::max(0.f, d_el);
      if (d_el2 >= 2.f * (1.f - best_pre)) return;
      const int cols = row_cols[row];
      const float az_span = margin / std::max(row_cos_min[row], 1e-3f);
      const float col_width = row_col_width_rad[row];
      int col_a = floorToInt((az - az_span + kPi) / col_width);
      int col_b = floorToInt((az + az_span + kPi) / col_width);
      const bool whole_row = col_b - col_a + 1 >= cols;
      if (whole_row) {
        col_a = 0;
        col_b = cols - 1;
      }
      const std::int32_t row_base = c.row_offset[row - c.row_lo];
      for (int col_unwrapped = col_a; col_unwrapped <= col_b; ++col_unwrapped) {
        const int col = col_unwrapped < 0
                            ? col_unwrapped + cols
                            : (col_unwrapped >= cols ? col_unwrapped - cols : col_unwrapped);
        if (is_own_row && col == own_col) continue;
        // Lower bound of the angle to any ray of this cell; skip when no better than the best.
        // The azimuth gap as max(0, lo - az, az - hi): the same value as the two-sided
        // conditional, without its unpredictable branch.
        float d_az = 0.f;
        if (!whole_row) {
          const float lo = static_cast<float>(col_unwrapped) * col_width - kPi;
          d_az = std::max(0.f, std::max(lo - az, az - (lo + col_width)));
          d_az *= row_cos_min[row];
        }
        const float bound2 = d_el2 + d_az * d_az;
        if (bound2 >= 2.f * (1.f - best_pre)) continue;
        scanCell(row_base + col);
      }
    };
    // Rows in ascending order: below the point's own row (gap to their top edge), the own row
    // (no gap), above it (gap to their bottom edge).
    const int last_below = std::min(row_last, own_row - 1);
    for (int row = row_first; row <= last_below; ++row) {
      scanRow(row, el - (row_bottom_rad[row] + bin), false);
    }
    if (own_row >= row_first && own_row <= row_last) scanRow(own_row, 0.f, true);
    for (int row = std::max(row_first, own_row + 1); row <= row_last; ++row) {
      scanRow(row, row_bottom_rad[row] - el, false);
    }
    if (best_k < 0) return;
    const std::int32_t j = c.items[best_k];
    const Eigen::Vector3f w = q - sweep.origins[j];
    const float cos_angle = ray_dirs_[j].dot(w) / w.norm();
    if (cos_angle > best_cos_[m]) {
      best_cos_[m] = cos_angle;
      best_reading_[m] = j;
      touched_first = std::min(touched_first, m);
      touched_last = std::max(touched_last, m);
    }
  };
  for (const Chunk& c : chunks) {
    // A map point farther than every reading (plus the tolerances) can only be occluded.
    const float cutoff = c.max_range_m * (1.f + eps_a) + eps_d + c.origin_spread_m;
    const float cutoff2 = std::min(range2, cutoff * cutoff);
    if (!use_tree) {
      for (const std::int32_t m : candidates_) searchChunk(c, cutoff2, m, pos[m]);
      continue;
    }
    // The map's k-d tree: subtrees whose bounding ball no ray of the chunk can reach are skipped.
    const float cutoff_m = std::sqrt(cutoff2);
    tree.walk([&](const Eigen::Vector3f& lo, const Eigen::Vector3f& hi, std::int32_t begin,
                  std::int32_t end) {
      const Eigen::Vector3f center = 0.5f * (lo + hi);
      const float radius_m = 0.5f * (hi - lo).norm();
      if (!chunkMayReach(c, center, radius_m, cutoff_m, bin, row_cols, row_cos_min, rowOf))
        return false;
      if (end - begin > kWalkNodePoints) return true;
      for (std::int32_t k = begin; k < end; ++k)
        searchChunk(c, cutoff2, tree.originalIndex(k), tree.leafPoint(k));
      return false;
    });
    // Points added since the last tree build.
    for (std::size_t m = tree.size(); m < n_map; ++m)
      searchChunk(c, cutoff2, static_cast<std::int32_t>(m), pos[m]);
  }
  auto& p_dyn = map->pDynamicMutable();
  auto& observations = map->observationsMutable();
  auto& last_seen = map->lastSeenMutable();
  const auto& normals = map->normals();
  const bool has_times = !sweep.time_offsets_s.empty();
  for (std::int32_t m = touched_first; m <= touched_last; ++m) {
    const std::int32_t j = best_reading_[m];
    if (j < 0 || best_cos_[m] < cos_max_angle) continue;
    ++stats.matched;
    const Eigen::Vector3f& o = sweep.origins[j];
    const Eigen::Vector3f read_rel = sweep.points[j] - o;
    const Eigen::Vector3f map_rel = pos[m] - o;
    // Most matched points of a sweep lie behind its readings: decided before the angle is needed.
    if (occludedByReading(p_, read_rel.norm(), map_rel.norm())) {
      ++stats.occluded;
      continue;
    }
    const float angle = std::acos(std::min(1.f, best_cos_[m]));
    bool updated = false;
    bool confirmed = false;
    const float before = p_dyn[m];
    p_dyn[m] = updatedDynamicProbability(p_, before, read_rel, map_rel, angle, normals[m], &updated,
                                         &confirmed);
    if (!updated) {
      ++stats.occluded;
      continue;
    }
    ++stats.updated;
    if (before >= static_cast<float>(p_.max_dynamic)) ++stats.latched;
    if (confirmed) {
      ++stats.confirmed;
      ++observations[m];
      last_seen[m] = sweep.stamp_s + (has_times ? sweep.time_offsets_s[j] : 0.f);
    }
  }
  if (touched_first <= touched_last) {
    std::fill(best_cos_.begin() + touched_first, best_cos_.begin() + touched_last + 1, -2.f);
    std::fill(best_reading_.begin() + touched_first, best_reading_.begin() + touched_last + 1, -1);
  }
  scratch_clean_ = true;
  return stats;
}

}  // namespace asv_map_maintenance
