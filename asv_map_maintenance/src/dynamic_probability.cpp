#include "asv_map_maintenance/dynamic_probability.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#if defined(__SSE__)
#include <xmmintrin.h>
#endif
#include <limits>
#include <memory>

#include "parallel.h"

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
// Exact nearest-ray search of one chunk: the unit ray directions about the chunk's mean origin
// binned in a dense 3D grid of cubes over their bounding box (no trigonometry per query). The
// angle a between unit vectors is monotonic in their chord |d1 - d2| = 2 sin(a / 2), and the
// distance from a query direction to a cell's box is a true lower bound of the chord to any
// direction in it: cells (rows along x) farther than the best chord so far are skipped, so the
// answer is the ray of largest cos(angle) independent of the visiting order (first one on a tie).
typedef float Lanes4 __attribute__((vector_size(16)));
typedef std::int32_t Ints4 __attribute__((vector_size(16)));
inline Ints4 reinterpretAsInts(Lanes4 v) {
  Ints4 i;
  std::memcpy(&i, &v, sizeof(i));
  return i;
}
inline Lanes4 reinterpretAsLanes(Ints4 i) {
  Lanes4 v;
  std::memcpy(&v, &i, sizeof(v));
  return v;
}

// better ? d2 : best per lane, as one packed minimum where the target has one.
inline Lanes4 lanesMin(Lanes4 d2, Lanes4 best) {
#if defined(__SSE__)
  return reinterpret_cast<Lanes4>(
      _mm_min_ps(reinterpret_cast<__m128>(d2), reinterpret_cast<__m128>(best)));
#else
  return d2 < best ? d2 : best;
#endif
}

// One slot range of the gathered rays for kGroupLanes query directions: each lane keeps its
// smallest squared chord and the lowest slot reaching it (slots ascend within and across ranges).
constexpr int kGroupLanes = 16;
struct LaneState {
  alignas(32) float x[kGroupLanes], y[kGroupLanes], z[kGroupLanes];  // query directions
  alignas(32) float best_d2[kGroupLanes];                            // smallest squared chord
  alignas(32) std::int32_t best[kGroupLanes];                        // its slot, or -1
};
struct SlotRange {
  std::int32_t begin, end;
};
using ScanKernel = void (*)(const float* xs, const float* ys, const float* zs,
                            const SlotRange* ranges, int n_ranges, LaneState* lanes);

// 4 lanes per vector (GCC/Clang vector extensions: SSE2 on x86-64, NEON on ARM).
void scanRanges4(const float* xs, const float* ys, const float* zs, const SlotRange* ranges,
                 int n_ranges, LaneState* st) {
  constexpr int kVectors = kGroupLanes / 4;
  Lanes4 lane_x[kVectors], lane_y[kVectors], lane_z[kVectors], best_d2[kVectors];
  Ints4 best[kVectors];
  std::memcpy(lane_x, st->x, sizeof(lane_x));
  std::memcpy(lane_y, st->y, sizeof(lane_y));
  std::memcpy(lane_z, st->z, sizeof(lane_z));
  std::memcpy(best_d2, st->best_d2, sizeof(best_d2));
  std::memcpy(best, st->best, sizeof(best));
  for (int r = 0; r < n_ranges; ++r) {
    for (std::int32_t k = ranges[r].begin; k < ranges[r].end; ++k) {
      const Lanes4 x = Lanes4{} + xs[k], y = Lanes4{} + ys[k], z = Lanes4{} + zs[k];
      const Ints4 slot = Ints4{} + k;
      for (int v = 0; v < kVectors; ++v) {
        const Lanes4 dx = x - lane_x[v], dy = y - lane_y[v], dz = z - lane_z[v];
        const Lanes4 d2 = dx * dx + dy * dy + dz * dz;
        const Ints4 better = d2 < best_d2[v];  // strictly nearer: the lowest slot wins a tie
        best_d2[v] = lanesMin(d2, best_d2[v]);
        best[v] = better ? slot : best[v];
      }
    }
  }
  std::memcpy(st->best_d2, best_d2, sizeof(best_d2));
  std::memcpy(st->best, best, sizeof(best));
}

#if defined(__x86_64__) && defined(__GNUC__)
// The same arithmetic 8 lanes wide, for CPUs with AVX2 (chosen at run time; no FMA, so every
// lane rounds exactly as in scanRanges4 and the answers are identical).
typedef float Lanes8 __attribute__((vector_size(32)));
typedef std::int32_t Ints8 __attribute__((vector_size(32)));
__attribute__((target("avx2"))) void scanRanges8(const float* xs, const float* ys, const float* zs,
                                                 const SlotRange* ranges, int n_ranges,
                                                 LaneState* st) {
  constexpr int kVectors = kGroupLanes / 8;
  Lanes8 lane_x[kVectors], lane_y[kVectors], lane_z[kVectors], best_d2[kVectors];
  Ints8 best[kVectors];
  std::memcpy(lane_x, st->x, sizeof(lane_x));
  std::memcpy(lane_y, st->y, sizeof(lane_y));
  std::memcpy(lane_z, st->z, sizeof(lane_z));
  std::memcpy(best_d2, st->best_d2, sizeof(best_d2));
  std::memcpy(best, st->best, sizeof(best));
  for (int r = 0; r < n_ranges; ++r) {
    for (std::int32_t k = ranges[r].begin; k < ranges[r].end; ++k) {
      const Lanes8 x = Lanes8{} + xs[k], y = Lanes8{} + ys[k], z = Lanes8{} + zs[k];
      const Ints8 slot = Ints8{} + k;
      for (int v = 0; v < kVectors; ++v) {
        const Lanes8 dx = x - lane_x[v], dy = y - lane_y[v], dz = z - lane_z[v];
        const Lanes8 d2 = dx * dx + dy * dy + dz * dz;
        const Ints8 better = d2 < best_d2[v];
        best_d2[v] = better ? d2 : best_d2[v];
        best[v] = better ? slot : best[v];
      }
    }
  }
  std::memcpy(st->best_d2, best_d2, sizeof(best_d2));
  std::memcpy(st->best, best, sizeof(best));
}
#endif

