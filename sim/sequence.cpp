#include "sim/sequence.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace gw::sim {
namespace {

constexpr float kDegToRad = std::numbers::pi_v<float> / 180.0f;

float DefaultIndentation(ObjectKind k) {
  switch (k) {
    case ObjectKind::kSponge: return 0.018f;
    case ObjectKind::kBrick: return 0.006f;
    case ObjectKind::kGlass: return 0.008f;
    case ObjectKind::kInsole: return 0.0015f;
    case ObjectKind::kBlock:
    case ObjectKind::kCan: return 0.0f;  // rigid: the surface stops the fingertips
  }
  return 0.005f;
}

// Height above the table of the point the hand closes on (object frame = world at rest), at
// size scale 1.
float GraspHeight(ObjectKind k) {
  switch (k) {
    case ObjectKind::kSponge: return 0.025f;
    case ObjectKind::kBrick: return 0.06f;
    case ObjectKind::kGlass: return 0.06f;
    case ObjectKind::kInsole: return 0.06f;
    case ObjectKind::kBlock: return 0.025f;  // mid-height of the 5 cm block
    case ObjectKind::kCan: return 0.06f;
  }
  return 0.05f;
}

// Extent of the (convex) undeformed object along direction a through the inner point c.
float WidthAlong(const DeformableObject& obj, const Eigen::Vector3f& c, const Eigen::Vector3f& a) {
  if (obj.SignedDistance(c, nullptr, nullptr) >= 0.0f) return 0.0f;
  float width = 0.0f;
  for (float sign : {1.0f, -1.0f}) {
    float lo = 0.0f, hi = 0.5f;
    for (int i = 0; i < 40; ++i) {
      const float mid = 0.5f * (lo + hi);
      if (obj.SignedDistance(c + sign * mid * a, nullptr, nullptr) < 0.0f) {
        lo = mid;
      } else {
        hi = mid;
      }
    }
    width += lo;
  }
  return width;
}

float SmoothStep01(float x) {
  const float t = std::clamp(x, 0.0f, 1.0f);
  return t * t * (3.0f - 2.0f * t);
}

}  // namespace

const char* SequenceKindName(SequenceKind kind) {
  switch (kind) {
    case SequenceKind::kGrasp: return "grasp";
    case SequenceKind::kSlip: return "slip";
    case SequenceKind::kNoContact: return "no_contact";
  }
  return "?";
}

Result<SequenceKind> ParseSequenceKind(std::string_view name) {
  for (SequenceKind k : {SequenceKind::kGrasp, SequenceKind::kSlip, SequenceKind::kNoContact}) {
    if (name == SequenceKindName(k)) return k;
  }
  return InvalidArgument("unknown sequence kind '%.*s' (grasp, slip, no_contact)",
                         static_cast<int>(name.size()), name.data());
}

Status SequenceGenerator::Init(const SequenceSpec& spec) {
  return Init(spec, DefaultHandSetup(spec.hand));
}

Status SequenceGenerator::Init(const SequenceSpec& spec, const HandSetup& hand) {
  if (spec.frames <= 0 || spec.frames > 100000) return InvalidArgument("frames %d", spec.frames);
  if (spec.grasp < 0 || spec.grasp > 2) return InvalidArgument("grasp variant %d not in 0..2", spec.grasp);
  if (spec.onset_frame < 0 || spec.onset_frame >= spec.frames) {
    return InvalidArgument("onset_frame %d outside 0..%d", spec.onset_frame, spec.frames - 1);
  }
  if (spec.closing_frames <= 0) return InvalidArgument("closing_frames %d", spec.closing_frames);
  if (!(spec.stiffness >= 0.05f && spec.stiffness <= 20.0f)) {
    return InvalidArgument("stiffness %g not in 0.05..20", static_cast<double>(spec.stiffness));
  }
  if (!(spec.size_scale >= 0.1f && spec.size_scale <= 10.0f)) {
    return InvalidArgument("size scale %g not in 0.1..10", static_cast<double>(spec.size_scale));
  }
  spec_ = spec;
  GW_RETURN_IF_ERROR(hand_.Init(hand));
  SceneConfig sc = spec.scene;
  sc.object = spec.object;
  sc.grasp = spec.grasp;
  sc.seed = spec.seed;
  sc.noise = spec.noise;
  sc.frames = spec.frames;
  sc.fps = spec.fps;
  sc.width = spec.width;
  sc.height = spec.height;
  sc.depth_scale = spec.depth_scale;
  sc.object_scale = spec.size_scale;
  GW_RETURN_IF_ERROR(scene_.Init(sc));
  profile_.onset_frame = static_cast<float>(spec.onset_frame);
  profile_.closing_frames = static_cast<float>(spec.closing_frames);
  indentation_ = spec.max_indentation >= 0.0f ? spec.max_indentation
                                              : DefaultIndentation(spec.object) * spec.stiffness;
  GW_RETURN_IF_ERROR(Place());
  GW_RETURN_IF_ERROR(Simulate());
  return CheckInView();
}

