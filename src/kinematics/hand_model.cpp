#include "kinematics/hand_model.h"

#include <cstring>

namespace gw {

std::string_view Name::view() const {
  std::size_t n = 0;
  while (n < kMaxNameLen && s[n] != '\0') ++n;
  return {s, n};
}

bool Name::Assign(std::string_view v) {
  std::memset(s, 0, sizeof(s));
  if (v.size() >= kMaxNameLen) return false;
  std::memcpy(s, v.data(), v.size());
  return true;
}

const char* JointTypeName(JointType type) {
  switch (type) {
    case JointType::kFixed: return "fixed";
    case JointType::kRevolute: return "revolute";
    case JointType::kContinuous: return "continuous";
    case JointType::kPrismatic: return "prismatic";
  }
  return "unknown";
}

const char* ShapeTypeName(ShapeType type) {
  switch (type) {
    case ShapeType::kCapsule: return "capsule";
    case ShapeType::kSphere: return "sphere";
    case ShapeType::kBox: return "box";
  }
  return "unknown";
}

std::string_view HandModel::actuated_name(std::size_t i) const {
  if (i >= num_actuated_) return {};
  return joints_[static_cast<std::size_t>(actuated_[i])].name.view();
}

int HandModel::FindJoint(std::string_view joint_name) const {
  for (std::size_t j = 0; j < num_joints_; ++j) {
    if (joints_[j].name.view() == joint_name) return static_cast<int>(j);
  }
  return -1;
}

int HandModel::FindLink(std::string_view link_name) const {
  for (std::size_t l = 0; l < num_links_; ++l) {
    if (links_[l].name.view() == link_name) return static_cast<int>(l);
  }
  return -1;
}

int HandModel::FindActuated(std::string_view joint_name) const {
  const int j = FindJoint(joint_name);
  if (j < 0) return -1;
  return joints_[static_cast<std::size_t>(j)].actuated_index;
}

Status HandModel::SetKeyLinks(std::span<const std::string_view> fingertip_links,
                              std::string_view palm_link) {
  if (fingertip_links.size() > kMaxTips) {
    return ResourceExhausted("%zu fingertip links, at most %zu", fingertip_links.size(),
                             kMaxTips);
  }
  std::array<std::int16_t, kMaxTips> tips{};
  for (std::size_t i = 0; i < fingertip_links.size(); ++i) {
    const int l = FindLink(fingertip_links[i]);
    if (l < 0) {
      return InvalidArgument("unknown fingertip link '%.*s' in robot '%s'",
                             static_cast<int>(fingertip_links[i].size()),
                             fingertip_links[i].data(), name_.s);
    }
    tips[i] = static_cast<std::int16_t>(l);
  }
  const int palm = FindLink(palm_link);
  if (palm < 0) {
    return InvalidArgument("unknown palm link '%.*s' in robot '%s'",
                           static_cast<int>(palm_link.size()), palm_link.data(), name_.s);
  }
  // The palm and its ancestors are not finger links; a finger is what lies between them and a tip.
  auto parent_of = [&](int link) {
    const int j = links_[static_cast<std::size_t>(link)].parent_joint;
    return j < 0 ? -1 : static_cast<int>(joints_[static_cast<std::size_t>(j)].parent_link);
  };
  std::uint64_t palm_chain = 0;
  for (int l = palm; l >= 0; l = parent_of(l)) palm_chain |= std::uint64_t{1} << l;
  std::uint64_t fingers = 0;
  for (std::size_t i = 0; i < fingertip_links.size(); ++i) {
    for (int l = tips[i]; l >= 0 && ((palm_chain >> l) & 1u) == 0; l = parent_of(l)) {
      fingers |= std::uint64_t{1} << l;
    }
  }
  tips_ = tips;
  num_tips_ = fingertip_links.size();
  palm_ = palm;
  finger_links_ = fingers;
  return Status::Ok();
}

}  // namespace gw