ScanKernel scanKernel() {
#if defined(__x86_64__) && defined(__GNUC__)
  static const ScanKernel kernel = [] {
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx2") ? &scanRanges8 : &scanRanges4;
  }();
  return kernel;
#else
  return &scanRanges4;
#endif
}

class DirectionGrid {
 public:
  void build(const Chunk& c, float bin_rad) {
    const std::size_t n = c.items.size();
    lo_ = Eigen::Vector3f::Constant(1.f);
    Eigen::Vector3f hi = Eigen::Vector3f::Constant(-1.f);
    for (const Eigen::Vector3f& d : c.item_dirs) {
      lo_ = lo_.cwiseMin(d);
      hi = hi.cwiseMax(d);
    }
    // Cells about one search angle wide; coarser when that would exceed kMaxCells (small angles).
    cell_m_ = std::max(bin_rad, 1e-3f);
    const Eigen::Vector3f extent = (hi - lo_).cwiseMax(0.f);
    const auto cellsFor = [&](float h) -> Eigen::Array3d {
      return (extent / h).array().floor().cast<double>() + 1.0;
    };
    while (cellsFor(cell_m_).prod() > kMaxCells) cell_m_ *= 1.25f;
    inv_cell_ = 1.f / cell_m_;
    const Eigen::Array3d dims = cellsFor(cell_m_);
    nx_ = static_cast<int>(dims[0]);
    ny_ = static_cast<int>(dims[1]);
    nz_ = static_cast<int>(dims[2]);
    const std::size_t n_cells = static_cast<std::size_t>(nx_) * ny_ * nz_;
    cell_start_.assign(n_cells + 1, 0);
    cell_of_.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
      const Eigen::Vector3f& d = c.item_dirs[k];
      const std::int32_t cell =
          cellIndex(clampCell(d.x() - lo_.x(), nx_), clampCell(d.y() - lo_.y(), ny_),
                    clampCell(d.z() - lo_.z(), nz_));
      cell_of_[k] = cell;
      ++cell_start_[static_cast<std::size_t>(cell) + 1];
    }
    for (std::size_t k = 0; k < n_cells; ++k) cell_start_[k + 1] += cell_start_[k];
    x_.resize(n);
    y_.resize(n);
    z_.resize(n);
    reading_.resize(n);
    fill_.assign(cell_start_.begin(), cell_start_.end() - 1);
    for (std::size_t k = 0; k < n; ++k) {
      const std::int32_t slot = fill_[cell_of_[k]]++;
      x_[slot] = c.item_dirs[k].x();
      y_[slot] = c.item_dirs[k].y();
      z_[slot] = c.item_dirs[k].z();
      reading_[slot] = c.items[k];
    }
  }

  /// Squared chord 4 sin^2(margin / 2) of unit vectors `margin_rad` apart: by its series for the
  /// small margins of the rule (truncated after a positive term: never below the exact value by
  /// more than float rounding), exactly beyond.
  static float chord2OfMargin(float margin_rad) {
    const float m2 = margin_rad * margin_rad;
    if (margin_rad < 0.3f) return m2 * (1.f - m2 * (1.f / 12.f) * (1.f - m2 * (1.f / 30.f)));
    const float half_sin = std::sin(0.5f * (margin_rad < kPi ? margin_rad : kPi));
    return 4.f * half_sin * half_sin;
  }

  /// Slot of the ray nearest to unit direction `dir` (smallest squared chord, the lowest slot
  /// among exact ties) among those closer than squared chord `chord2_max`, or -1. Chords are
  /// computed from coordinate differences: unlike a dot product near 1 they resolve angles far
  /// below the ray spacing.
  std::int32_t nearest(const Eigen::Vector3f& dir, float chord2_max) const {
    float best_d2 = chord2_max;
    std::int32_t best = -1;
    // Squared chord bound of the search, slightly widened for float rounding of the unit
    // lengths and of the cell assignment (never narrows the search).
    float chord2 = best_d2 + kChord2Slack;
    const float px = dir.x() - lo_.x(), py = dir.y() - lo_.y(), pz = dir.z() - lo_.z();
    const float reach = std::sqrt(chord2);
    if (px + reach < 0.f || py + reach < 0.f || pz + reach < 0.f) return -1;
    const int own_y = clampCell(py, ny_), own_z = clampCell(pz, nz_);
    const auto scanRow = [&](int iy, int iz, float gz2) {
      const float gy = gap(py, iy);
      const float rest2 = chord2 - gy * gy - gz2;
      if (rest2 <= 0.f) return;
      const float half_x = std::sqrt(rest2);
      if (px + half_x < 0.f) return;
      const int x_first = clampCell(px - half_x, nx_), x_last = clampCell(px + half_x, nx_);
      const std::int32_t row = cellIndex(0, iy, iz);
      const std::int32_t k_end = cell_start_[row + x_last + 1];
      for (std::int32_t k = cell_start_[row + x_first]; k < k_end; ++k) {
        const float dx = x_[k] - dir.x(), dy = y_[k] - dir.y(), dz = z_[k] - dir.z();
        const float d2 = dx * dx + dy * dy + dz * dz;
        if (d2 < best_d2 || (d2 == best_d2 && k < best)) {
          best_d2 = d2;
          best = k;
        }
      }
      chord2 = std::min(chord2, best_d2 + kChord2Slack);
    };
    // The query's own row first: its best ray usually bounds the rest of the search to a few
    // neighbouring rows, whose ranges are therefore taken after it (and shrink as it goes on).
    const float own_gz = gap(pz, own_z);
    scanRow(own_y, own_z, own_gz * own_gz);
    const float reach_after = std::sqrt(chord2);
    const int z_first = clampCell(pz - reach_after, nz_), z_last = clampCell(pz + reach_after, nz_);
    for (int iz = z_first; iz <= z_last; ++iz) {
      const float gz = gap(pz, iz);
      const float rest_y2 = chord2 - gz * gz;
      if (rest_y2 <= 0.f) continue;
      const float half_y = std::sqrt(rest_y2);
      if (py + half_y < 0.f) continue;
      const int y_first = clampCell(py - half_y, ny_), y_last = clampCell(py + half_y, ny_);
      for (int iy = y_first; iy <= y_last; ++iy) {
        if (iy != own_y || iz != own_z) scanRow(iy, iz, gz * gz);
      }
    }
    return best;
  }

  /// nearest() for `n` <= kGroup unit directions at once (`out[i]` the slot or -1; the same
  /// answers). The rays within a small radius of the group's mean direction are gathered once
  /// and every direction takes the nearest of them, lanes side by side; an answer is kept when
  /// the triangle inequality on chords proves that no nearer ray lies outside the gathered
  /// ball, else (a direction in a gap of the sweep) that direction is searched alone.
  void nearestGroup(const Eigen::Vector3f* dirs, const float* chord2_max, int n,
                    std::int32_t* out) const {
    Eigen::Vector3f centre = Eigen::Vector3f::Zero();
    float chord2_hi = 0.f, chord2_lo = 4.f;  // largest and smallest squared chord bound
    for (int i = 0; i < n; ++i) {
      centre += dirs[i];
      chord2_hi = std::max(chord2_hi, chord2_max[i]);
      chord2_lo = std::min(chord2_lo, chord2_max[i]);
    }
    const float search_chord = std::sqrt(chord2_hi + kChord2Slack);
    const float first_chord = std::sqrt(chord2_lo + kChord2Slack);
    const float centre_norm = centre.norm();
    float offset[kGroup];  // chord from each direction to the mean direction
    float spread = 0.f;
    if (centre_norm > 0.f) {
      centre /= centre_norm;
      for (int i = 0; i < n; ++i) {
        offset[i] = (dirs[i] - centre).norm();
        spread = std::max(spread, offset[i]);
      }
    }
    // Widely spread directions would gather too many rays: the group is halved (consecutive
    // queries are neighbours in the map's leaf order, so halves are tighter), down to single
    // searches.
    if (!(centre_norm > 0.f) || spread > kMaxGroupSpread || n == 1) {
      if (n > 2) {
        nearestGroup(dirs, chord2_max, n / 2, out);
        nearestGroup(dirs + n / 2, chord2_max + n / 2, n - n / 2, out + n / 2);
        return;
      }
      for (int i = 0; i < n; ++i) out[i] = nearest(dirs[i], chord2_max[i]);
      return;
    }
    // Every ray within `radius` of the mean direction is scanned (box bounds are true lower
    // bounds); within spread + search_chord that is all a direction may take.
    const float full_radius = spread * (1.f + 1e-5f) + search_chord + 1e-6f;
    const float radius =
        std::min(full_radius, spread * (1.f + 1e-5f) + kFirstChordFraction * first_chord);
    const float radius2 = radius * radius;
    const float px = centre.x() - lo_.x(), py = centre.y() - lo_.y(), pz = centre.z() - lo_.z();
    LaneState lanes;  // idle lanes repeat the last direction
    for (int i = 0; i < kGroup; ++i) {
      const int src = std::min(i, n - 1);
      lanes.x[i] = dirs[src].x();
      lanes.y[i] = dirs[src].y();
      lanes.z[i] = dirs[src].z();
      lanes.best_d2[i] = chord2_max[src];
      lanes.best[i] = -1;
    }
    const ScanKernel kernel = scanKernel();
    constexpr int kMaxRanges = 64;
    SlotRange ranges[kMaxRanges];
    int n_ranges = 0;
    const auto scanRange = [&](std::int32_t k_begin, std::int32_t k_end) {
      if (k_end <= k_begin) return;
      ranges[n_ranges++] = SlotRange{k_begin, k_end};
      if (n_ranges == kMaxRanges) {
        kernel(x_.data(), y_.data(), z_.data(), ranges, n_ranges, &lanes);
        n_ranges = 0;
      }
    };
    if (px + radius >= 0.f && py + radius >= 0.f && pz + radius >= 0.f) {
      const int z_first = clampCell(pz - radius, nz_), z_last = clampCell(pz + radius, nz_);
      for (int iz = z_first; iz <= z_last; ++iz) {
        const float gz = gap(pz, iz);
        const float rest_y2 = radius2 - gz * gz;
        if (rest_y2 <= 0.f) continue;
        const float half_y = std::sqrt(rest_y2);
        if (py + half_y < 0.f) continue;
        const int y_first = clampCell(py - half_y, ny_), y_last = clampCell(py + half_y, ny_);
        for (int iy = y_first; iy <= y_last; ++iy) {
          const float gy = gap(py, iy);
          const float rest2 = rest_y2 - gy * gy;
          if (rest2 <= 0.f) continue;
          const float half_x = std::sqrt(rest2);
          if (px + half_x < 0.f) continue;
          const int x_first = clampCell(px - half_x, nx_), x_last = clampCell(px + half_x, nx_);
          const std::int32_t row = cellIndex(0, iy, iz);
          scanRange(cell_start_[row + x_first], cell_start_[row + x_last + 1]);
        }
      }
    }
    if (n_ranges > 0) kernel(x_.data(), y_.data(), z_.data(), ranges, n_ranges, &lanes);
    const bool complete = radius >= full_radius;
    for (int i = 0; i < n; ++i) {
      const std::int32_t slot = lanes.best[i];
      // Any ray at least as near as the one found lies within its chord + offset of the mean.
      // (chord found + offset < radius, compared squared.)
      const float room = radius * (1.f - 1e-5f) - 2e-6f - offset[i];
      const bool proven = complete || (slot >= 0 && room > 0.f && lanes.best_d2[i] < room * room);
      out[i] = proven ? slot : nearest(dirs[i], chord2_max[i]);
    }
  }

  static constexpr int kGroup = kGroupLanes;

  std::int32_t readingOf(std::int32_t slot) const { return reading_[slot]; }

 private:
  static constexpr double kMaxCells = 4e6;
  static constexpr float kChord2Slack = 4e-6f;  // [-] (chord of unit vectors)^2
  // [-] chord spread of a group's directions above which they are searched one by one
  static constexpr float kMaxGroupSpread = 0.03f;
  // [-] radius of the first gathering beyond the spread, as a fraction of the smallest chord
  // bound: about the ray spacing for the default sweep (a larger one costs more rays per group,
  // a smaller one more single searches; never changes an answer)
  static constexpr float kFirstChordFraction = 0.3f;

  // Cell of coordinate `offset` (from the grid's low corner), clamped to [0, n).
  int clampCell(float offset, int n) const {
    const float f = offset * inv_cell_;
    if (!(f > 0.f)) return 0;
    if (f >= static_cast<float>(n - 1)) return n - 1;
    return static_cast<int>(f);
  }
  std::int32_t cellIndex(int ix, int iy, int iz) const { return (iz * ny_ + iy) * nx_ + ix; }
  // Distance from coordinate `offset` to cell `i`'s interval.
  float gap(float offset, int i) const {
    const float lo = static_cast<float>(i) * cell_m_;
    return std::max(0.f, std::max(lo - offset, offset - (lo + cell_m_)));
  }

  Eigen::Vector3f lo_ = Eigen::Vector3f::Zero();
  float cell_m_ = 1.f, inv_cell_ = 1.f;
  int nx_ = 1, ny_ = 1, nz_ = 1;
  std::vector<std::int32_t> cell_start_, cell_of_, fill_, reading_;
  std::vector<float> x_, y_, z_;
};

