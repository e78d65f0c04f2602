#pragma once
/// \file
/// EuclideanSegmenter: the connected component (points linked when closer than `tolerance`)
/// that contains the scene point nearest the seed. Breadth-first search over a RadiusSearch
/// grid. O(points × neighbours). Memory (from Init): an index grid plus 5 bytes per point.

#include <cstdint>

#include "core/arena.h"
#include "geometry/radius_search.h"
#include "perception/object_segmenter.h"

namespace gw {

struct SegmenterConfig {
  float tolerance = 0.006f;        ///< m; linking distance
  std::size_t min_points = 30;     ///< a smaller component is not an object
  float max_seed_distance = 0.15f; ///< m; the seed point must be this close to the seed
};

class EuclideanSegmenter final : public ObjectSegmenter {
 public:
  /// Sizes the work memory for scenes of up to max_points points.
  [[nodiscard]] Status Init(Arena& arena, std::size_t max_points);
  void set_config(const SegmenterConfig& cfg) { cfg_ = cfg; }
  [[nodiscard]] Status Segment(std::span<const Point> scene, const Eigen::Vector3f& seed,
                               Vector<Point>& object) override;

 private:
  SegmenterConfig cfg_;
  RadiusSearch index_;
  std::span<std::uint8_t> visited_;
  std::span<std::uint32_t> queue_;
};

[[nodiscard]] Status ValidateSegmenterConfig(const SegmenterConfig& cfg);

}  // namespace gw
