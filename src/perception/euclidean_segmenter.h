#pragma once
/// \file
/// EuclideanSegmenter: Euclidean clusters (points linked when closer than `tolerance`), then the
/// paper's "merge connected clusters": the seed cluster (the one holding the object point
/// nearest the workspace centroid) absorbs every other cluster of at least `min_cluster` points
/// that touches a hand link it touches, transitively. A cluster touches a bone or fingertip when,
/// seen from the camera, the link passes within `touch_distance` of one of its points and lies in
/// front of it (perception/link_touch.h). Fingers split an object's visible surface into strips (pressing on it or just
/// occluding it); the finger across two strips joins them. Points marked kPointHand take no part.
///
/// Complexity: O(points × neighbours) for the clusters plus O(points × hand links) for the
/// touch sets (most point-link pairs culled by the link's box seen from the camera). Memory (from
/// Init): an index grid (RadiusSearch), 8 bytes per point, 24 bytes per cluster (kMaxClusters;
/// further clusters are counted in `dropped_clusters()` and never merged); 1.3 KiB of stack.

#include <cstdint>

#include "core/arena.h"
#include "geometry/radius_search.h"
#include "perception/object_segmenter.h"

namespace gw {

struct SegmenterConfig {
  float tolerance = 0.006f;        ///< m; linking distance
  std::size_t min_points = 30;     ///< a smaller object is no object
  std::size_t min_cluster = 10;    ///< smaller clusters are never merged in (noise)
  float touch_distance = 0.03f;    ///< m (at the point's depth) from a bone or tip seen from the camera
  float max_seed_distance = 0.15f; ///< m; the seed point must be this close to the seed
};

class EuclideanSegmenter final : public ObjectSegmenter {
 public:
  static constexpr std::size_t kMaxClusters = 4096;

  /// Sizes the work memory for scenes of up to max_points points.
  [[nodiscard]] Status Init(Arena& arena, std::size_t max_points);
  void set_config(const SegmenterConfig& cfg) { cfg_ = cfg; }
  [[nodiscard]] Status Segment(std::span<const Point> scene, const SegmentationHints& hints,
                               Vector<Point>& object) override;
  /// Clusters found in the last Segment, and how many beyond kMaxClusters were not tracked.
  [[nodiscard]] std::size_t clusters() const { return clusters_; }
  [[nodiscard]] std::size_t dropped_clusters() const { return dropped_clusters_; }
  /// Clusters merged into the seed cluster in the last Segment.
  [[nodiscard]] std::size_t merged_clusters() const { return merged_; }

 private:
  struct Cluster {
    std::uint32_t size;
    std::uint64_t touch[2];  // bit b < 64: bone b; 64 + t: fingertip t
    std::uint8_t in_object;
  };
  SegmenterConfig cfg_;
  RadiusSearch index_;
  std::span<std::uint32_t> label_;
  std::span<std::uint32_t> queue_;
  std::span<Cluster> clusters_info_;
  std::size_t clusters_ = 0;
  std::size_t dropped_clusters_ = 0;
  std::size_t merged_ = 0;
};

[[nodiscard]] Status ValidateSegmenterConfig(const SegmenterConfig& cfg);

}  // namespace gw