// The occlusion test of updatedDynamicProbability(), shared so that the updater can skip the
// angle (acos) of the many occluded pairs with exactly the same decision.
inline bool occludedByReading(const DynamicParams& p, float read_range_m, float map_range_m) {
  const float eps_d = static_cast<float>(p.eps_d);
  const float d_max = static_cast<float>(p.eps_a) * read_range_m;
  return read_range_m + eps_d + d_max < map_range_m;
}
}  // namespace

namespace {

// What one reading says of one map point, the weights of the reference rule: `observed` false
// when the map point lies behind the reading (occluded), `on_point` (w_p2) the reading lies on
// the map point, `seen_through` (w_d2) it lies beyond it, `weight` (w_v * w_d1) how much the pair
// counts: the reading close in angle, the surface facing the sensor.
struct PairEvidence {
  bool observed = false;
  bool confirmed = false;  // the reading within eps_d of the map point
  float weight = 0.f;
  float seen_through = 0.f;
  float on_point = 0.f;
};

// The pair's ranges already known: read_range = |read_rel|, map_range = |map_rel|,
// delta = |read_rel - map_rel| [m].
inline PairEvidence pairEvidence(const DynamicParams& p, float read_range, float map_range,
                                 float delta, const Eigen::Vector3f& map_rel, float angle_rad,
                                 const Eigen::Vector3f& normal) {
  PairEvidence e;
  const float eps_d = static_cast<float>(p.eps_d);
  const float d_max = static_cast<float>(p.eps_a) * read_range;
  e.confirmed = delta < eps_d;
  // Map points behind the reading were not observed (occluded): no update.
  if (occludedByReading(p, read_range, map_range)) return e;
  e.observed = true;
  const float w_v =
      normal.allFinite() ? kEps + (1.f - kEps) * std::fabs(normal.dot(map_rel / map_range)) : 1.f;
  const float max_angle = static_cast<float>(p.max_angle_rad);
  const float w_d1 = kEps + (1.f - kEps) * std::max(0.f, 1.f - angle_rad / max_angle);
  const float offset = delta - eps_d;
  e.seen_through = 1.f;
  if (delta < eps_d || map_range > read_range) {
    e.seen_through = kEps;
  } else if (offset < d_max) {
    e.seen_through = kEps + (1.f - kEps) * offset / d_max;
  }
  e.on_point = kEps;
  if (delta < eps_d) {
    e.on_point = 1.f;
  } else if (offset < d_max) {
    e.on_point = kEps + (1.f - kEps) * (1.f - offset / d_max);
  }
  // The evidence weight grows as the reading gets closer in angle (w_d1 -> 1) and as the surface
  // faces the sensor (w_v -> 1); ethzasl's first release used (1 - w_d1) here, its later
  // DynamicMapper (and the ICRA 2014 text) w_d1.
  e.weight = w_v * w_d1;
  return e;
}

// The reference rule (ICRA 2014): a Bayesian update with the transition probabilities, latched.
inline float pomerleauUpdate(const DynamicParams& p, float p_dynamic, const PairEvidence& e) {
  const float max_dynamic = static_cast<float>(p.max_dynamic);
  if (p_dynamic >= max_dynamic) return max_dynamic;  // latched
  const float c2 = e.weight;
  const float c1 = 1.f - c2;
  const float alpha = static_cast<float>(p.alpha);
  const float beta = static_cast<float>(p.beta);
  const float last_dyn = p_dynamic;
  const float last_static = 1.f - p_dynamic;
  const float dyn =
      c1 * last_dyn + c2 * e.seen_through * ((1.f - alpha) * last_static + beta * last_dyn);
  const float stat =
      c1 * last_static + c2 * e.on_point * (alpha * last_static + (1.f - beta) * last_dyn);
  const float sum = dyn + stat;
  if (!(sum > 0.f)) return p_dynamic;
  return dyn / sum;
}

// lgamma without the global `signgam` that std::lgamma writes: the update runs on several threads
// (the same value; every argument here is positive).
inline double logGamma(double x) {
  int sign = 0;
  return lgamma_r(x, &sign);
}

// Re-hit weight from which a point counts as seen again: one reading a quarter-weight, which is
// about what moves the reference rule's P(dynamic) from the prior 0.5 past the static 0.4.
constexpr float kConfirmingHitWeight = 0.25f;

}  // namespace