Status SequenceGenerator::CheckInView() const {
  const Camera& cam = scene_.camera();
  const Eigen::AlignedBox3f box = scene_.object().LocalBox();  // object frame: any pose
  const float w = static_cast<float>(cam.k.width), h = static_cast<float>(cam.k.height);
  // Up to the slip: a slipping object, out of the hand, may leave the view as a real one would.
  const int end = slip_start_ >= 0 ? std::min(slip_start_, spec_.frames) : spec_.frames;
  for (int f = 0; f < end; ++f) {
    const Eigen::Isometry3f& pose = object_poses_[static_cast<std::size_t>(f)];
    if (f > 0 && pose.isApprox(object_poses_[static_cast<std::size_t>(f - 1)], 0.0f)) continue;
    const Eigen::Isometry3f camera_T_object = scene_.camera_T_world() * pose;
    for (int i = 0; i < 8; ++i) {
      const Eigen::Vector3f corner = box.corner(static_cast<Eigen::AlignedBox3f::CornerType>(i));
      float u = 0.0f, v = 0.0f;
      // Pixel centres are integers: the image spans [-0.5, w - 0.5) x [-0.5, h - 0.5).
      if (!cam.Project(camera_T_object * corner, &u, &v) || u < -0.5f || v < -0.5f || u >= w - 0.5f ||
          v >= h - 0.5f) {
        // Status messages hold 118 characters: the object, the frame and the camera.
        return FailedPrecondition("the %s (x%.2f) leaves the image in frame %d: camera %.2f m, %.0f deg, f %.0f px is too close",
                                  ObjectKindName(spec_.object), static_cast<double>(spec_.size_scale), f,
                                  static_cast<double>(spec_.scene.camera_distance),
                                  static_cast<double>(spec_.scene.camera_elevation_deg),
                                  static_cast<double>(spec_.scene.focal));
      }
    }
  }
  return Status::Ok();
}

