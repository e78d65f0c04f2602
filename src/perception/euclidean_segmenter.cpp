#include "perception/euclidean_segmenter.h"

#include <algorithm>
#include <cmath>

#include "perception/hand_link_filter.h"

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
  const float t2 = cfg_.touch_distance * cfg_.touch_distance;
  const std::size_t bones = std::min<std::size_t>(hints.hand_segments.size(), 64);
  const std::size_t tips = std::min<std::size_t>(hints.fingertips.size(), 64);
  if (t2 > 0.0f && (bones > 0 || tips > 0)) {
    // A cull before the exact test: seen from the camera a bone spans [x_lo, x_hi] x [y_lo, y_hi]
    // in x/z, y/z, so at depth pz its points lie in pz times that box. A point farther than
    // touch_distance + slack from the box cannot pass the exact test; the slack (1e-4 of the
    // coordinates' magnitude, plus 0.1 mm) is far above the test's float rounding.
    struct BoneBox {
      float x_lo, x_hi, y_lo, y_hi, scale;  // scale = 1 + max |x/z|, |y/z| of the ends
    };
    BoneBox box[64];
    for (std::size_t b = 0; b < bones; ++b) {
      const LinkSegment& sg = hints.hand_segments[b];
      const float ax = sg.a.x() / sg.a.z(), ay = sg.a.y() / sg.a.z();
      const float bx = sg.b.x() / sg.b.z(), by = sg.b.y() / sg.b.z();
      box[b] = BoneBox{std::min(ax, bx), std::max(ax, bx), std::min(ay, by), std::max(ay, by),
                       1.0f + std::max(std::max(std::fabs(ax), std::fabs(bx)), std::max(std::fabs(ay), std::fabs(by)))};
    }
    for (std::uint32_t i = 0; i < n; ++i) {
      const std::uint32_t c = label_[i];
      if (c >= clusters_) continue;  // hand point or untracked cluster
      Cluster& cl = clusters_info_[c];
      const Eigen::Vector3f& p = scene[i].p;
      // "Touch" is judged as seen from the camera: the link, scaled onto the plane z = p.z
      // through the camera centre, passes within touch_distance of p, and lies in front of (or
      // at) p. A finger pressing on the object touches it in 3-D and in this view; a finger
      // hovering over it still covers the gap it cuts into the visible surface.
      const float pz = p.z();
      for (std::size_t b = 0; b < bones; ++b) {
        if ((cl.touch[0] >> b) & 1u) continue;
        const LinkSegment& sg = hints.hand_segments[b];
        if (!(sg.a.z() > 0.0f) || !(sg.b.z() > 0.0f) || std::min(sg.a.z(), sg.b.z()) > pz + cfg_.touch_distance) continue;
        if (pz > 0.0f) {
          const BoneBox& bb = box[b];
          const float reach = cfg_.touch_distance + 1e-4f + 1e-4f * (std::fabs(p.x()) + std::fabs(p.y()) + pz * bb.scale);
          if (p.x() < bb.x_lo * pz - reach || p.x() > bb.x_hi * pz + reach || p.y() < bb.y_lo * pz - reach ||
              p.y() > bb.y_hi * pz + reach) {
            continue;
          }
        }
        if (SegmentDistanceSquared(p, sg.a * (pz / sg.a.z()), sg.b * (pz / sg.b.z())) <= t2) {
          cl.touch[0] |= std::uint64_t{1} << b;
        }
      }
      for (std::size_t t = 0; t < tips; ++t) {
        if ((cl.touch[1] >> t) & 1u) continue;
        const Eigen::Vector3f& tip = hints.fingertips[t];
        if (!(tip.z() > 0.0f) || tip.z() > pz + cfg_.touch_distance) continue;
        if ((tip * (pz / tip.z()) - p).squaredNorm() <= t2) cl.touch[1] |= std::uint64_t{1} << t;
      }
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
