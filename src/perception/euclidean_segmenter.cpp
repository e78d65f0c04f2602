#include "perception/euclidean_segmenter.h"

#include <algorithm>
#include <cmath>

#include "perception/link_touch.h"

namespace gw {
namespace {
constexpr std::uint32_t kUnlabelled = 0xFFFFFFFFu;
constexpr std::uint32_t kUntracked = 0xFFFFFFFEu;  // a cluster beyond kMaxClusters
}  // namespace

Status ValidateSegmenterConfig(const SegmenterConfig& c) {
  if (!(c.tolerance > 0.0f) || c.tolerance > 0.1f) return InvalidArgument("segmenter: tolerance must be in (0, 0.1] m");
  if (c.min_points < 1) return InvalidArgument("segmenter: min_points must be >= 1");
  if (!(c.touch_distance >= 0.0f) || c.touch_distance > 0.2f) return InvalidArgument("segmenter: touch_distance must be in [0, 0.2] m");
  if (!(c.max_seed_distance > 0.0f)) return InvalidArgument("segmenter: max_seed_distance must be > 0");
  return Status::Ok();
}

Status EuclideanSegmenter::Init(Arena& arena, std::size_t max_points) {
  GW_RETURN_IF_ERROR(index_.Init(arena, max_points));
  GW_RETURN_IF_ERROR(arena.Allocate(max_points, label_));
  GW_RETURN_IF_ERROR(arena.Allocate(max_points, queue_));
  GW_RETURN_IF_ERROR(arena.Allocate(kMaxClusters, clusters_info_));
  return Status::Ok();
}

Status EuclideanSegmenter::Segment(std::span<const Point> scene, const SegmentationHints& hints,
                                   Vector<Point>& object) {
  object.clear();
  clusters_ = dropped_clusters_ = merged_ = 0;
  if (scene.empty()) return Unavailable("segmenter: no points left after table removal");
  if (scene.size() > label_.size()) {
    return ResourceExhausted("segmenter: %zu points, capacity %zu", scene.size(), label_.size());
  }
  GW_RETURN_IF_ERROR(ValidateSegmenterConfig(cfg_));
  // Only object candidates are ever linked: the hand's points need not be in the index.
  GW_RETURN_IF_ERROR(index_.Build(scene, cfg_.tolerance, kPointValid));
  const std::size_t n = scene.size();

  // 1. Euclidean clusters of the object candidates (hand points excluded).
  std::fill(label_.begin(), label_.begin() + static_cast<std::ptrdiff_t>(n), kUnlabelled);
  for (std::uint32_t s = 0; s < n; ++s) {
    if (label_[s] != kUnlabelled || scene[s].valid != kPointValid) continue;
    const bool tracked = clusters_ < kMaxClusters;
    const std::uint32_t id = tracked ? static_cast<std::uint32_t>(clusters_) : kUntracked;
    std::size_t head = 0, tail = 0;
    queue_[tail++] = s;
    label_[s] = id;
    while (head < tail) {
      const std::uint32_t i = queue_[head++];
      index_.ForEachNeighbor(scene[i].p, cfg_.tolerance, [&](std::uint32_t j, float) {
        if (label_[j] == kUnlabelled && scene[j].valid == kPointValid) {
          label_[j] = id;
          queue_[tail++] = j;
        }
      });
    }
    if (tracked) {
      clusters_info_[clusters_++] = Cluster{static_cast<std::uint32_t>(tail), {0, 0}, 0};
    } else {
      ++dropped_clusters_;
    }
  }

  // 2. Seed: the object candidate nearest the workspace centroid.
  std::uint32_t start = 0;
  float best = INFINITY;
  for (std::uint32_t i = 0; i < n; ++i) {
    if (scene[i].valid != kPointValid) continue;
    const float d = (scene[i].p - hints.seed).squaredNorm();
    if (d < best) {
      best = d;
      start = i;
    }
  }
  if (!(std::sqrt(best) <= cfg_.max_seed_distance)) {
    return Unavailable("segmenter: nearest object point is %.3f m from the hand centroid", std::sqrt(best));
  }
  if (label_[start] == kUntracked) return ResourceExhausted("segmenter: more than %zu clusters", kMaxClusters);

  // 3. Touch sets: which bones / fingertips each cluster comes within touch_distance of.
  LinkTouch touch;
  touch.Prepare(hints, cfg_.touch_distance);
  if (touch.active()) {
    for (std::uint32_t i = 0; i < n; ++i) {
      const std::uint32_t c = label_[i];
      if (c >= clusters_) continue;  // hand point or untracked cluster
      touch.Touch(scene[i].p, clusters_info_[c].touch);
    }
  }

  // 4. Merge: absorb clusters sharing a touched link with the object, until nothing changes.
  Cluster& seed = clusters_info_[label_[start]];
  seed.in_object = 1;
  std::uint64_t mask[2] = {seed.touch[0], seed.touch[1]};
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t c = 0; c < clusters_; ++c) {
      Cluster& cl = clusters_info_[c];
      if (cl.in_object || cl.size < cfg_.min_cluster) continue;
      if ((cl.touch[0] & mask[0]) == 0 && (cl.touch[1] & mask[1]) == 0) continue;
      cl.in_object = 1;
      mask[0] |= cl.touch[0];
      mask[1] |= cl.touch[1];
      ++merged_;
      changed = true;
    }
  }

  // 5. Emit in scene order (deterministic, cache friendly).
  std::size_t members = 0;
  for (std::uint32_t i = 0; i < n; ++i) {
    const std::uint32_t c = label_[i];
    if (c < clusters_ && clusters_info_[c].in_object) {
      ++members;
      object.push_back(scene[i]);
    }
  }
  if (members < cfg_.min_points) {
    object.clear();
    return Unavailable("segmenter: object at the hand has %zu points (< %zu)", members, cfg_.min_points);
  }
  if (object.dropped() > 0) {
    return ResourceExhausted("segmenter: object has %zu points, capacity %zu", members, object.capacity());
  }
  return Status::Ok();
}

}  // namespace gw
