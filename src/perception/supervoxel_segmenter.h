#pragma once
/// \file
/// SupervoxelSegmenter: VCCS supervoxels (Papon et al., CVPR 2013) and the paper's object step
/// (Mateo et al. 2016, Sec. 3.3): the supervoxel nearest the workspace centroid, merged with the
/// supervoxels connected to it, gives P^O.
///
/// Steps of Segment:
///  1. Voxels at `voxel_resolution` (the pipeline's leaf): key (floor(x/r), floor(y/r),
///     floor(z/r)) packed in 64 bits; points sorted by (key, point bytes), so voxels are ordered
///     by key and every sum runs in an order that does not depend on the input order (an LSD
///     radix sort, geometry/radix_sort.h, on the key relative to the scene's box when that fits
///     32 bits — a crop does — else a comparison sort; the points of one voxel by their bytes).
///     A voxel holding any kPointHand point is a hand voxel.
///  2. 26-adjacency from the key order (no kd-tree, no hashing): the three keys of each of the
///     nine (dx, dy) rows around a voxel are consecutive integers, so nine cursors moving
///     forward over the sorted keys find every neighbour; stored once as neighbour lists (at
///     most kMeanNeighbours per point on average). An open-addressing hash of the keys serves
///     normal_ring 2 and the seed cells.
///  3. Voxel normal: PCA of the voxel centroids of its (2·normal_ring+1)^3 neighbourhood (object
///     voxels only), oriented towards the camera; zero (unknown) with fewer
///     than 3 voxels. The direction from SmallestEigenvector3 (closed form; Jacobi only where
///     the smallest two eigenvalues meet).
///  4. Seeds: one candidate per occupied cell of the `seed_resolution` grid, the object voxel of
///     that cell nearest the cell centre (tie: lower voxel key). A voxel lies in one cell only,
///     so no two seeds share a voxel. Kept when at least min_seed_support × π(R_seed/2)²/r²
///     voxels (the count of a flat disc) lie within R_seed/2 of it, reached through the
///     adjacency graph (noise across a gap does not count).
///  5. Expansion. Distance (the paper's VCCS formula, Papon Eq. 4, with m = 1 because colour is
///     normalised):
///        D = sqrt( w_c·Dc² + w_s·Ds²/(3·R_seed²) + w_n·Dn² ),
///     Dc = |rgb_v − rgb_s| / 255 (in [0, √3]), Ds = |p_v − p_s| (m), Dn = 1 − |n_v·n_s| (0 when
///     either normal is unknown). Each round grows every supervoxel from its seed voxel over the
///     adjacency graph by best-first search: one indexed min-heap holds the frontier (unowned
///     voxels next to an owned one, each keyed by its best (D², supervoxel) so far); the
///     smallest pops and is owned, its neighbours are re-scored. Every voxel connected to a seed
///     is owned and every supervoxel is 26-connected, in any round. Round 0 scores against the
///     seed voxel's own features; each later round re-scores every voxel against the centroids
///     (mean position, mean colour, normalised sum of voxel normals) of the round before and
///     grows from the supervoxel's voxel nearest its centroid (as VCCS reseeds). Hysteresis:
///     a voxel's owner of the last round scores owner_keep·D² (without it, voxels on a box edge,
///     whose PCA normals lie between the faces', kept changing owner for 20+ rounds in the
///     tests; with 0.5 the two-box scene settles in 5). Rounds stop when no voxel changes
///     owner, or after max_iterations (rounds(), converged(); a fixed point is not guaranteed).
///     Ties: smaller D², then smaller supervoxel index (= seed cell order), then smaller voxel
///     index. A seed voxel always belongs to its supervoxel.
///  6. Supervoxel adjacency: a fixed bitset (bit (a, b) when a voxel of a is 26-adjacent to one
///     of b). Hand voxels are never owned and never in the object; with bridge_hand they bridge:
///     the supervoxels one 26-connected hand component touches become adjacent (a finger across
///     the object splits its visible surface into strips, as the Euclidean backend handles with
///     its touch sets).
///  7. Object: the supervoxel owning the object voxel nearest hints.seed (tie: lower key), within
///     max_seed_distance; then the merge. Criterion: connected, as the paper says — adjacent, or
///     bridged through one hand component, or touching a hand link (bone or fingertip, seen from
///     the camera within touch_distance: perception/link_touch.h, the Euclidean backend's rule)
///     that a supervoxel of the object touches; transitively, until nothing joins. Fingers in
///     front of the object are centimetres nearer the camera than its surface, so their voxels
///     are rarely 26-adjacent to it: on the bench's sponge grasp only the link rule joins the
///     strips the fingers cut (P^O 394 points without it, as the Euclidean backend's 395 with
///     touch_distance 0). Points emitted in scene order.
///
/// Where PCL 1.13's SupervoxelClustering (segmentation/impl/supervoxel_clustering.hpp) differs,
/// and what this avoids:
///  - its first expansion round scores voxels against a centroid that is still zero (the helper's
///    centroid is only set by updateCentroid after the first expand), i.e. against the camera
///    origin; the seed voxel keeps distance FLT_MAX, so a neighbour supervoxel can steal it;
///    here round 0 scores against the seed voxel and the seed voxel is never stolen;
///  - each expand rescans every owned voxel instead of a frontier, and an owned voxel is never
///    re-scored after its centroid moves; here a heap frontier, and every round re-scores all;
///  - a fixed number of layers, int(1.8·R_seed/R_voxel) − 1, leaves voxels farther from every seed
///    unlabelled (PCL PR #1480 proposed a fix, never merged); here growth runs until the frontier
///    is empty;
///  - seeds snap to the voxel nearest the seed cell centre anywhere (kd-tree), so two cells can
///    give the same seed voxel: duplicate supervoxels; here the voxel is searched in the cell;
///  - voxelDataDistance is linear (w_s·Ds/R + w_c·Dc + w_n·Dn), not the documented formula;
///  - std::map / std::vector / boost containers allocate on every call; here nothing does.
///
/// Errors (Segment): kUnavailable when no object voxel, no seed or no labelled voxel within
/// max_seed_distance of hints.seed, or the object has fewer than min_points points;
/// kResourceExhausted when scene exceeds Init's max_points, the voxels have more than
/// kMeanNeighbours × max_points adjacencies (a solid block, not a seen surface), or `object`
/// fills (a prefix kept);
/// kInvalidArgument on an invalid config or a point beyond ±2^20 voxels of the origin.
/// Seeds beyond max_supervoxels are dropped (dropped_seeds()); voxels only they would reach stay
/// unlabelled.
/// Complexity: O(n) sort (O(n log n) beyond 2^32 cells) + O(n · (2·normal_ring+1)^3) lookups for the normals +
/// O(rounds · n · (26 + log n)) for the expansion + O(S²/64) for the adjacency (S supervoxels)
/// + O(n × hand links) for the touch sets (mostly culled) + O(S × joins) for the merge.
/// Measured (the skipped "benchmark" test case, x86-64 host): ~42 M instructions per Segment
/// for 3969 voxels and 150 supervoxels, 8 rounds; about 55 % in the rounds, 14 % in the normals.
/// Memory (from Init, max_points = n, max_supervoxels = S): about 206 bytes per point (64 of
/// them the neighbour lists) plus 8 bytes per hash slot (two tables of at least 2n slots each),
/// S²/8 bytes of adjacency bitset and about 130 bytes per supervoxel; no heap, no recursion.

