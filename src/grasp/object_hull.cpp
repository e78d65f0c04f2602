#include "grasp/object_hull.h"

namespace gw {
namespace {
// Quickhull reports degenerate input (flat, collinear, < 4 points) as kFailedPrecondition with
// volume 0; for the monitor that is a valid measurement (zero volume), not a failure.
Status Degenerate(const Status& s, bool* degenerate) {
  *degenerate = !s.ok();
  if (s.code() == StatusCode::kFailedPrecondition) return Status::Ok();
  return s;
}
}  // namespace

Status ObjectHull::Init(Arena& arena, std::size_t max_points) {
  GW_RETURN_IF_ERROR(hull_.Init(arena, max_points));
  return arena.Allocate(max_points, positions_);
}

Status ObjectHull::Update(std::span<const Point> object) {
  volume_ = 0.0;
  degenerate_ = true;
  if (object.size() > positions_.size()) {
    return ResourceExhausted("object hull: %zu points, capacity %zu", object.size(), positions_.size());
  }
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < object.size(); ++i) {
    positions_[i] = object[i].p;
    sum += object[i].p.cast<double>();
  }
  centroid_ = object.empty() ? Eigen::Vector3f::Zero()
                             : Eigen::Vector3f((sum / static_cast<double>(object.size())).cast<float>());
  Status s = hull_.Compute(positions_.first(object.size()));
  GW_RETURN_IF_ERROR(Degenerate(s, &degenerate_));
  volume_ = degenerate_ ? 0.0 : hull_.volume();
  return Status::Ok();
}

Status HandHull::Init(Arena& arena) {
  GW_RETURN_IF_ERROR(hull_.Init(arena, kMaxPoints));
  num_points_ = 0;
  return arena.Allocate(kMaxPoints, points_);
}

Status HandHull::Update(const HandPose& pose) {
  volume_ = 0.0;
  degenerate_ = true;
  num_points_ = 0;
  if (points_.size() < kMaxPoints) return FailedPrecondition("hand hull: Update before Init");
  std::size_t n = 0;
  // Capacity: 1 + tips (<= kMaxTips) + 2 per segment (<= kMaxJoints) + at most
  // 2 * (kRingPoints + 1) per shape (<= kMaxShapes): never more than kMaxPoints.
  points_[n++] = pose.palm;
  Eigen::Vector3f sum = pose.palm;
  for (const Eigen::Vector3f& tip : pose.fingertips) {
    points_[n++] = tip;
    sum += tip;
  }
  centroid_ = sum / static_cast<float>(1 + pose.fingertips.size());
  for (const LinkSegment& seg : pose.segments) {
    if (!seg.finger) continue;
    points_[n++] = seg.a;
    points_[n++] = seg.b;
  }
  // Ring directions (cos, sin) of k * 2 pi / kRingPoints, in the shape frame's x-y plane.
  static constexpr float kCos[kRingPoints] = {1.0f, 0.5f, -0.5f, -1.0f, -0.5f, 0.5f};
  static constexpr float kSin[kRingPoints] = {0.0f, 0.8660254f, 0.8660254f, 0.0f, -0.8660254f, -0.8660254f};
  for (const PosedShape& shape : pose.shapes) {
    if (!shape.finger) continue;
    const Eigen::Matrix3f r = shape.camera_T_shape.linear();
    if (shape.type == ShapeType::kBox) {
      for (int c = 0; c < 8; ++c) {
        const Eigen::Vector3f corner((c & 1) ? 1.0f : -1.0f, (c & 2) ? 1.0f : -1.0f, (c & 4) ? 1.0f : -1.0f);
        points_[n++] = shape.camera_T_shape * Eigen::Vector3f(corner.cwiseProduct(shape.half_extents));
      }
      continue;
    }
    // A capsule's axis is the shape frame's z from a to b: a ring at each end. A sphere has
    // a == b: one ring. The poles below cap both.
    const Eigen::Vector3f x = r.col(0) * shape.radius, y = r.col(1) * shape.radius;
    const Eigen::Vector3f z = r.col(2) * shape.radius;
    const int rings = shape.type == ShapeType::kSphere ? 1 : 2;
    for (int e = 0; e < rings; ++e) {
      const Eigen::Vector3f& centre = e == 0 ? shape.a : shape.b;
      for (std::size_t k = 0; k < kRingPoints; ++k) points_[n++] = centre + kCos[k] * x + kSin[k] * y;
    }
    points_[n++] = shape.a - z;
    points_[n++] = shape.b + z;
  }
  num_points_ = n;
  Status s = hull_.Compute(std::span<const Eigen::Vector3f>(points_.data(), n));
  GW_RETURN_IF_ERROR(Degenerate(s, &degenerate_));
  volume_ = degenerate_ ? 0.0 : hull_.volume();
  return Status::Ok();
}

Status Intersection::Init(Arena& arena, std::size_t max_object_points) {
  return clip_.Init(arena, HandHull::kMaxPoints, max_object_points);
}

Status Intersection::Update(const HandHull& hand, const ObjectHull& object) {
  volume_ = 0.0;
  if (hand.degenerate() || object.degenerate()) return Status::Ok();
  Result<double> v = clip_.Volume(hand.hull(), object.hull());
  GW_RETURN_IF_ERROR(v.status());
  volume_ = *v;
  return Status::Ok();
}

}  // namespace gw
