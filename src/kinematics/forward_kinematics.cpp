#include "kinematics/forward_kinematics.h"

#include <algorithm>
#include <cmath>

namespace gw {

Status ForwardKinematics(const HandModel& model, std::span<const float> q,
                         const Eigen::Isometry3f& camera_T_base, HandPose& out, int* clamped) {
  if (model.empty()) return FailedPrecondition("ForwardKinematics on an empty HandModel");
  if (q.size() != model.num_actuated()) {
    return InvalidArgument("robot '%.40s': %zu joint values, expected %zu",
                           model.name().data(), q.size(), model.num_actuated());
  }
  for (std::size_t i = 0; i < q.size(); ++i) {
    if (!std::isfinite(q[i])) {
      return InvalidArgument("joint value %zu ('%.40s') is not finite", i,
                             model.actuated_name(i).data());
    }
  }
  if (!camera_T_base.matrix().allFinite()) {
    return InvalidArgument("camera_T_base is not finite");
  }

  const std::span<const Joint> joints = model.joints();
  const std::size_t num_links = model.links().size();
  out.link_poses.resize(num_links);
  out.segments.clear();
  out.fingertips.clear();
  out.link_poses[static_cast<std::size_t>(model.root_link())] = camera_T_base;

  int n_clamped = 0;
  // Joints are stored parents-first, so each parent pose is final when its children are reached.
  for (const Joint& j : joints) {
    float value = 0.0f;
    if (j.actuated_index >= 0) {
      const float raw = q[static_cast<std::size_t>(j.actuated_index)];
      value = std::clamp(raw, j.lower, j.upper);
      if (value != raw) ++n_clamped;
    } else if (j.mimic_of >= 0) {
      const Joint& master = joints[static_cast<std::size_t>(j.mimic_of)];
      const float raw = q[static_cast<std::size_t>(master.actuated_index)];
      value = j.mimic_multiplier * std::clamp(raw, master.lower, master.upper) + j.mimic_offset;
    }

    Eigen::Isometry3f parent_T_child = j.origin;
    switch (j.type) {
      case JointType::kFixed:
        break;
      case JointType::kRevolute:
      case JointType::kContinuous:
        parent_T_child.rotate(Eigen::AngleAxisf(value, j.axis));
        break;
      case JointType::kPrismatic:
        parent_T_child.translate(j.axis * value);
        break;
    }
    const Eigen::Isometry3f& camera_T_parent =
        out.link_poses[static_cast<std::size_t>(j.parent_link)];
    Eigen::Isometry3f& camera_T_child = out.link_poses[static_cast<std::size_t>(j.child_link)];
    camera_T_child = camera_T_parent * parent_T_child;

    const Eigen::Vector3f a = camera_T_parent.translation();
    const Eigen::Vector3f b = camera_T_child.translation();
    if ((b - a).squaredNorm() > kMinSegmentLength * kMinSegmentLength) {
      // capacity kMaxJoints >= joints: never full
      out.segments.push_back(LinkSegment{a, b, model.finger_link(static_cast<std::size_t>(j.child_link))});
    }
  }

  for (std::size_t i = 0; i < model.num_tips(); ++i) {
    out.fingertips.push_back(
        out.link_poses[static_cast<std::size_t>(model.tip_link(i))].translation());
  }
  out.palm = out.link_poses[static_cast<std::size_t>(model.palm_link())].translation();

  out.shapes.clear();
  for (const LinkShape& shape : model.shapes()) {  // at most kMaxShapes: never full
    PosedShape* p = out.shapes.emplace_back();
    p->type = shape.type;
    p->camera_T_shape = out.link_poses[static_cast<std::size_t>(shape.link)] * shape.origin;
    const Eigen::Vector3f centre = p->camera_T_shape.translation();
    p->a = centre;
    p->b = centre;
    p->radius = 0.0f;
    p->half_extents = Eigen::Vector3f::Zero();
    p->link = shape.link;
    p->finger = model.finger_link(static_cast<std::size_t>(shape.link));
    switch (shape.type) {
      case ShapeType::kCapsule: {
        const Eigen::Vector3f half_axis = p->camera_T_shape.linear().col(2) * shape.size.y();
        p->a = centre - half_axis;
        p->b = centre + half_axis;
        p->radius = shape.size.x();
        break;
      }
      case ShapeType::kSphere:
        p->radius = shape.size.x();
        break;
      case ShapeType::kBox:
        p->half_extents = shape.size;
        break;
    }
  }
  if (clamped != nullptr) *clamped = n_clamped;
  return Status::Ok();
}


namespace {
// Characters of a name shown in a message (at most 40).
int Shown(std::string_view name) { return static_cast<int>(std::min<std::size_t>(name.size(), 40)); }
}  // namespace

Status CheckJointLimits(const HandModel& model, std::span<const float> q) {
  if (q.size() != model.num_actuated()) {
    return InvalidArgument("robot '%.40s': %zu joint values, expected %zu", model.name().data(), q.size(),
                           model.num_actuated());
  }
  for (std::size_t i = 0; i < q.size(); ++i) {
    const Joint& j = model.joints()[static_cast<std::size_t>(model.actuated_joint(i))];
    const std::string_view name = model.actuated_name(i);
    if (!std::isfinite(q[i])) {
      return InvalidArgument("joint %zu (%.*s) is not finite", i, Shown(name), name.data());
    }
    if (j.type == JointType::kContinuous) continue;
    const float margin = j.type == JointType::kPrismatic ? kJointLimitMarginM : kJointLimitMarginRad;
    if (q[i] < j.lower - margin || q[i] > j.upper + margin) {
      return InvalidArgument("joint %zu (%.*s) = %g, beyond its limits [%g, %g] by more than %g", i, Shown(name), name.data(),
                             static_cast<double>(q[i]), static_cast<double>(j.lower), static_cast<double>(j.upper),
                             static_cast<double>(margin));
    }
  }
  return Status::Ok();
}

}  // namespace gw