#include <cstdint>

#include "core/arena.h"
#include "perception/object_segmenter.h"

namespace gw {

struct SupervoxelConfig {
  float voxel_resolution = 0.002f;  ///< m; the pipeline sets it to its voxel leaf every frame
  float seed_resolution = 0.015f;   ///< m; R_seed
  float colour_weight = 0.2f;       ///< w_c
  float spatial_weight = 0.4f;      ///< w_s
  float normal_weight = 1.0f;       ///< w_n
  float min_seed_support = 0.1f;    ///< fraction of a flat disc's voxels within R_seed/2
  std::uint32_t normal_ring = 1;    ///< voxels each side for the normal's PCA (1 or 2)
  float owner_keep = 0.5f;          ///< a voxel's owner of the last round scores owner_keep·D²
  std::uint32_t max_iterations = 8; ///< expansion rounds at most (>= 1)
  bool bridge_hand = true;          ///< hand components join the supervoxels they touch
  float touch_distance = 0.03f;     ///< m; a supervoxel this close to a hand link touches it (0: off)
  std::size_t min_points = 30;      ///< a smaller object is no object
  float max_seed_distance = 0.15f;  ///< m; the seed voxel must be this close to hints.seed
};

/// kOk, or kInvalidArgument naming the field ("supervoxel: seed_resolution ...").
[[nodiscard]] Status ValidateSupervoxelConfig(const SupervoxelConfig& cfg);

class SupervoxelSegmenter final : public ObjectSegmenter {
 public:
  static constexpr std::uint32_t kNoLabel = 0xFFFFFFFFu;
  /// Capacity of the voxel adjacency lists, per point on average (a voxel of a seen surface has
  /// 8-17 of its 26 neighbours; a solid block of voxels would need 26).
  static constexpr std::size_t kMeanNeighbours = 16;

  /// Sizes the work memory for scenes of up to max_points points and max_supervoxels seeds.
  /// Errors: kInvalidArgument if max_points >= 2^30 or max_supervoxels is 0 or > 65536;
  /// arena errors.
  [[nodiscard]] Status Init(Arena& arena, std::size_t max_points, std::size_t max_supervoxels = 1024);
  void set_config(const SupervoxelConfig& cfg) { cfg_ = cfg; }
  [[nodiscard]] const SupervoxelConfig& config() const { return cfg_; }
  [[nodiscard]] Status Segment(std::span<const Point> scene, const SegmentationHints& hints,
                               Vector<Point>& object) override;

