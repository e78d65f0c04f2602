#include "perception/euclidean_segmenter.h"

#include <algorithm>
#include <cmath>

namespace gw {

Status ValidateSegmenterConfig(const SegmenterConfig& c) {
  if (!(c.tolerance > 0.0f) || c.tolerance > 0.1f) return InvalidArgument("segmenter: tolerance must be in (0, 0.1] m");
  if (c.min_points < 1) return InvalidArgument("segmenter: min_points must be >= 1");
  if (!(c.max_seed_distance > 0.0f)) return InvalidArgument("segmenter: max_seed_distance must be > 0");
  return Status::Ok();
}

Status EuclideanSegmenter::Init(Arena& arena, std::size_t max_points) {
  GW_RETURN_IF_ERROR(index_.Init(arena, max_points));
  auto v = arena.Allocate<std::uint8_t>(max_points);
  GW_RETURN_IF_ERROR(v.status());
  auto q = arena.Allocate<std::uint32_t>(max_points);
  GW_RETURN_IF_ERROR(q.status());
  visited_ = *v;
  queue_ = *q;
  return Status::Ok();
}

Status EuclideanSegmenter::Segment(std::span<const Point> scene, const Eigen::Vector3f& seed,
                                   Vector<Point>& object) {
  object.clear();
  if (scene.empty()) return Unavailable("segmenter: no points left after table removal");
  if (scene.size() > visited_.size()) {
    return ResourceExhausted("segmenter: %zu points, capacity %zu", scene.size(), visited_.size());
  }
  GW_RETURN_IF_ERROR(ValidateSegmenterConfig(cfg_));
  GW_RETURN_IF_ERROR(index_.Build(scene, cfg_.tolerance));

  // Seed: the scene point nearest the workspace centroid.
  std::uint32_t start = 0;
  float best = INFINITY;
  for (std::uint32_t i = 0; i < scene.size(); ++i) {
    const float d = (scene[i].p - seed).squaredNorm();
    if (d < best) {
      best = d;
      start = i;
    }
  }
  if (std::sqrt(best) > cfg_.max_seed_distance) {
    return Unavailable("segmenter: nearest point is %.3f m from the hand centroid", std::sqrt(best));
  }
  std::fill(visited_.begin(), visited_.begin() + static_cast<std::ptrdiff_t>(scene.size()), 0);
  std::size_t head = 0, tail = 0;
  queue_[tail++] = start;
  visited_[start] = 1;
  while (head < tail) {
    const std::uint32_t i = queue_[head++];
    index_.ForEachNeighbor(scene[i].p, cfg_.tolerance, [&](std::uint32_t j, float) {
      if (visited_[j] == 0) {
        visited_[j] = 1;
        queue_[tail++] = j;
      }
    });
  }
  if (tail < cfg_.min_points) {
    return Unavailable("segmenter: cluster at the hand has %zu points (< %zu)", tail, cfg_.min_points);
  }
  // Emit in scene order so the object cloud is deterministic and cache friendly.
  for (std::uint32_t i = 0; i < scene.size(); ++i) {
    if (visited_[i] != 0) object.push_back(scene[i]);
  }
  if (object.dropped() > 0) {
    return ResourceExhausted("segmenter: object has %zu points, capacity %zu", tail, object.capacity());
  }
  return Status::Ok();
}

}  // namespace gw
