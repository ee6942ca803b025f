// A small static 3D k-d tree over float points (nanoflann-like, no templates in the header).
//
// The map keeps one of these between registrations and rebuilds it only when enough points were
// added, so that a sweep's nearest-neighbour queries never pay for a build. Points are copied in
// leaf order so that a leaf scan touches contiguous memory. Searches prune by the distance to a
// node's box (accumulated per axis), not only to its split plane. The build makes its lower
// levels' subtrees in parallel; the tree (its nodes, their order, every answer) is the same for
// any number of threads.
#pragma once

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace asv_map_maintenance {

class KdTree {
 public:
  /// Builds the tree over `points` (indices into this vector are returned by queries) on up to
  /// `threads` threads (0: all cores). Non-finite points must not be passed: the map never stores
  /// them.
  void build(const std::vector<Eigen::Vector3f>& points, int leaf_size = 12, int threads = 1);
  void clear();

  /// Index of the nearest point within sqrt(max_distance_sq) [m], or -1 when there is none;
  /// `distance_sq` [m^2] receives its squared distance.
  int nearest(const Eigen::Vector3f& query, float max_distance_sq, float* distance_sq) const;
  /// A query's previous answer, kept by a caller whose query moves little between calls (ICP's
  /// iterations): the point (leaf order) and the leaf (node) that holds it.
  struct NearestHint {
    std::int32_t point = -1;
    std::int32_t cell = -1;
  };
  /// As nearest(), but in leaf order and started from `hint` (updated to the answer): the search
  /// scans the hint's leaf, then climbs, searching each sibling subtree, until the query lies
  /// farther inside the climbed node's region than its best point (no point outside can then be
  /// nearer). The answer is still the exact nearest neighbour (among equally near points the
  /// first in leaf order, whatever the hint). Convert with originalIndex().
  int nearestLeaf(const Eigen::Vector3f& query, float max_distance_sq, NearestHint* hint,
                  float* distance_sq) const;
  int originalIndex(int leaf) const { return original_index_[leaf]; }
  /// The k nearest points sorted by distance (fewer when the tree holds fewer, or when they are
  /// farther than sqrt(max_distance_sq) [m]); among equally distant points the first in leaf
  /// order, so the answer does not depend on the search order.
  void knn(const Eigen::Vector3f& query, int k, float max_distance_sq, std::vector<int>* indices,
           std::vector<float>* distances_sq) const;
  /// Every point within `radius` [m] of `query` (unordered).
  void radius(const Eigen::Vector3f& query, float radius, std::vector<int>* indices) const;

  /// A piece of the tree for parallel walks: node `node` and its box [m].
  struct Subtree {
    std::int32_t node = 0;
    Eigen::Vector3f lo = Eigen::Vector3f::Zero();
    Eigen::Vector3f hi = Eigen::Vector3f::Zero();
  };
  /// Disjoint subtrees of at most `max_points` points each (or leaves), in walk order; together
  /// they hold every point. Empty for an empty tree.
  std::vector<Subtree> subtrees(std::int32_t max_points) const;
  /// walk() restricted to one subtree.
  template <typename Visit>
  void walk(const Subtree& subtree, const Visit& visit) const {
    walkRecursive(subtree.node, subtree.lo, subtree.hi, visit);
  }

  /// Depth-first walk: `visit(lo, hi, begin, end)` receives each node's box [m] (bounds from the
  /// split planes, not tight) and its points [begin, end) in leaf order, and returns true to
  /// descend into the node's children (ignored at leaves).
  template <typename Visit>
  void walk(const Visit& visit) const {
    if (!nodes_.empty()) walkRecursive(0, bounds_lo_, bounds_hi_, visit);
  }
  Eigen::Vector3f leafPoint(int leaf) const {
    return Eigen::Vector3f(leaf_x_[leaf], leaf_y_[leaf], leaf_z_[leaf]);
  }

  std::size_t size() const { return original_index_.size(); }
  bool empty() const { return original_index_.empty(); }
  /// Bytes held by the structure (points copy, index and nodes).
  std::size_t memoryBytes() const;

 private:
  struct Node {
    float split;         // [m] split coordinate (internal nodes)
    std::int32_t begin;  // first point of the subtree in leaf order
    std::int32_t end;    // one past the last point
    std::int32_t right;  // index of the right child; -1 for a leaf (left child is this + 1)
    std::int32_t dim;    // split axis 0..2 (internal nodes)
  };
  // The region of space a node stands for (bounded by its ancestors' split planes; unbounded
  // beyond the outermost ones): every point of the tree outside it lies on or beyond a face.
  struct Cell {
    Eigen::Vector3f lo;
    Eigen::Vector3f hi;
  };

  struct KnnResult;  // the k best (distance, leaf) so far, sorted

  // Builds the subtree of points (*order)[begin, end) into `nodes` (its root at nodes->size()).
  // With `ranges`, the nodes `depth_left` levels down are not built: each becomes a mark for the
  // subtree of its range, appended to `ranges` (buildInParallel builds them).
  static std::int32_t buildRecursive(std::vector<Node>* nodes, std::vector<std::int32_t>* order,
                                     std::int32_t begin, std::int32_t end,
                                     const std::vector<Eigen::Vector3f>& points, int leaf_size,
                                     int depth_left,
                                     std::vector<std::pair<std::int32_t, std::int32_t>>* ranges);
  void buildInParallel(std::vector<std::int32_t>* order, const std::vector<Eigen::Vector3f>& points,
                       int workers);
  // Appends the top levels' node `top_id` to nodes_, its marked subtrees replaced by theirs.
  std::int32_t spliceRecursive(const std::vector<Node>& top, std::int32_t top_id,
                               const std::vector<std::vector<Node>>& subtrees);
  void subtreesRecursive(std::int32_t id, const Eigen::Vector3f& lo, const Eigen::Vector3f& hi,
                         std::int32_t max_points, std::vector<Subtree>* out) const;
  // `offsets` [m] per axis from the query to the node's box, `box_d2` [m^2] their squared sum.
  void nearestRecursive(std::int32_t node, const Eigen::Vector3f& q, Eigen::Vector3f* offsets,
                        float box_d2, float* best_d2, std::int32_t* best,
                        std::int32_t* best_cell) const;
  // Records every node's cell and parent.
  void cellsRecursive(std::int32_t node, const Eigen::Vector3f& lo, const Eigen::Vector3f& hi);
  // Squared distances [m^2] of the leaf-order points [begin, begin + n) to q, n <= kScanBlock,
  // rounded as Eigen's squaredNorm of the difference (x^2 + (y^2 + z^2)).
  static constexpr std::int32_t kScanBlock = 16;
  void squaredDistances(std::int32_t begin, std::int32_t n, const Eigen::Vector3f& q,
                        float* d2) const;
  // The leaf scan of the searches: the first point of [begin, end) strictly nearer than
  // *best_d2 in (distance, leaf order), or none.
  bool scanLeaf(const Node& leaf, const Eigen::Vector3f& q, float* best_d2,
                std::int32_t* best) const;
  void knnRecursive(std::int32_t node, const Eigen::Vector3f& q, Eigen::Vector3f* offsets,
                    float box_d2, KnnResult* result) const;
  void radiusRecursive(std::int32_t node, const Eigen::Vector3f& q, float r2,
                       std::vector<int>* out) const;

  template <typename Visit>
  void walkRecursive(std::int32_t id, const Eigen::Vector3f& lo, const Eigen::Vector3f& hi,
                     const Visit& visit) const {
    const Node& node = nodes_[id];
    if (!visit(lo, hi, node.begin, node.end) || node.right < 0) return;
    // Left holds coordinates <= split, right >= split (nth_element at the median).
    Eigen::Vector3f left_hi = hi, right_lo = lo;
    left_hi[node.dim] = node.split;
    right_lo[node.dim] = node.split;
    walkRecursive(id + 1, lo, left_hi, visit);
    walkRecursive(node.right, right_lo, hi, visit);
  }

  int leaf_size_ = 12;
  Eigen::Vector3f bounds_lo_ = Eigen::Vector3f::Zero();  // [m] box of all points
  Eigen::Vector3f bounds_hi_ = Eigen::Vector3f::Zero();
  std::vector<Node> nodes_;
  std::vector<Cell> cells_;           // per node
  std::vector<std::int32_t> parent_;  // per node (-1 for the root)
  // The points in leaf order, one array per coordinate [m]: a leaf's squared distances are then
  // computed side by side (SIMD lanes).
  std::vector<float> leaf_x_, leaf_y_, leaf_z_;
  std::vector<std::int32_t> original_index_;  // leaf order -> caller's index
};

}  // namespace asv_map_maintenance
