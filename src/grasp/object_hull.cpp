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

Status HandHull::Init(Arena& arena) { return hull_.Init(arena, kMaxTips + 1); }

Status HandHull::Update(const HandPose& pose) {
  volume_ = 0.0;
  degenerate_ = true;
  std::size_t n = 0;
  points_[n++] = pose.palm;
  for (const Eigen::Vector3f& tip : pose.fingertips) points_[n++] = tip;
  Eigen::Vector3f sum = Eigen::Vector3f::Zero();
  for (std::size_t i = 0; i < n; ++i) sum += points_[i];
  centroid_ = sum / static_cast<float>(n);
  Status s = hull_.Compute(std::span<const Eigen::Vector3f>(points_, n));
  GW_RETURN_IF_ERROR(Degenerate(s, &degenerate_));
  volume_ = degenerate_ ? 0.0 : hull_.volume();
  return Status::Ok();
}

Status Intersection::Init(Arena& arena, std::size_t max_object_points) {
  return clip_.Init(arena, kMaxTips + 1, max_object_points);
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