void addPersistenceObservation(float hit_weight, float miss_weight, PointEvidence* e) {
  e->miss_run += miss_weight;
  // Present again: the misses so far were the surface's own porosity (foliage, a thin pole, a
  // grazing ray, a pose error), not its disappearance. A full-weight hit ends the run, a weak
  // one (grazing, off the ray) only its share: a glancing return must not undo clear misses.
  const float ended = hit_weight * e->miss_run;
  e->misses += ended;
  e->miss_run -= ended;
  e->hits += hit_weight;
  e->session_hits = std::max(e->session_hits, 0.f) + hit_weight;
}

double persistenceDynamicProbability(const DynamicParams& p, const MapParams& map,
                                     const PointEvidence& e) {
  // Probability of the run of misses if the point is still there: E[(1 - h)^n] for its hit rate
  // h ~ Beta(hits + 1, misses + porosity_prior) = B(a, b + n) / B(a, b).
  const double a = e.hits + 1.0, b = e.misses + p.porosity_prior, n = e.miss_run;
  // No run (the common case, a point hit again): probability 1, no lgamma needed.
  const double log_present =
      n > 0.0 ? logGamma(b + n) + logGamma(a + b) - logGamma(b) - logGamma(a + b + n) : 0.0;
  // If it has gone, every ray sees through it: probability 1.
  const double pi = p.change_prior;
  const double p_gone = pi / (pi + (1.0 - pi) * std::exp(log_present));
  // Static needs the point seen again, and in this session once the session has observed it (a
  // point hit in October but only glanced at in April is not known to be there in April): until
  // then it is unknown (the prior) unless its misses alone already say it has gone.
  const bool confirmed = e.session_hits < 0.f ? e.hits >= 1.f + kConfirmingHitWeight
                                              : e.session_hits >= kConfirmingHitWeight;
  if (!confirmed && p_gone < map.dynamic_probability_threshold) return p.prior_dynamic;
  return p_gone;
}

