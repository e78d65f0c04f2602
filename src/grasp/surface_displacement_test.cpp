#include "grasp/surface_displacement.h"

#include <doctest/doctest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "core/alloc_counter.h"
#include "testing/arena_init.h"

namespace gw {
namespace {

constexpr float kPi = 3.14159265f;

// A box seen by a pinhole camera at the origin (fx = 525, 640 x 480), ray cast pixel by pixel,
// with Kinect-like axial noise (σ = 1.425e-3 z², seeded), an optional Gaussian dent pressed into
// its -y face (along the inward normal) and optional capsule fingers that hide what is behind
// them and leave mixed ("veil") pixels half-way between them and the box along their outline.
struct Finger {
  Eigen::Vector3f a, b;
  float radius;
};

struct Scene {
  Eigen::Vector3f half{0.05f, 0.035f, 0.03f};          // box half extents (box frame)
  Eigen::Isometry3f camera_T_box = Eigen::Isometry3f::Identity();
  float dent = 0.0f;                                    // m, inward at the dent centre
  Eigen::Vector3f dent_centre{0.0f, -0.035f, 0.0f};     // box frame, on the -y face
  float dent_sigma = 0.015f;
  float bend = 0.0f;                                    // m: the front face bent along x (see Render)
  std::vector<Finger> fingers;
  bool noise = true;
  // A Kinect's disparity step: 1/8 px of fx·b / z, 525 px and a 7.5 cm baseline (3.8 mm at 1.1 m).
  bool quantise = false;
  float veil = 0.002f;                                  // m beyond a finger's radius
};

Scene Base() {
  Scene s;
  // 0.7 m ahead, turned 50 deg about x: the camera sees the -y face (front) and the -z face.
  Eigen::Isometry3f t = Eigen::Isometry3f::Identity();
  t.translation() = Eigen::Vector3f(0.0f, 0.0f, 0.7f);
  t.linear() = Eigen::AngleAxisf(-40.0f * kPi / 180.0f, Eigen::Vector3f::UnitX()).toRotationMatrix() *
               Eigen::AngleAxisf(kPi / 2.0f, Eigen::Vector3f::UnitX()).toRotationMatrix();
  s.camera_T_box = t;
  return s;
}

// Ray (origin, unit d) against the box in its own frame: entry distance and face normal.
bool HitBox(const Eigen::Vector3f& o, const Eigen::Vector3f& d, const Eigen::Vector3f& half, float& t_hit,
            Eigen::Vector3f& normal) {
  float t0 = -1e9f, t1 = 1e9f;
  int axis = -1;
  float sign = 0.0f;
  for (int a = 0; a < 3; ++a) {
    if (std::fabs(d[a]) < 1e-9f) {
      if (std::fabs(o[a]) > half[a]) return false;
      continue;
    }
    float ta = (-half[a] - o[a]) / d[a], tb = (half[a] - o[a]) / d[a];
    float s = -1.0f;
    if (ta > tb) {
      std::swap(ta, tb);
      s = 1.0f;
    }
    if (ta > t0) {
      t0 = ta;
      axis = a;
      sign = s;
    }
    t1 = std::min(t1, tb);
  }
  if (t0 > t1 || t0 <= 0.0f || axis < 0) return false;
  t_hit = t0;
  normal = Eigen::Vector3f::Zero();
  normal[axis] = sign;
  return true;
}

// Closest distance between the ray o + t d (t > 0) and segment ab, and the ray's t there.
float RaySegment(const Eigen::Vector3f& o, const Eigen::Vector3f& d, const Finger& f, float& t_ray) {
  float best = 1e9f;
  for (int i = 0; i <= 64; ++i) {  // dense enough for a test: 64 steps along a 5 cm segment
    const Eigen::Vector3f p = f.a + (f.b - f.a) * (static_cast<float>(i) / 64.0f);
    const float t = std::max(0.0f, d.dot(p - o));
    const float dist = (o + t * d - p).norm();
    if (dist < best) {
      best = dist;
      t_ray = t;
    }
  }
  return best;
}

std::vector<Point> Render(const Scene& s, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> gauss(0.0f, 1.0f);
  std::vector<Point> out;
  const Eigen::Isometry3f box_T_camera = s.camera_T_box.inverse();
  const Eigen::Vector3f dent_n(0.0f, -1.0f, 0.0f);
  for (int v = 90; v < 390; ++v) {  // the box and its motion stay inside this window
    for (int u = 170; u < 470; ++u) {
      Eigen::Vector3f d((u - 319.5f) / 525.0f, (v - 239.5f) / 525.0f, 1.0f);
      d.normalize();
      const Eigen::Vector3f o = box_T_camera.translation();
      const Eigen::Vector3f db = box_T_camera.linear() * d;
      float t = 0.0f;
      Eigen::Vector3f n;
      if (!HitBox(o, db, s.half, t, n)) continue;
      Eigen::Vector3f p = o + t * db;
      if (s.dent > 0.0f && n.dot(dent_n) > 0.5f) {
        const float r2 = (p - s.dent_centre).squaredNorm();
        const float dd = s.dent * std::exp(-r2 / (2.0f * s.dent_sigma * s.dent_sigma));
        t += dd / std::max(0.2f, std::fabs(db.dot(n)));  // moved inward along the ray
      }
      if (s.bend != 0.0f && n.dot(dent_n) > 0.5f) {
        // A smooth, asymmetric bend (not a quadratic): 0 at x = -hx, `bend` at +hx.
        const float w = (p.x() / s.half.x() + 1.0f) * 0.5f;
        t += s.bend * (w * w * (3.0f - 2.0f * w)) / std::max(0.2f, std::fabs(db.dot(n)));
      }
      bool hidden = false;
      float veil_t = -1.0f;
      for (const Finger& f : s.fingers) {
        float tr = 0.0f;
        const float dist = RaySegment(Eigen::Vector3f::Zero(), d, f, tr);
        if (dist < f.radius && tr < t) hidden = true;
        else if (dist < f.radius + s.veil && tr < t) veil_t = 0.5f * (tr + t);
      }
      if (hidden) continue;
      float z_t = veil_t > 0.0f ? veil_t : t;
      Eigen::Vector3f pc = z_t * d;
      if (s.noise) pc *= 1.0f + 1.425e-3f * pc.z() * pc.z() * gauss(rng) / pc.z();
      if (s.quantise) {
        const float fb = 525.0f * 0.075f;
        const float disparity = std::round(8.0f * fb / pc.z()) / 8.0f;
        pc *= (fb / disparity) / pc.z();
      }
      Point q;
      q.p = pc;
      q.valid = kPointValid;
      out.push_back(q);
    }
  }
  return out;
}

HandPose PoseOf(const std::vector<Finger>& fingers) {
  HandPose pose;
  for (const Finger& f : fingers) {
    PosedShape s;
    s.type = ShapeType::kCapsule;
    s.a = f.a;
    s.b = f.b;
    s.radius = f.radius;
    pose.shapes.push_back(s);
  }
  return pose;
}

struct Fixture {
  std::vector<std::byte> buffer;
  SurfaceDisplacement disp;
  explicit Fixture(const DisplacementConfig& c = {}) {
    testing::InitInArena(buffer, [&](Arena& a) { return disp.Init(a, c, 4096); });
  }
  void Remember(const Scene& s, int frames, std::uint32_t seed0 = 1) {
    const HandPose pose = PoseOf(s.fingers);
    for (int i = 0; i < frames; ++i) {
      const std::vector<Point> pts = Render(s, seed0 + static_cast<std::uint32_t>(i));
      disp.Update(pts, pose, true, Eigen::Vector3f::Zero());
    }
  }
  float Measure(const Scene& s, std::uint32_t seed, const Eigen::Vector3f& palm = Eigen::Vector3f::Zero()) {
    const std::vector<Point> pts = Render(s, seed);
    HandPose pose = PoseOf(s.fingers);
    pose.palm = palm;
    disp.Update(pts, pose, false, Eigen::Vector3f::Zero());
    return disp.displacement();
  }
};

// A point of the front (-y) face in the camera frame.
Eigen::Vector3f FrontPoint(const Scene& s, float x, float z) {
  return s.camera_T_box * Eigen::Vector3f(x, -s.half.y(), z);
}

TEST_CASE("a still object reads only noise, and its floor is stated") {
  Fixture f;
  const Scene s = Base();
  f.Remember(s, 20);
  CHECK(f.disp.reference_cells() > 200);
  CHECK(f.disp.noise_floor() > 0.0f);
  CHECK(f.disp.noise_floor() < 0.001f);
  CHECK(f.disp.threshold_m() == doctest::Approx(0.003f));
  float worst = 0.0f;
  for (int i = 0; i < 10; ++i) worst = std::max(worst, f.Measure(s, 100 + static_cast<std::uint32_t>(i)));
  CHECK(worst < 0.001f);
  CHECK_FALSE(f.disp.displaced());
  CHECK(f.disp.covisible_cells() > 200);
}

TEST_CASE("a dent is measured in millimetres where it is seen") {
  for (float depth : {0.002f, 0.005f, 0.008f}) {
    CAPTURE(depth);
    Fixture f;
    Scene s = Base();
    f.Remember(s, 20);
    s.dent = depth;
    const float d = f.Measure(s, 77);
    // A patch spans its cell's 3 x 3 x 3 neighbours (±5 mm, ±7.5 mm on the diagonal of the tilted
    // face): over a σ = 15 mm Gaussian its mean is at least ~0.8 of the peak; the noise adds well
    // under a millimetre.
    CHECK(d > 0.75f * depth);
    CHECK(d < 1.0f * depth + 0.0007f);
    CHECK(f.disp.displaced() == (depth > 0.003f));
  }
}

TEST_CASE("a smooth bend is measured in full, not taken up by the rigid alignment") {
  Fixture f;
  Scene s = Base();
  f.Remember(s, 20);
  for (float amp : {0.002f, 0.005f}) {
    CAPTURE(amp);
    s.bend = amp;
    const float d = f.Measure(s, 88);
    // The patch at the bent end averages ±1 cell of a curve flat at its end: ≥ 0.85 of it.
    CHECK(d > 0.85f * amp);
    CHECK(d < amp + 0.0007f);
    CHECK_FALSE(f.disp.moved());
  }
}

TEST_CASE("rigid motion is taken out: a slid, lifted and turned object reads no displacement") {
  Fixture f;
  Scene s = Base();
  const Eigen::Isometry3f start = s.camera_T_box;
  f.Remember(s, 20);
  float worst = 0.0f, worst_moved = 0.0f;
  int seen = 0, moved_at = -1;
  for (int i = 1; i <= 60; ++i) {
    const float k = static_cast<float>(i) / 60.0f;
    Eigen::Isometry3f move = Eigen::Isometry3f::Identity();
    // In the box frame: slide 5 cm along x, lift 6 cm along its up axis (-z: the top face is -z),
    // turn 20 deg about that axis.
    move.translation() = Eigen::Vector3f(0.05f * k, 0.0f, -0.06f * k);
    move.linear() = Eigen::AngleAxisf(20.0f * kPi / 180.0f * k, Eigen::Vector3f::UnitZ()).toRotationMatrix();
    s.camera_T_box = start * move;
    // The hand holding it moves with it (its palm 6 cm behind the top face).
    const float d = f.Measure(s, 200 + static_cast<std::uint32_t>(i), s.camera_T_box * Eigen::Vector3f(0.0f, 0.0f, -0.09f));
    worst = std::max(worst, d);
    if (f.disp.moved()) {
      if (moved_at < 0) moved_at = i;
      worst_moved = std::max(worst_moved, d);
    }
    if (f.disp.covisible_cells() > 100) ++seen;
  }
  CHECK(seen == 60);  // the surface stayed co-visible: the motion was tracked, not lost
  // Taken out within the first frames of the motion (the hand moves ~1.3 mm a frame); before,
  // the surface reads what it moved, never the threshold.
  CHECK(moved_at >= 1);
  CHECK(moved_at <= 4);
  CHECK(worst < 0.003f);
  CHECK(worst_moved < 0.0015f);
  // The tracked motion is the inverse of the applied one: reference <- current.
  const Eigen::Isometry3f applied = s.camera_T_box * start.inverse();
  const Eigen::Isometry3f err = f.disp.reference_T_current() * applied;
  CHECK(err.translation().norm() < 0.002f);
  CHECK(Eigen::AngleAxisf(err.linear()).angle() < 1.0f * kPi / 180.0f);

  // Without the alignment the same motion reads as centimetres of displacement (the test can
  // fail): the alignment is what takes it out.
  DisplacementConfig raw;
  raw.icp_iterations = 0;
  Fixture g(raw);
  Scene t = Base();
  g.Remember(t, 20);
  Eigen::Isometry3f small = Eigen::Isometry3f::Identity();
  small.translation() = Eigen::Vector3f(0.0f, 0.0f, -0.004f);  // 4 mm: inside the gate
  t.camera_T_box = start * small;
  CHECK(g.Measure(t, 300) > 0.003f);
}

// An object slipping out of the hand accelerates: from the last pose alone the fit lags it by a
// step, and once a step is beyond the cell window the fit loses it and the lag reads as
// displacement of the whole surface. The constant-velocity start follows it.
TEST_CASE("an accelerating object is followed from its constant-velocity prediction: no displacement") {
  auto run = [](bool predict, float& worst_moved, float& err_mm, int& moved_at) {
    Fixture f;
    Scene s = Base();
    const Eigen::Isometry3f start = s.camera_T_box;
    f.Remember(s, 20);
    worst_moved = 0.0f;
    moved_at = -1;
    for (int i = 1; i <= 14; ++i) {
      // Lifted along its up axis (-z), 1 mm a frame faster every frame: 105 mm in 14 frames, the
      // last step 14 mm (the 5 mm cells' window reaches ~7 mm).
      const float lift = 0.0005f * static_cast<float>(i * (i + 1));
      Eigen::Isometry3f move = Eigen::Isometry3f::Identity();
      move.translation() = Eigen::Vector3f(0.0f, 0.0f, -lift);
      s.camera_T_box = start * move;
      if (!predict) f.disp.ForgetStep();
      const float d = f.Measure(s, 400 + static_cast<std::uint32_t>(i), s.camera_T_box * Eigen::Vector3f(0.0f, 0.0f, -0.09f));
      if (f.disp.moved()) {
        if (moved_at < 0) moved_at = i;
        worst_moved = std::max(worst_moved, d);
      }
    }
    const Eigen::Isometry3f applied = s.camera_T_box * start.inverse();
    err_mm = 1000.0f * (f.disp.reference_T_current() * applied).translation().norm();
  };
  float worst = 0.0f, err = 0.0f;
  int moved_at = -1;
  run(true, worst, err, moved_at);
  CHECK(moved_at >= 1);
  CHECK(moved_at <= 4);
  CHECK(worst < 0.0015f);
  CHECK(err < 3.0f);  // mm, after 105 mm: a fifth of the last step
  // From the last pose alone (the step forgotten every frame) the same motion is lost: the test
  // can fail.
  float worst_plain = 0.0f, err_plain = 0.0f;
  int moved_plain = -1;
  run(false, worst_plain, err_plain, moved_plain);
  CHECK(err_plain > 10.0f);
}

// A block slipping out of a still hand (the simulator's slip: 15 cm along its length and 30 deg
// about its up axis, smoothstep over 25 frames, peak 9 mm a frame; seen from 30 deg to the side,
// so its end face shows the slide). While its top and front faces slide along themselves the
// still pose explains most of them and it is not known to move; a fit from rest has to find the
// whole motion since the latch at once, and loses it once that is several cells. From the last
// fit moved on by its step it is followed and known to move within a few frames.
TEST_CASE("an object slipping and turning out of a still hand is followed from its last fit") {
  auto run = [](bool warm, float& worst_after, int& moved_at) {
    Fixture f;
    Scene s = Base();
    s.camera_T_box.linear() =
        s.camera_T_box.linear() * Eigen::AngleAxisf(30.0f * kPi / 180.0f, Eigen::Vector3f::UnitZ()).toRotationMatrix();
    const Eigen::Isometry3f start = s.camera_T_box;
    f.Remember(s, 20);
    worst_after = 0.0f;
    moved_at = -1;
    for (int i = 1; i <= 25; ++i) {
      const float u = static_cast<float>(i) / 25.0f;
      const float p = u * u * (3.0f - 2.0f * u);
      Eigen::Isometry3f move = Eigen::Isometry3f::Identity();
      move.translation() = Eigen::Vector3f(0.15f * p, 0.0f, 0.0f);
      move.linear() = Eigen::AngleAxisf(30.0f * kPi / 180.0f * p, Eigen::Vector3f::UnitZ()).toRotationMatrix();
      s.camera_T_box = start * move;
      if (!warm) f.disp.ForgetMotion();
      const std::vector<Point> pts = Render(s, 500 + static_cast<std::uint32_t>(i));
      HandPose pose = PoseOf(s.fingers);
      pose.palm = start * Eigen::Vector3f(0.0f, 0.0f, -0.09f);  // the hand stays where it held the box
      pose.fingertips.push_back(start * Eigen::Vector3f(-0.05f, 0.0f, 0.0f));
      pose.fingertips.push_back(start * Eigen::Vector3f(0.05f, 0.0f, 0.0f));
      f.disp.Update(pts, pose, false, Eigen::Vector3f::Zero());
      if (f.disp.moved()) {
        if (moved_at < 0) moved_at = i;
        worst_after = std::max(worst_after, f.disp.displacement());
      }
    }
  };
  float worst = 0.0f;
  int moved_at = -1;
  run(true, worst, moved_at);
  MESSAGE("from the last fit: moved at frame " << moved_at << ", then at most " << 1000.0f * worst << " mm");
  CHECK(moved_at >= 1);
  CHECK(moved_at <= 8);
  CHECK(worst < 0.0015f);
  // From rest every frame (the last fit forgotten) it is known to move only once it is almost
  // out of the hand: the test can fail.
  float worst_rest = 0.0f;
  int moved_rest = -1;
  run(false, worst_rest, moved_rest);
  MESSAGE("from rest: moved at frame " << moved_rest);
  CHECK((moved_rest < 0 || moved_rest > 10));
}

TEST_CASE("occlusion never reads as deformation: fingers covering a rigid object, not pressing it") {
  Fixture f;
  Scene s = Base();
  f.Remember(s, 20);
  float worst = 0.0f;
  std::size_t least = 1u << 30;
  // Three fingers arrive one after the other over the front face, 2 mm off its surface, each
  // covering a band across it; then they stay (the view of a rigid object under a still grasp).
  const Eigen::Vector3f out = -(s.camera_T_box.linear() * Eigen::Vector3f::UnitY());
  for (int i = 0; i < 45; ++i) {
    s.fingers.clear();
    for (int k = 0; k < 3; ++k) {
      const float arrive = std::min(1.0f, std::max(0.0f, (static_cast<float>(i) - 10.0f * k) / 10.0f));
      if (arrive <= 0.0f) continue;
      const float x = -0.03f + 0.03f * k;
      const float r = 0.009f;
      const float lift = r + 0.002f + 0.05f * (1.0f - arrive);  // approaches to 2 mm off the face
      Finger fi{FrontPoint(s, x, -0.03f) + out * lift, FrontPoint(s, x, 0.02f) + out * lift, r};
      s.fingers.push_back(fi);
    }
    worst = std::max(worst, f.Measure(s, 400 + static_cast<std::uint32_t>(i)));
    least = std::min(least, f.disp.covisible_cells());
  }
  CHECK(f.disp.hand_cells() > 0);
  CHECK(least > 50);
  CHECK(worst < 0.0015f);

  // The same veils with no hand margin are read as the surface: the margin is what keeps them
  // out (the test can fail).
  DisplacementConfig bare;
  bare.hand_margin = 0.0f;
  Fixture g(bare);
  Scene t = Base();
  g.Remember(t, 20);
  t.fingers = s.fingers;
  t.veil = 0.006f;
  CHECK(g.Measure(t, 500) > f.Measure(t, 500));
}

TEST_CASE("a dent next to a covering finger is measured where the surface is seen") {
  Fixture f;
  Scene s = Base();
  f.Remember(s, 20);
  const Eigen::Vector3f out = -(s.camera_T_box.linear() * Eigen::Vector3f::UnitY());
  const float r = 0.008f;
  // A fingertip pressed 8 mm into the face's centre: its sphere is hidden with what is under it,
  // the dent's flank (σ 15 mm) is seen around it.
  s.dent = 0.008f;
  const Eigen::Vector3f c = FrontPoint(s, 0.0f, 0.0f) + out * (r - 0.008f);
  s.fingers.push_back(Finger{c, c + out * 0.04f, r});
  const float d = f.Measure(s, 600);
  CHECK(d > 0.003f);
  CHECK(d < 0.008f);
}

// At 1.1 m the disparity step (3.8 mm) and the axial noise (1.7 mm) scatter a flat face's points
// over two 5 mm cells in depth: the cell means of a patch spread 1-2 mm out of its plane
// (λ0/Σλ ~0.06-0.12, a box's edge at 0.7 m), no plane passes the flatness bound and a 5 mm cell
// measures nothing. The cell grows with the range (kCellPerSigma): the planes stay, the noise
// reads below the threshold and a dent is measured.
TEST_CASE("at 1.1 m, where a flat face straddles two layers of 5 mm cells, the cell grows and a dent is measured") {
  Fixture f;
  Scene s = Base();
  s.camera_T_box.translation() = Eigen::Vector3f(0.0f, 0.0f, 1.1f);
  s.quantise = true;
  f.Remember(s, 40);
  // The faces seen lie 1.0-1.15 m away: kCellPerSigma σ_z there is 7.8-10.4 mm.
  CHECK(f.disp.cell() > f.disp.CellAt(1.0f));
  CHECK(f.disp.cell() < f.disp.CellAt(1.15f));
  CHECK(f.disp.CellAt(1.0f) == kCellPerSigma * kAxialNoisePerM2);
  float worst = 0.0f;
  std::size_t least = 1u << 30;
  for (int i = 0; i < 10; ++i) {
    worst = std::max(worst, f.Measure(s, 700 + static_cast<std::uint32_t>(i)));
    least = std::min(least, f.disp.covisible_cells());
  }
  CAPTURE(f.disp.reference_cells());
  CAPTURE(f.disp.noise_floor());
  CAPTURE(least);
  CHECK(least > 40);  // most of the seen surface (~10x7 cm and 10x6 cm faces in ~9.5 mm cells)
  CHECK(worst < 0.002f);
  CHECK(f.disp.threshold_m() == doctest::Approx(0.003f));
  s.dent = 0.008f;
  const float d = f.Measure(s, 800);
  CAPTURE(d);
  CHECK(d > 0.5f * 0.008f);
  CHECK(d < 0.008f + 0.0015f);
  CHECK(f.disp.displaced());
  // Near the camera the configured cell holds.
  Fixture near;
  near.Remember(Base(), 5);
  CHECK(near.disp.cell() == DisplacementConfig{}.cell);
  CHECK(near.disp.CellAt(0.5f) == DisplacementConfig{}.cell);
  CHECK(near.disp.CellAt(3.0f) == kMaxCell);
}

TEST_CASE("configuration is checked field by field; updates never allocate") {
  std::vector<std::byte> buffer;
  SurfaceDisplacement disp;
  auto bad = [&](DisplacementConfig c, const char* field) {
    Arena sizing;
    const Status s = disp.Init(sizing, c, 16);
    CHECK(s.code() == StatusCode::kInvalidArgument);
    CHECK(std::string(s.message()).find(field) != std::string::npos);
  };
  DisplacementConfig c;
  c.threshold_mm = 0.0f;
  bad(c, "deformation.threshold_mm");
  c = {};
  c.cell = 0.03f;
  bad(c, "displacement.cell");
  c = {};
  c.hand_margin = -0.001f;
  bad(c, "displacement.hand_margin");
  c = {};
  c.min_patch_cells = 28;
  bad(c, "displacement.min_patch_cells");
  c = {};
  c.icp_iterations = 21;
  bad(c, "displacement.icp_iterations");

  Fixture f;
  Scene s = Base();
  const std::vector<Point> pts = Render(s, 9);
  const HandPose pose;
  alloc::Scope scope;
  for (int i = 0; i < 6; ++i) f.disp.Update(pts, pose, i < 4, Eigen::Vector3f::Zero());
  f.disp.NoObject();
  CHECK(scope.allocations() == 0);
  CHECK(f.disp.displacement() == 0.0f);
  f.disp.Reset();
  CHECK(f.disp.reference_cells() == 0);
  CHECK(f.disp.noise_floor() == 0.0f);

  // A table too small for the object drops points and says so.
  std::vector<std::byte> small;
  SurfaceDisplacement tiny;
  testing::InitInArena(small, [&](Arena& a) { return tiny.Init(a, DisplacementConfig{}, 8); });
  tiny.Update(pts, pose, true, Eigen::Vector3f::Zero());
  CHECK(tiny.dropped() > 0);
}

}  // namespace
}  // namespace gw
