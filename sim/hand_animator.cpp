#include "sim/hand_animator.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

namespace gw::sim {

#ifndef GW_SIM_SOURCE_DIR
#define GW_SIM_SOURCE_DIR "."
#endif

const char* HandKindName(HandKind kind) {
  switch (kind) {
    case HandKind::kAllegro: return "allegro";
    case HandKind::kShadow: return "shadow";
    case HandKind::kThreeFinger: return "three_finger";
  }
  return "?";
}

Result<HandKind> ParseHandKind(std::string_view name) {
  for (HandKind k : {HandKind::kAllegro, HandKind::kShadow, HandKind::kThreeFinger}) {
    if (name == HandKindName(k)) return k;
  }
  return InvalidArgument("unknown hand '%.*s' (allegro, shadow, three_finger)",
                         static_cast<int>(name.size()), name.data());
}

HandSetup DefaultHandSetup(HandKind kind) {
  HandSetup s;
  const std::string dir = std::string(GW_SIM_SOURCE_DIR) + "/board/hands/";
  // The hand's body (link, fingertip and palm solids) comes from the URDF's <collision> elements.
  if (kind == HandKind::kAllegro) {
    s.urdf_path = dir + "allegro_hand_v4_right.urdf";
    s.tip_links = {"link_15.0_tip", "link_3.0_tip", "link_7.0_tip", "link_11.0_tip"};
    s.palm_link = "palm";
    s.thumb = 0;
    // Fingers (joint_0..11: index 0-3, middle 4-7, ring 8-11) curl towards the palm side
    // (+x of the palm frame) and come down to ~9 cm in front of the palm; the thumb (12-15) is
    // rotated into opposition (12 at its upper limit) and rises along +z under them: a pinch
    // whose closing axis is the palm's z.
    for (int f = 0; f < 3; ++f) {
      const std::string b = "joint_";
      s.open.push_back({b + std::to_string(4 * f + 1) + ".0", 0.1f});
      s.open.push_back({b + std::to_string(4 * f + 2) + ".0", 0.1f});
      s.open.push_back({b + std::to_string(4 * f + 3) + ".0", 0.1f});
      s.closed.push_back({b + std::to_string(4 * f + 1) + ".0", 1.0f});
      s.closed.push_back({b + std::to_string(4 * f + 2) + ".0", 1.2f});
      s.closed.push_back({b + std::to_string(4 * f + 3) + ".0", 1.0f});
    }
    // Thumb: 14 flexes while 15 extends, so the tip travels nearly straight (~5 cm) along the
    // palm's z towards the finger pads instead of curling towards the palm.
    s.open.push_back({"joint_12.0", 1.396f});
    s.open.push_back({"joint_13.0", 0.3f});
    s.open.push_back({"joint_14.0", -0.189f});
    s.open.push_back({"joint_15.0", 1.6f});
    s.closed.push_back({"joint_12.0", 1.396f});
    s.closed.push_back({"joint_13.0", 0.3f});
    s.closed.push_back({"joint_14.0", 0.9f});
    s.closed.push_back({"joint_15.0", 0.4f});
  } else if (kind == HandKind::kThreeFinger) {
    s.urdf_path = dir + "robotiq_3f_gripper.urdf";
    s.tip_links = {"finger_middle_tip", "finger_1_tip", "finger_2_tip"};
    s.palm_link = "palm_surface";
    s.thumb = 0;
    // A pinch: every finger turns about its joint_1 only (joint_2 straight, joint_3 at 0, i.e.
    // the distal phalanx 25 deg inwards as built), from 0.2 rad (fingertips ~16 cm apart) to
    // 0.9 rad, where finger_middle's tip meets the midpoint of finger_1's and finger_2's: the
    // aperture closes monotonically through every object's width (the insole's 5 mm included).
    // finger_1 and finger_2 are turned 8 deg towards each other by their scissor joints (within
    // the +10 deg limit), so their tips (~4 cm apart) both reach the 7 cm glass, not its sides.
    for (const char* f : {"finger_1", "finger_2", "finger_middle"}) {
      const std::string b = f;
      s.open.push_back({b + "_joint_1", 0.2f});
      s.closed.push_back({b + "_joint_1", 0.9f});
    }
    for (const char* f : {"palm_finger_1_joint", "palm_finger_2_joint"}) {
      s.open.push_back({f, 0.14f});
      s.closed.push_back({f, 0.14f});
    }
  } else {
    s.urdf_path = dir + "shadow_hand_e_right.urdf";
    s.tip_links = {"th_tip", "ff_tip", "mf_tip", "rf_tip", "lf_tip"};
    s.palm_link = "palm";
    s.thumb = 0;
    // Fingers curl towards -y of the palm; the thumb is held across the palm (THJ4 near its
    // limit) and flexes slightly while FF/MF/RF/LF close down onto it.
    for (const char* f : {"FF", "MF", "RF", "LF"}) {
      const std::string b = std::string("rh_") + f;
      s.open.push_back({b + "J3", 0.1f});
      s.open.push_back({b + "J2", 0.1f});
      s.open.push_back({b + "J1", 0.1f});
      s.closed.push_back({b + "J3", 1.1f});
      s.closed.push_back({b + "J2", 1.1f});
      s.closed.push_back({b + "J1", 0.9f});
    }
    s.open.push_back({"rh_THJ5", 0.5f});
    s.open.push_back({"rh_THJ4", 1.2f});
    s.closed.push_back({"rh_THJ5", 0.5f});
    s.closed.push_back({"rh_THJ4", 1.2f});
    s.closed.push_back({"rh_THJ2", 0.6f});
    s.closed.push_back({"rh_THJ1", 0.6f});
  }
  return s;
}

Result<std::string> ReadTextFile(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return Unavailable("cannot open '%s'", path.c_str());
  std::ostringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

float ClosureAt(const ClosingProfile& p, float frame) {
  if (!(p.closing_frames > 0.0f)) return frame >= p.onset_frame ? 1.0f : 0.0f;
  const float tau = (frame - p.onset_frame) / p.closing_frames;
  if (tau <= 0.0f) return 0.0f;
  if (tau >= 1.0f) return 1.0f;
  const float a = std::clamp(p.ease_fraction, 0.0f, 0.99f);
  // Constant acceleration up to tau = a, then constant speed; normalised so s(1) = 1.
  const float norm = 1.0f - 0.5f * a;
  if (tau < a) return 0.5f * tau * tau / a / norm;
  return (tau - 0.5f * a) / norm;
}

Status HandAnimator::Init(const HandSetup& setup) {
  Result<std::string> xml = ReadTextFile(setup.urdf_path);
  if (!xml.ok()) return xml.status();
  return Init(setup, *xml);
}

Status HandAnimator::Init(const HandSetup& setup, std::string_view urdf_xml) {
  if (setup.tip_links.empty() || setup.thumb >= setup.tip_links.size()) {
    return InvalidArgument("hand setup: %zu tips, thumb %zu", setup.tip_links.size(), setup.thumb);
  }
  GW_RETURN_IF_ERROR(HandModel::Parse(urdf_xml, model_));
  std::vector<std::string_view> tips(setup.tip_links.begin(), setup.tip_links.end());
  GW_RETURN_IF_ERROR(model_.SetKeyLinks(tips, setup.palm_link));
  // Body: rendered from the model's shapes, which the scene can draw as capsules and spheres
  // only; the tips' spheres are the contact probes.
  for (const LinkShape& shape : model_.shapes()) {
    if (shape.type == ShapeType::kBox) {
      return InvalidArgument("hand '%s': link '%s' has a <collision> box; the simulator renders "
                             "cylinders and spheres only", model_.name().data(),
                             model_.links()[static_cast<std::size_t>(shape.link)].name.s);
    }
  }
  float tip_radius = 0.0f;
  for (std::size_t t = 0; t < model_.num_tips(); ++t) {
    float r = 0.0f;
    for (const LinkShape& shape : model_.shapes()) {
      if (shape.link == model_.tip_link(t) && shape.type == ShapeType::kSphere &&
          shape.origin.translation().norm() < 1e-6f) {
        r = shape.size.x();
      }
    }
    if (r <= 0.0f || (t > 0 && std::fabs(r - tip_radius) > 1e-6f)) {
      return InvalidArgument("hand '%s': tip link '%s' needs a <collision> sphere at its origin "
                             "(the same radius on every tip)", model_.name().data(),
                             setup.tip_links[t].c_str());
    }
    tip_radius = r;
  }
  tip_radius_ = tip_radius;
  setup_ = setup;
  const std::size_t n = model_.num_actuated();
  q_open_.assign(n, 0.0f);
  q_closed_.assign(n, 0.0f);
  auto fill = [&](const std::vector<JointValue>& values, std::vector<float>& q) -> Status {
    for (const JointValue& jv : values) {
      const int i = model_.FindActuated(jv.name);
      if (i < 0) return InvalidArgument("hand setup: unknown joint '%s'", jv.name.c_str());
      q[static_cast<std::size_t>(i)] = jv.value;
    }
    for (std::size_t i = 0; i < n; ++i) {
      const Joint& j = model_.joints()[static_cast<std::size_t>(model_.actuated_joint(i))];
      q[i] = std::clamp(q[i], j.lower, j.upper);
    }
    return Status::Ok();
  };
  GW_RETURN_IF_ERROR(fill(setup.open, q_open_));
  GW_RETURN_IF_ERROR(fill(setup.closed, q_closed_));

  // Which fingertip does each joint move (alone)? Perturb it at both ends of the motion.
  joint_tip_.assign(n, -1);
  HandPose base, moved;
  for (std::size_t i = 0; i < n; ++i) {
    std::vector<bool> moves(model_.num_tips(), false);
    for (const std::vector<float>* ref : {&q_open_, &q_closed_}) {
      std::vector<float> q = *ref;
      GW_RETURN_IF_ERROR(ForwardKinematics(model_, q, Eigen::Isometry3f::Identity(), base));
      const Joint& j = model_.joints()[static_cast<std::size_t>(model_.actuated_joint(i))];
      q[i] = q[i] + 0.05f <= j.upper ? q[i] + 0.05f : q[i] - 0.05f;
      GW_RETURN_IF_ERROR(ForwardKinematics(model_, q, Eigen::Isometry3f::Identity(), moved));
      for (std::size_t t = 0; t < model_.num_tips(); ++t) {
        if ((moved.fingertips[t] - base.fingertips[t]).norm() > 1e-5f) moves[t] = true;
      }
    }
    int count = 0, which = -1;
    for (std::size_t t = 0; t < moves.size(); ++t) {
      if (moves[t]) {
        ++count;
        which = static_cast<int>(t);
      }
    }
    joint_tip_[i] = count == 1 ? which : -1;
  }
  return Status::Ok();
}

Status HandAnimator::Joints(std::span<const float> s_tip, float s_shared, std::span<float> q) const {
  if (q.size() != num_joints() || s_tip.size() != num_tips()) {
    return InvalidArgument("Joints: q %zu (want %zu), s_tip %zu (want %zu)", q.size(), num_joints(),
                           s_tip.size(), num_tips());
  }
  for (std::size_t i = 0; i < q.size(); ++i) {
    const float s = joint_tip_[i] >= 0 ? s_tip[static_cast<std::size_t>(joint_tip_[i])] : s_shared;
    q[i] = (1.0f - s) * q_open_[i] + s * q_closed_[i];  // exact at both ends
  }
  return Status::Ok();
}

Status HandAnimator::Joints(float s, std::span<float> q) const {
  std::vector<float> s_tip(num_tips(), s);
  return Joints(s_tip, s, q);
}

Status HandAnimator::Pose(std::span<const float> q, const Eigen::Isometry3f& camera_T_base,
                          HandPose& out) const {
  return ForwardKinematics(model_, q, camera_T_base, out);
}

void HandAnimator::Capsules(const HandPose& pose, std::vector<Capsule>& out) const {
  out.clear();
  for (const PosedShape& shape : pose.shapes) {
    if (shape.type == ShapeType::kBox) continue;  // rejected at Init
    Capsule c;
    c.a = shape.a;  // a sphere has a == b
    c.b = shape.b;
    c.r = shape.radius;
    c.colour = setup_.colour;
    out.push_back(c);
  }
}

Status HandAnimator::Frame(const ClosingProfile& profile, float frame,
                           const Eigen::Isometry3f& camera_T_base, std::vector<float>& q,
                           HandPose& pose, std::vector<Capsule>& capsules) const {
  q.assign(num_joints(), 0.0f);
  GW_RETURN_IF_ERROR(Joints(ClosureAt(profile, frame), q));
  GW_RETURN_IF_ERROR(Pose(q, camera_T_base, pose));
  Capsules(pose, capsules);
  return Status::Ok();
}

}  // namespace gw::sim