float updatedDynamicProbability(const DynamicParams& p, float p_dynamic,
                                const Eigen::Vector3f& read_rel, const Eigen::Vector3f& map_rel,
                                float angle_rad, const Eigen::Vector3f& normal, bool* updated,
                                bool* confirmed) {
  const PairEvidence e = pairEvidence(p, read_rel.norm(), map_rel.norm(),
                                      (read_rel - map_rel).norm(), map_rel, angle_rad, normal);
  *confirmed = e.confirmed;
  *updated = e.observed;
  return e.observed ? pomerleauUpdate(p, p_dynamic, e) : p_dynamic;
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

// Map points of one parallel piece of the update's search (a subtree of the map's k-d tree or a
// block of points added since its build): enough to amortise a task, small enough for two to eight
// cores to share the pieces a chunk reaches.
constexpr std::int32_t kParallelPiecePoints = 4096;

// One thread's share of the search of one chunk: queries collected in visiting order (map points
// close to each other) and answered kGroup at a time against the chunk's direction grid. Each map
// point belongs to one piece, so its best-ray entries are written by one thread only.
class ChunkSearch {
 public:
  struct Shared {
    const DirectionGrid* grid;
    const Sweep* sweep;
    const std::vector<Eigen::Vector3f>* ray_dirs;  // per reading: unit ray from its own origin
    std::vector<float>* best_cos;                  // per map point
    std::vector<std::int32_t>* best_reading;       // per map point
    float bin_rad;
  };
  ChunkSearch(const Shared& shared, const Chunk& chunk, float cutoff2)
      : s_(shared), c_(chunk), cutoff2_(cutoff2) {}

  void add(std::int32_t m, const Eigen::Vector3f& q) {
    const Eigen::Vector3f v = q - c_.origin;
    const float r2 = v.squaredNorm();
    if (r2 > cutoff2_ || r2 < 1e-8f) return;
    const float inv_r = 1.f / std::sqrt(r2);
    const float sin_el = v.z() * inv_r;
    // Direction error of using the chunk's mean origin instead of the point's own.
    const float margin = s_.bin_rad + c_.origin_spread_m * inv_r;
    // |sin a - sin b| <= |a - b|: no ray of the chunk's elevation band is within margin.
    if (sin_el < c_.sin_el_min - margin || sin_el > c_.sin_el_max + margin) return;
    // The point's scratch entries are read when its batch is answered: fetched meanwhile (map
    // points of a tree leaf are scattered over the map's arrays).
    __builtin_prefetch(&(*s_.best_cos)[m], 1);
    __builtin_prefetch(&(*s_.best_reading)[m], 1);
    batch_m_[batch_n_] = m;
    batch_q_[batch_n_] = q;
    batch_dir_[batch_n_] = v * inv_r;
    batch_chord2_[batch_n_] = DirectionGrid::chord2OfMargin(margin);
    if (++batch_n_ == kGroup) flush();
  }

  void flush() {
    s_.grid->nearestGroup(batch_dir_, batch_chord2_, batch_n_, batch_slot_);
    for (int i = 0; i < batch_n_; ++i) {
      if (batch_slot_[i] < 0) continue;
      const std::int32_t m = batch_m_[i];
      const std::int32_t j = s_.grid->readingOf(batch_slot_[i]);
      const Eigen::Vector3f w = batch_q_[i] - s_.sweep->origins[j];
      const float cos_angle = (*s_.ray_dirs)[j].dot(w) / w.norm();
      if (cos_angle > (*s_.best_cos)[m]) {
        (*s_.best_cos)[m] = cos_angle;
        (*s_.best_reading)[m] = j;
        touched_first_ = std::min(touched_first_, m);
        touched_last_ = std::max(touched_last_, m);
      }
    }
    batch_n_ = 0;
  }

  std::int32_t touchedFirst() const { return touched_first_; }
  std::int32_t touchedLast() const { return touched_last_; }

 private:
  static constexpr int kGroup = DirectionGrid::kGroup;
  const Shared& s_;
  const Chunk& c_;
  const float cutoff2_;
  std::int32_t batch_m_[kGroup];
  Eigen::Vector3f batch_q_[kGroup], batch_dir_[kGroup];
  float batch_chord2_[kGroup];  // squared chord of each query's margin
  std::int32_t batch_slot_[kGroup];
  int batch_n_ = 0;
  std::int32_t touched_first_ = std::numeric_limits<std::int32_t>::max();
  std::int32_t touched_last_ = -1;
};

// Rows x columns layout; `inv_two_pi` multiplication kept as in the first implementation so that
// cells (and thus tie-breaking between equally near rays) are bit-identical.
int colOfRow(const std::vector<int>& row_cols, int row, float azimuth) {
  const int cols = row_cols[row];
  const float inv_two_pi = 1.f / (2.f * kPi);
  return std::min(cols - 1, std::max(0, static_cast<int>((azimuth + kPi) * inv_two_pi * cols)));
}

}  // namespace