Status SequenceGenerator::Place() {
  const DeformableObject obj(spec_.object, spec_.seed, spec_.size_scale);  // world frame, at rest
  const Eigen::Vector3f c(0.0f, 0.0f, GraspHeight(spec_.object) * spec_.size_scale);
  const std::size_t nt = hand_.num_tips(), th = hand_.thumb();
  const std::size_t nj = hand_.num_joints();
  if (nt < 2) return FailedPrecondition("placement needs a thumb and a finger");

  // The closing motion sampled in the base frame.
  constexpr int kSteps = 100;
  struct Sample {
    std::vector<Eigen::Vector3f> tips;
    Eigen::Vector3f palm;
    std::vector<Capsule> capsules;
  };
  std::vector<Sample> traj(kSteps + 1);
  std::vector<float> q(nj);
  for (int i = 0; i <= kSteps; ++i) {
    GW_RETURN_IF_ERROR(hand_.Joints(static_cast<float>(i) / kSteps, q));
    GW_RETURN_IF_ERROR(hand_.Pose(q, Eigen::Isometry3f::Identity(), pose_));
    traj[static_cast<std::size_t>(i)].tips.assign(pose_.fingertips.begin(), pose_.fingertips.end());
    traj[static_cast<std::size_t>(i)].palm = pose_.palm;
    hand_.Capsules(pose_, traj[static_cast<std::size_t>(i)].capsules);
  }
  auto finger_mean = [&](const Sample& s) {
    Eigen::Vector3f m = Eigen::Vector3f::Zero();
    for (std::size_t t = 0; t < nt; ++t) {
      if (t != th) m += s.tips[t];
    }
    return Eigen::Vector3f(m / static_cast<float>(nt - 1));
  };
  auto aperture = [&](const Sample& s) { return (s.tips[th] - finger_mean(s)).norm(); };
  const std::size_t first = th == 0 ? 1 : 0;
  const std::size_t last = th == nt - 1 ? nt - 2 : nt - 1;

  bool placed = false;
  std::vector<float> alphas;
  for (int k = 0; k <= 24; ++k) alphas.push_back(2.5f * static_cast<float>(k));
  for (int k = 1; k <= 24; ++k) alphas.push_back(-2.5f * static_cast<float>(k));
  for (float alpha_deg : alphas) {
    const float al = alpha_deg * kDegToRad;
    const Eigen::Vector3f a_w(0.0f, std::cos(al), std::sin(al));
    const float target = WidthAlong(obj, c, a_w) + 2.0f * hand_.tip_radius();
    // First closure where the thumb-to-fingers distance drops to the target.
    int i1 = -1;
    for (int i = 1; i <= kSteps; ++i) {
      if (aperture(traj[static_cast<std::size_t>(i)]) <= target) {
        i1 = i;
        break;
      }
    }
    if (i1 < 0 || aperture(traj[0]) <= target) continue;
    const float ap0 = aperture(traj[static_cast<std::size_t>(i1 - 1)]);
    const float ap1 = aperture(traj[static_cast<std::size_t>(i1)]);
    const float frac = ap0 > ap1 ? (ap0 - target) / (ap0 - ap1) : 1.0f;
    const float s_c = (static_cast<float>(i1 - 1) + frac) / kSteps;
    GW_RETURN_IF_ERROR(hand_.Joints(s_c, q));
    GW_RETURN_IF_ERROR(hand_.Pose(q, Eigen::Isometry3f::Identity(), pose_));
    Sample sc;
    sc.tips.assign(pose_.fingertips.begin(), pose_.fingertips.end());
    const Eigen::Vector3f m = finger_mean(sc);
    const Eigen::Vector3f a_b = (sc.tips[th] - m).normalized();
    const Eigen::Vector3f g_b = 0.5f * (sc.tips[th] + m);
    Eigen::Vector3f e_b = sc.tips[first] - sc.tips[last];
    e_b = (e_b - e_b.dot(a_b) * a_b).normalized();
    Eigen::Matrix3f mb;
    mb << a_b, e_b, a_b.cross(e_b);
    for (float sigma : {1.0f, -1.0f}) {
      const Eigen::Vector3f e_w(sigma, 0.0f, 0.0f);
      Eigen::Matrix3f mw;
      mw << a_w, e_w, a_w.cross(e_w);
      Eigen::Isometry3f w_T_b = Eigen::Isometry3f::Identity();
      w_T_b.linear() = mw * mb.transpose();
      w_T_b.translation() = c - w_T_b.linear() * g_b;
      if ((w_T_b * pose_.palm).z() <= c.z()) continue;  // palm up
      bool clear = true;
      for (int i = 0; i <= kSteps && clear; i += 5) {
        for (const Capsule& cap : traj[static_cast<std::size_t>(i)].capsules) {
          if ((w_T_b * cap.a).z() - cap.r < 0.004f || (w_T_b * cap.b).z() - cap.r < 0.004f) {
            clear = false;
            break;
          }
        }
      }
      if (!clear) continue;
      world_T_base_ = w_T_b;
      s_contact_ = s_c;
      placed = true;
      break;
    }
    if (placed) break;
  }
  if (!placed) {
    return FailedPrecondition("no hand placement closes on the %s above the table",
                              ObjectKindName(spec_.object));
  }
  // Variants: rigid offsets about the grasp point.
  Eigen::Isometry3f v = Eigen::Isometry3f::Identity();
  if (spec_.grasp == 1) {
    v = Eigen::Translation3f(c + Eigen::Vector3f(0.01f, 0.0f, 0.0f)) *
        Eigen::AngleAxisf(12.0f * kDegToRad, Eigen::Vector3f::UnitZ()) * Eigen::Translation3f(-c);
  } else if (spec_.grasp == 2) {
    v = Eigen::Translation3f(c + Eigen::Vector3f(-0.01f, 0.0f, 0.008f)) *
        Eigen::AngleAxisf(8.0f * kDegToRad, Eigen::Vector3f::UnitX()) * Eigen::Translation3f(-c);
  }
  world_T_base_ = v * world_T_base_;
  if (spec_.kind == SequenceKind::kNoContact) {
    world_T_base_ = Eigen::Translation3f(0.2f, 0.0f, 0.0f) * world_T_base_;
  }
  camera_T_base_ = scene_.camera_T_world() * world_T_base_;
  return Status::Ok();
}