  /// Of the last Segment: voxels (object + hand), supervoxels, expansion rounds run, whether
  /// the last round changed no owner, seeds beyond capacity, object voxels left unlabelled
  /// (not connected to any kept seed), supervoxels merged into P^O (seed one included).
  [[nodiscard]] std::size_t voxels() const { return voxels_; }
  [[nodiscard]] std::size_t supervoxels() const { return supervoxels_; }
  [[nodiscard]] std::size_t rounds() const { return rounds_; }
  [[nodiscard]] bool converged() const { return converged_; }
  [[nodiscard]] std::size_t dropped_seeds() const { return dropped_seeds_; }
  [[nodiscard]] std::size_t unlabelled() const { return unlabelled_; }
  [[nodiscard]] std::size_t object_supervoxels() const { return object_supervoxels_; }
  /// Supervoxels of P^O that joined through a hand link only (not adjacency or a hand component).
  [[nodiscard]] std::size_t touch_merged() const { return touch_merged_; }

  /// Inspection of the last Segment (tests, tools). Voxel i < voxels(), in ascending key order.
  struct VoxelKey {
    std::int32_t x, y, z;
  };
  [[nodiscard]] VoxelKey voxel_key(std::size_t i) const;
  [[nodiscard]] bool voxel_is_hand(std::size_t i) const { return vhand_[i] != 0; }
  /// Owner of voxel i, or kNoLabel (hand voxel, or not connected to a kept seed).
  [[nodiscard]] std::uint32_t voxel_label(std::size_t i) const { return vlabel_[i]; }
  /// Label of the voxel holding scene point i, or kNoLabel (invalid point, hand, unlabelled).
  [[nodiscard]] std::uint32_t point_label(std::size_t i) const;
  /// Whether supervoxels a and b are adjacent (bridges included).
  [[nodiscard]] bool adjacent(std::uint32_t a, std::uint32_t b) const;

 private:
  struct Order {
    std::uint64_t key;
    std::uint32_t point;
    std::uint32_t rank;  // the key relative to the scene's key box, when it fits 32 bits
  };
  // Sorts order_[0, m) by (key, point bytes): LSD radix on rank, then ties by bytes.
  void SortOrder(std::span<const Point> scene, std::size_t m, const std::int64_t lo[3], const std::int64_t hi[3]);
  struct Centroid {
    Eigen::Vector3f p, rgb, n;
  };
  struct Accum {
    double p[3], rgb[3];
    float n[3];
    std::uint32_t count;
  };
  [[nodiscard]] std::uint32_t Find(std::uint64_t key) const;
  [[nodiscard]] std::uint32_t FindCell(std::uint64_t key, std::uint32_t cells, bool& inserted);
  [[nodiscard]] float Distance2(std::uint32_t v, const Centroid& c) const;
  struct HeapEntry {
    std::uint64_t key;  // D² float bits << 32 | supervoxel
    std::uint32_t voxel;
  };
  void HeapPush(std::uint32_t v);
  void HeapUp(std::uint32_t pos);
  std::uint32_t HeapPop();
  std::size_t Expand();
  void UpdateCentroids();
  void SetAdjacent(std::uint32_t a, std::uint32_t b);

  SupervoxelConfig cfg_;
  std::size_t max_supervoxels_ = 0;
  std::size_t words_ = 0;  // uint64 per adjacency row
  // Per point.
  std::span<Order> order_, order_tmp_;
  std::span<std::uint32_t> point_voxel_;
  // Per voxel.
  std::span<std::uint64_t> vkey_;
  std::span<Eigen::Vector3f> vpos_, vrgb_, vnormal_;
  std::span<std::uint32_t> nbr_start_, nbr_, vlabel_, vtent_, vheap_pos_, vstamp_, queue_;
  std::size_t nbr_capacity_ = 0;  // adjacencies kept (nbr_ has 27 more: the neighbour pass's slack)
  std::span<HeapEntry> heap_;
  std::span<float> vdist_;
  std::span<std::uint8_t> vhand_, vdone_;
  // Hash: slot -> voxel index (kNoLabel = empty); slots used last frame, for O(n) clearing.
  std::span<std::uint32_t> slots_, cell_slots_;
  std::uint32_t slot_bits_ = 0;
  // Seed cells (reuse the per-voxel arrays' size): cell key, best voxel, its distance.
  std::span<std::uint64_t> cell_key_;
  std::span<std::uint32_t> cell_best_;
  std::span<float> cell_dist_;
  // Per supervoxel.
  std::span<std::uint32_t> seed_, sv_stamp_, sv_queue_;
  std::span<Centroid> centroid_;
  std::span<Accum> accum_;
  std::span<std::uint64_t> adjacency_;
  std::span<std::uint8_t> in_object_;
  std::span<std::uint64_t> touch_;  // 2 words per supervoxel: bones, fingertips
  std::size_t heap_size_ = 0;
  float inv_3r2_ = 0.0f;
  std::uint32_t stamp_ = 0;
  std::size_t points_ = 0;
  std::size_t voxels_ = 0, supervoxels_ = 0, rounds_ = 0, dropped_seeds_ = 0, unlabelled_ = 0;
  std::size_t object_supervoxels_ = 0, touch_merged_ = 0;
  bool converged_ = false;
};

}  // namespace gw