// The chunk of readings [begin, end): mean origin, bounds, and the readings grouped by the cells
// of the (row, column) direction layout about the mean origin. max_range_m stays 0 when no reading
// has a direction (the chunk is then dropped).
template <typename RowOf, typename ColOf>
Chunk makeChunk(const Sweep& sweep, std::size_t begin, std::size_t end,
                const std::vector<int>& row_cols, const RowOf& rowOf, const ColOf& colOf) {
  const int n_rows = static_cast<int>(row_cols.size());
  Chunk c;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (std::size_t j = begin; j < end; ++j) sum += sweep.origins[j].cast<double>();
  c.origin = (sum / static_cast<double>(end - begin)).cast<float>();
  std::vector<std::pair<int, int>> row_col(end - begin, std::make_pair(-1, -1));
  for (std::size_t j = begin; j < end; ++j) {
    c.origin_spread_m = std::max(c.origin_spread_m, (sweep.origins[j] - c.origin).norm());
    const Eigen::Vector3f v = sweep.points[j] - c.origin;
    const float r = v.norm();
    // A reading at its origin has no direction; a non-finite one (an unsanitised sweep) is
    // left out of the chunk's grids rather than poisoning their bounds.
    if (!(r > 0.f) || !std::isfinite(r)) continue;
    c.max_range_m = std::max(c.max_range_m, r);
    const float s = std::max(-1.f, std::min(1.f, v.z() / r));
    c.sin_el_min = std::min(c.sin_el_min, s);
    c.sin_el_max = std::max(c.sin_el_max, s);
    const int row = rowOf(std::asin(s));
    row_col[j - begin] = std::make_pair(row, colOf(row, std::atan2(v.y(), v.x())));
  }
  if (c.max_range_m <= 0.f) return c;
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
  return c;
}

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
  for (int r = 0; r < n_rows; ++r) {
    const float lo = -kPi / 2 + bin * static_cast<float>(r);
    const float hi = std::min(kPi / 2, lo + bin);
    const float cos_min = std::max(0.f, std::min(std::cos(lo), std::cos(hi)));
    row_cos_min[r] = cos_min;
    row_cols[r] = std::max(1, static_cast<int>(std::floor(2.f * kPi * cos_min / bin)));
  }
  const float inv_bin = 1.f / bin;
  const auto rowOf = [&](float elevation) {
    return std::min(n_rows - 1, std::max(0, static_cast<int>((elevation + kPi / 2) * inv_bin)));
  };
  const auto colOf = [&](int row, float azimuth) { return colOfRow(row_cols, row, azimuth); };
  // Chunks of consecutive reading points whose origins stay within origin_chunk_m of the first:
  // their bounds in order, then each chunk's grid of directions, in parallel.
  std::vector<std::pair<std::size_t, std::size_t>> bounds;
  const float chunk_m = static_cast<float>(p_.origin_chunk_m);
  for (std::size_t i = 0; i < n_read;) {
    const std::size_t begin = i;
    const Eigen::Vector3f first = sweep.origins[i];
    // At least the first reading is taken, so that a non-finite origin (no distance is <= a
    // NaN) cannot stall the loop.
    do {
      ++i;
    } while (i < n_read && (sweep.origins[i] - first).norm() <= chunk_m);
    bounds.emplace_back(begin, i);
  }
  const int workers = workerThreads(p_.threads);
  std::vector<Chunk> all_chunks(bounds.size());
  parallelFor(static_cast<std::int64_t>(bounds.size()), 1, workers,
              [&](std::int64_t first, std::int64_t last, int) {
                for (std::int64_t k = first; k < last; ++k)
                  all_chunks[k] =
                      makeChunk(sweep, bounds[k].first, bounds[k].second, row_cols, rowOf, colOf);
              });
  std::vector<Chunk> chunks;  // those with a reading away from their origin
  chunks.reserve(all_chunks.size());
  for (Chunk& c : all_chunks)
    if (c.max_range_m > 0.f) chunks.push_back(std::move(c));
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
  std::vector<float> read_range_m(n_read);  // [m] each reading's range from its own origin
  for (std::size_t j = 0; j < n_read; ++j) {
    const Eigen::Vector3f u = sweep.points[j] - sweep.origins[j];
    const float n = u.norm();
    read_range_m[j] = n;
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
  // The rule for one map point and one chunk: the ray of the chunk nearest in angle about the
  // chunk's mean origin, among those within margin = bin + origin spread / range, replaces the
  // point's best so far when nearer in angle seen from its own origin. Chunks are taken in order;
  // within a chunk the map is cut into disjoint pieces (subtrees, blocks of points added since
  // the last tree build) searched in parallel: every point sees the chunks in the same order for
  // any thread count, so the result is the same.
  DirectionGrid grid;
  std::vector<KdTree::Subtree> pieces;
  if (use_tree) pieces = tree.subtrees(kParallelPiecePoints);
  const std::int32_t n_tree = static_cast<std::int32_t>(use_tree ? tree.size() : 0);
  const std::int32_t n_pending_blocks =
      (static_cast<std::int32_t>(n_map) - n_tree + kParallelPiecePoints - 1) / kParallelPiecePoints;
  const std::int32_t n_pieces =
      use_tree ? static_cast<std::int32_t>(pieces.size()) + n_pending_blocks : 1;
  ChunkSearch::Shared shared{&grid, &sweep, &ray_dirs_, &best_cos_, &best_reading_, bin};
  for (const Chunk& c : chunks) {
    grid.build(c, bin);
    // A map point farther than every reading (plus the tolerances) can only be occluded.
    const float cutoff = c.max_range_m * (1.f + eps_a) + eps_d + c.origin_spread_m;
    const float cutoff2 = std::min(range2, cutoff * cutoff);
    const float cutoff_m = std::sqrt(cutoff2);
    std::vector<std::unique_ptr<ChunkSearch>> searches;  // one per worker
    for (int w = 0; w < workers; ++w) searches.emplace_back(new ChunkSearch(shared, c, cutoff2));
    const auto searchPiece = [&](std::int32_t piece, ChunkSearch* search) {
      if (!use_tree) {
        for (const std::int32_t m : candidates_) search->add(m, pos[m]);
      } else if (piece < static_cast<std::int32_t>(pieces.size())) {
        // The map's k-d tree: subtrees whose bounding ball no ray of the chunk can reach are
        // skipped.
        tree.walk(pieces[piece], [&](const Eigen::Vector3f& lo, const Eigen::Vector3f& hi,
                                     std::int32_t begin, std::int32_t end) {
          const Eigen::Vector3f center = 0.5f * (lo + hi);
          const float radius_m = 0.5f * (hi - lo).norm();
          if (!chunkMayReach(c, center, radius_m, cutoff_m, bin, row_cols, row_cos_min, rowOf))
            return false;
          if (end - begin > kWalkNodePoints) return true;
          for (std::int32_t k = begin; k < end; ++k)
            search->add(tree.originalIndex(k), tree.leafPoint(k));
          search->flush();
          return false;
        });
      } else {
        // Points added since the last tree build.
        const std::int32_t block = piece - static_cast<std::int32_t>(pieces.size());
        const std::int32_t first = n_tree + block * kParallelPiecePoints;
        const std::int32_t last =
            std::min(static_cast<std::int32_t>(n_map), first + kParallelPiecePoints);
        for (std::int32_t m = first; m < last; ++m) search->add(m, pos[m]);
      }
      search->flush();
    };
    parallelFor(n_pieces, 1, workers, [&](std::int64_t begin, std::int64_t end, int worker) {
      for (std::int64_t piece = begin; piece < end; ++piece)
        searchPiece(static_cast<std::int32_t>(piece), searches[worker].get());
    });
    for (const auto& search : searches) {
      touched_first = std::min(touched_first, search->touchedFirst());
      touched_last = std::max(touched_last, search->touchedLast());
    }
  }
  auto& p_dyn = map->pDynamicMutable();
  auto& observations = map->observationsMutable();
  auto& last_seen = map->lastSeenMutable();
  auto& evidence = map->evidenceMutable();
  const auto& normals = map->normals();
  const bool has_times = !sweep.time_offsets_s.empty();
  // Each map point's update reads and writes only its own entries; the counts are integer sums.
  std::vector<DynamicUpdateStats> counts(static_cast<std::size_t>(workers));
  const auto updatePoint = [&](std::int32_t m, DynamicUpdateStats* count) {
    const std::int32_t j = best_reading_[m];
    if (j < 0 || best_cos_[m] < cos_max_angle) return;
    ++count->matched;
    const Eigen::Vector3f& o = sweep.origins[j];
    const Eigen::Vector3f read_rel = sweep.points[j] - o;
    const Eigen::Vector3f map_rel = pos[m] - o;
    const float read_range = read_range_m[j];  // = read_rel.norm(), computed once per reading
    const float map_range = map_rel.norm();
    // Most matched points of a sweep lie behind its readings: decided before the angle is needed.
    if (occludedByReading(p_, read_range, map_range)) {
      ++count->occluded;
      return;
    }
    const float angle = std::acos(std::min(1.f, best_cos_[m]));
    const PairEvidence e = pairEvidence(p_, read_range, map_range, (read_rel - map_rel).norm(),
                                        map_rel, angle, normals[m]);
    if (!e.observed) {
      ++count->occluded;
      return;
    }
    ++count->updated;
    PointEvidence& record = evidence[m];
    addPersistenceObservation(e.weight * e.on_point, e.weight * e.seen_through, &record);
    if (p_.rule == DynamicRule::kPomerleau2014) {
      if (p_dyn[m] >= static_cast<float>(p_.max_dynamic)) ++count->latched;
      p_dyn[m] = pomerleauUpdate(p_, p_dyn[m], e);
    } else {
      p_dyn[m] = static_cast<float>(persistenceDynamicProbability(p_, map->params(), record));
    }
    if (e.confirmed) {
      ++count->confirmed;
      ++observations[m];
      last_seen[m] = sweep.stamp_s + (has_times ? sweep.time_offsets_s[j] : 0.f);
    }
  };
  if (touched_first <= touched_last) {
    parallelFor(touched_last - touched_first + 1, 2048, workers,
                [&](std::int64_t begin, std::int64_t end, int worker) {
                  for (std::int64_t k = begin; k < end; ++k)
                    updatePoint(touched_first + static_cast<std::int32_t>(k), &counts[worker]);
                });
  }
  for (const DynamicUpdateStats& count : counts) {
    stats.matched += count.matched;
    stats.occluded += count.occluded;
    stats.updated += count.updated;
    stats.latched += count.latched;
    stats.confirmed += count.confirmed;
  }
  if (touched_first <= touched_last) {
    std::fill(best_cos_.begin() + touched_first, best_cos_.begin() + touched_last + 1, -2.f);
    std::fill(best_reading_.begin() + touched_first, best_reading_.begin() + touched_last + 1, -1);
  }
  scratch_clean_ = true;
  return stats;
}

}  // namespace asv_map_maintenance