Eigen::Isometry3f SequenceGenerator::SlipPose(int frame) const {
  if (slip_start_ < 0 || frame < slip_start_) return Eigen::Isometry3f::Identity();
  const float u = static_cast<float>(frame - slip_start_) / static_cast<float>(std::max(1, spec_.slip_frames));
  // Accelerating start (a slip), smooth stop on the table.
  const float p = u < 1.0f ? SmoothStep01(u) : 1.0f;
  return Eigen::Translation3f(0.15f * p, 0.0f, 0.0f) *
         Eigen::AngleAxisf(30.0f * kDegToRad * p, Eigen::Vector3f::UnitZ()) * Eigen::Isometry3f::Identity();
}

bool SequenceGenerator::Touch(const Eigen::Vector3f& centre, std::size_t tip, SurfaceContact* c,
                              float clearance) const {
  const DeformableObject& obj = scene_.object();
  const int part = sticky_[tip];
  const float r = hand_.tip_radius() + clearance;
  const bool hit = (part >= 0 && obj.ProbeFace(centre, r, part, c)) || obj.Probe(centre, r, c);
  if (hit && c != nullptr) c->depth = std::max(0.0f, c->depth - clearance);
  return hit;
}

Status SequenceGenerator::TipProbe(std::span<const float> q, std::size_t tip, SurfaceContact* c,
                                   bool* hit) {
  GW_RETURN_IF_ERROR(hand_.Pose(q, camera_T_base_, pose_));
  *hit = Touch(pose_.fingertips[tip], tip, c);
  return Status::Ok();
}

Status SequenceGenerator::Simulate() {
  const int n = spec_.frames;
  const std::size_t nj = hand_.num_joints(), nt = hand_.num_tips();
  q_.assign(static_cast<std::size_t>(n) * nj, 0.0f);
  contacts_.assign(static_cast<std::size_t>(n), {});
  truth_.assign(static_cast<std::size_t>(n), GroundTruth{});
  object_poses_.assign(static_cast<std::size_t>(n), Eigen::Isometry3f::Identity());
  slip_start_ = -1;
  sticky_.assign(nt, -1);
  first_contact_ = -1;
  deformed_frame_ = -1;
  const float rate = 1.0f / (profile_.closing_frames * (1.0f - 0.5f * profile_.ease_fraction));
  std::vector<float> s_tip(nt, 0.0f), s_try(nt), q(nj);
  bool deformed = false;
  for (int f = 0; f < n; ++f) {
    const float s = ClosureAt(profile_, static_cast<float>(f));
    const Eigen::Isometry3f world_T_object = SlipPose(f);
    scene_.SetObjectPose(world_T_object);
    // Advance each finger until its tip reaches the indentation limit.
    for (std::size_t t = 0; t < nt; ++t) {
      const float target = std::min(s, s_tip[t] + rate);
      if (target <= s_tip[t]) continue;
      auto depth_at = [&](float x, float* depth) -> Status {
        s_try = s_tip;
        s_try[t] = x;
        GW_RETURN_IF_ERROR(hand_.Joints(s_try, s, q));
        SurfaceContact c;
        bool hit = false;
        GW_RETURN_IF_ERROR(TipProbe(q, t, &c, &hit));
        *depth = hit ? c.depth : 0.0f;
        return Status::Ok();
      };
      float d = 0.0f;
      GW_RETURN_IF_ERROR(depth_at(target, &d));
      if (d <= indentation_) {
        s_tip[t] = target;
        continue;
      }
      float lo = s_tip[t], hi = target;
      GW_RETURN_IF_ERROR(depth_at(lo, &d));
      if (d > indentation_) continue;  // already pressed in (the object moved into it): hold
      for (int it = 0; it < 24; ++it) {
        const float mid = 0.5f * (lo + hi);
        GW_RETURN_IF_ERROR(depth_at(mid, &d));
        (d <= indentation_ ? lo : hi) = mid;
      }
      s_tip[t] = lo;
    }
    std::span<float> qf(q_.data() + static_cast<std::size_t>(f) * nj, nj);
    GW_RETURN_IF_ERROR(hand_.Joints(s_tip, s, qf));
    GW_RETURN_IF_ERROR(hand_.Pose(qf, camera_T_base_, pose_));
    std::vector<SurfaceContact>& contacts = contacts_[static_cast<std::size_t>(f)];
    bool thumb = false;
    const float clearance = indentation_ > 0.0f ? 0.0f : kTouchClearance;
    for (std::size_t t = 0; t < nt; ++t) {
      SurfaceContact c;
      const bool touching = Touch(pose_.fingertips[t], t, &c, clearance);
      // A fingertip stays on the face it first touched until it leaves it.
      sticky_[t] = touching ? (sticky_[t] >= 0 ? sticky_[t] : c.part) : -1;
      if (touching) {
        c.part = sticky_[t];
        c.id = static_cast<int>(t);
        contacts.push_back(c);
        if (t == hand_.thumb()) thumb = true;
      }
    }
    GW_RETURN_IF_ERROR(scene_.object().SetContacts(contacts));
    GroundTruth& g = truth_[static_cast<std::size_t>(f)];
    g.closure = s;
    g.hand_moving = f >= spec_.onset_frame;
    g.num_contacts = static_cast<int>(contacts.size());
    g.in_contact = !contacts.empty();
    g.in_hand = thumb && contacts.size() >= 2;
    g.max_displacement = scene_.object().MaxDisplacement();
    if (g.max_displacement >= spec_.deform_threshold && !deformed) {
      deformed = true;
      deformed_frame_ = f;
    }
    g.deformed = deformed;
    object_poses_[static_cast<std::size_t>(f)] = world_T_object;
    if (g.in_contact && first_contact_ < 0) {
      first_contact_ = f;
      if (spec_.kind == SequenceKind::kSlip) slip_start_ = f + spec_.slip_delay;
    }
  }
  GW_RETURN_IF_ERROR(scene_.object().SetContacts({}));
  scene_.SetObjectPose(Eigen::Isometry3f::Identity());
  return Status::Ok();
}

std::span<const float> SequenceGenerator::joints(int frame) const {
  const std::size_t nj = hand_.num_joints();
  return {q_.data() + static_cast<std::size_t>(frame) * nj, nj};
}

Status SequenceGenerator::Render(int frame, SequenceFrame& out) {
  if (frame < 0 || frame >= spec_.frames) {
    return InvalidArgument("frame %d outside 0..%d", frame, spec_.frames - 1);
  }
  const std::size_t f = static_cast<std::size_t>(frame);
  scene_.SetObjectPose(object_poses_[f]);
  const std::span<const float> q = joints(frame);
  GW_RETURN_IF_ERROR(hand_.Pose(q, camera_T_base_, pose_));
  hand_.Capsules(pose_, capsules_);
  GW_RETURN_IF_ERROR(scene_.RenderFrame(static_cast<std::uint32_t>(frame), capsules_, contacts_[f], out.image));
  out.index = frame;
  out.joints.assign(q.begin(), q.end());
  out.truth = truth_[f];
  out.world_T_object = object_poses_[f];
  return Status::Ok();
}

}  // namespace gw::sim
