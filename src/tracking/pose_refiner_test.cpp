#include "tracking/pose_refiner.h"

#include <doctest/doctest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "core/alloc_counter.h"
#include "testing/box_scene.h"

namespace gw {
namespace {

using testing::kDeg;
using testing::Rot;
using testing::Scene;
using testing::StartScene;

// The reference of a rendered box: its P^O, every 8th point (a few hundred, as the filter
// keeps), about the centroid. `truth` is the pose that maps it back onto the scene it came from.
struct Reference {
  std::vector<Eigen::Vector3f> points;
  TrackedPose truth;
};

Reference ReferenceOf(const Scene& s) {
  Reference r;
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  std::size_t n = 0;
  for (std::size_t i = 0; i < s.object.size(); i += 8) {
    c += s.object[i].p.cast<double>();
    ++n;
  }
  c /= static_cast<double>(n);
  for (std::size_t i = 0; i < s.object.size(); i += 8) r.points.push_back(s.object[i].p - c.cast<float>());
  r.truth.t = c;
  return r;
}

// The box scene rendered once (Kinect noise, or none), its generator and its reference.
struct RenderedBox {
  Scene s = StartScene();
  Pcg32 rng;
  Reference ref;
};

RenderedBox RenderBox(std::uint32_t seed, bool noisy) {
  RenderedBox b;
  b.rng = Pcg32(seed);
  if (!noisy) b.s.noise = 0.0;
  b.s.Render(b.rng);
  b.ref = ReferenceOf(b.s);
  return b;
}

// A pose moved by `dt` and by `angle` about `axis` through its own origin (the object centre).
TrackedPose Perturbed(const TrackedPose& p, const Eigen::Vector3d& dt, const Eigen::Vector3d& axis, double angle) {
  TrackedPose q = p;
  q.t += dt;
  q.q = Eigen::Quaterniond(Rot(axis, angle)) * p.q;
  return q;
}

double TranslationError(const TrackedPose& a, const TrackedPose& b) { return (a.t - b.t).norm(); }
double AngleError(const TrackedPose& a, const TrackedPose& b) { return a.q.angularDistance(b.q); }

// The scene moved rigidly about the box centre by (dt, axis, angle): the truth pose of the
// reference (taken before the move) in the moved scene.
TrackedPose Moved(const TrackedPose& truth, Scene& s, const Eigen::Vector3d& dt, const Eigen::Vector3d& axis,
                  double angle) {
  const Eigen::Matrix3d dr = Rot(axis, angle);
  TrackedPose p;
  p.q = Eigen::Quaterniond(dr) * truth.q;
  p.t = dr * (truth.t - s.t) + s.t + dt;
  s.r = dr * s.r;
  s.t += dt;
  return p;
}

}  // namespace

TEST_CASE("RefinePose: a noiseless box, started 6 mm and 3 deg off, is brought back within 0.01 mm and 0.01 deg") {
  auto [s, rng, ref] = RenderBox(1u, false);
  const RefinerConfig cfg;
  for (const Eigen::Vector3d& axis : {Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(1, 1, 1)}) {
    const TrackedPose start = Perturbed(ref.truth, Eigen::Vector3d(0.004, -0.003, 0.0035), axis, 3.0 * kDeg);
    REQUIRE(TranslationError(start, ref.truth) > 0.005);
    RefinerConfig five = cfg;
    five.iterations = 5;
    const Result<RefineResult> r = RefinePose(ref.points, {}, start, s.Frame(), five);
    REQUIRE(r.ok());
    INFO("axis " << axis.transpose() << ": " << 1e3 * TranslationError(r->pose, ref.truth) << " mm, "
                 << AngleError(r->pose, ref.truth) / kDeg << " deg, used " << r->used);
    CHECK(r->iterations >= 2);
    CHECK(r->used > ref.points.size() / 2);
    CHECK(TranslationError(r->pose, ref.truth) < 1e-5);
    CHECK(AngleError(r->pose, ref.truth) < 0.01 * kDeg);
  }
}

TEST_CASE("RefinePose: with Kinect noise a moved box is found within 0.6 mm and 0.4 deg from where it was") {
  // The reference and the frame have independent noise, as a tracker's target and a later frame.
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    Scene s = StartScene();
    Pcg32 rng(seed);
    s.Render(rng);
    const Reference ref = ReferenceOf(s);
    const TrackedPose truth = Moved(ref.truth, s, Eigen::Vector3d(0.003, 0.002, -0.002), Eigen::Vector3d(0.3, 1, 0.5), 2.0 * kDeg);
    s.Render(rng);
    const Result<RefineResult> r = RefinePose(ref.points, {}, ref.truth, s.Frame(), RefinerConfig{});
    REQUIRE(r.ok());
    INFO("seed " << seed << ": " << 1e3 * TranslationError(r->pose, truth) << " mm, " << AngleError(r->pose, truth) / kDeg
                 << " deg (start " << 1e3 * TranslationError(ref.truth, truth) << " mm, "
                 << AngleError(ref.truth, truth) / kDeg << " deg)");
    CHECK(TranslationError(r->pose, truth) < 0.0006);
    CHECK(AngleError(r->pose, truth) < 0.4 * kDeg);
  }
}

TEST_CASE("RefinePose: on a single plane the sliding it cannot see is left as started, the offset it can see is taken out") {
  // The wall alone (no box): a 10 x 10 cm patch of it as the reference, started 3 mm along x
  // (in the plane: unobservable) and 4 mm off it (along z: observable).
  Scene s = StartScene();
  s.show_box = false;
  s.noise = 0.0;
  Pcg32 rng(1u);
  s.Render(rng);
  std::vector<Eigen::Vector3f> pts;
  const Eigen::Vector3d c(0.0, 0.0, s.wall);
  for (int i = -5; i <= 5; ++i)
    for (int j = -5; j <= 5; ++j) pts.emplace_back(0.01f * i, 0.01f * j, 0.0f);
  TrackedPose truth;
  truth.t = c;
  const TrackedPose start = Perturbed(truth, Eigen::Vector3d(0.003, 0.0, 0.004), Eigen::Vector3d(0, 0, 1), 0.0);
  const Result<RefineResult> r = RefinePose(pts, {}, start, s.Frame(), RefinerConfig{});
  REQUIRE(r.ok());
  CHECK(r->used == pts.size());
  CHECK(std::abs(r->pose.t.z() - c.z()) < 0.0002);
  CHECK(std::abs(r->pose.t.x() - 0.003) < 0.0002);
  CHECK(std::abs(r->pose.t.y()) < 0.0002);
  CHECK(AngleError(r->pose, truth) < 0.05 * kDeg);
}

TEST_CASE("RefinePose: hand pixels and pixels outside the object mask are not associated") {
  auto [s, rng, ref] = RenderBox(1u, false);
  const TrackedPose start = Perturbed(ref.truth, Eigen::Vector3d(0.002, 0.002, 0.002), Eigen::Vector3d(0, 1, 0), 1.5 * kDeg);
  const Result<RefineResult> open = RefinePose(ref.points, {}, start, s.Frame(), RefinerConfig{});
  REQUIRE(open.ok());
  // A hand patch in front of the box's left half, marked in the mask.
  s.hand = true;
  s.hand_u0 = 0;
  s.hand_u1 = 160;
  s.hand_v0 = 0;
  s.hand_v1 = 240;
  s.Render(rng);
  const Result<RefineResult> covered = RefinePose(ref.points, {}, start, s.Frame(), RefinerConfig{});
  REQUIRE(covered.ok());
  CHECK(covered->used < open->used * 3 / 4);
  CHECK(covered->used >= kMinRefinePoints);
  CHECK(TranslationError(covered->pose, ref.truth) < 0.0005);
  CHECK(AngleError(covered->pose, ref.truth) < 0.3 * kDeg);
  // An object mask with no pixel set: nothing is associated, the pose is the start.
  const std::vector<std::uint8_t> empty_object(s.depth.size(), 0);
  DepthFrame f = s.Frame();
  f.object_mask = empty_object;
  const Result<RefineResult> none = RefinePose(ref.points, {}, start, f, RefinerConfig{});
  REQUIRE(none.ok());
  CHECK(none->used == 0);
  CHECK(none->iterations == 0);
  CHECK(none->pose.t == start.t);
}

TEST_CASE("RefinePose: a raw uint16 frame refines as its metres do") {
  auto [s, rng, ref] = RenderBox(4u, true);
  std::vector<std::uint16_t> raw(s.depth.size());
  for (std::size_t i = 0; i < raw.size(); ++i) raw[i] = static_cast<std::uint16_t>(std::lround(s.depth[i] * 1000.0f));
  // The metres exactly as the in-place read computes them (raw × (1 / scale)).
  for (std::size_t i = 0; i < raw.size(); ++i) s.depth[i] = static_cast<float>(raw[i]) * (1.0f / 1000.0f);
  const TrackedPose start = Perturbed(ref.truth, Eigen::Vector3d(0.002, 0.0, 0.001), Eigen::Vector3d(1, 0, 0), 1.0 * kDeg);
  const Result<RefineResult> metres = RefinePose(ref.points, {}, start, s.Frame(), RefinerConfig{});
  DepthFrame f = s.Frame();
  f.depth_m = {};
  f.depth_raw = raw;
  f.depth_scale = 1000.0f;
  const Result<RefineResult> in_place = RefinePose(ref.points, {}, start, f, RefinerConfig{});
  REQUIRE(metres.ok());
  REQUIRE(in_place.ok());
  CHECK(metres->used == in_place->used);
  CHECK(metres->pose.t == in_place->pose.t);
  CHECK(metres->pose.q.coeffs() == in_place->pose.q.coeffs());
}

TEST_CASE("RefinePose: too few points leave the pose; bad input is refused naming the field; no allocation") {
  auto [s, rng, ref] = RenderBox(1u, true);
  const std::vector<Eigen::Vector3f> few(ref.points.begin(), ref.points.begin() + 5);
  const TrackedPose start = Perturbed(ref.truth, Eigen::Vector3d(0.002, 0.0, 0.0), Eigen::Vector3d(0, 0, 1), 0.0);
  const Result<RefineResult> r = RefinePose(few, {}, start, s.Frame(), RefinerConfig{});
  REQUIRE(r.ok());
  CHECK(r->used <= 5);
  CHECK(r->iterations == 0);
  CHECK(r->pose.t == start.t);

  RefinerConfig bad;
  bad.iterations = 21;
  Result<RefineResult> e = RefinePose(ref.points, {}, start, s.Frame(), bad);
  REQUIRE(!e.ok());
  CHECK(std::strstr(e.status().message(), "iterations") != nullptr);
  bad = RefinerConfig{};
  bad.band_m = 0.0;
  e = RefinePose(ref.points, {}, start, s.Frame(), bad);
  REQUIRE(!e.ok());
  CHECK(std::strstr(e.status().message(), "band_m") != nullptr);
  bad = RefinerConfig{};
  bad.sigma_m = NAN;
  e = RefinePose(ref.points, {}, start, s.Frame(), bad);
  REQUIRE(!e.ok());
  CHECK(std::strstr(e.status().message(), "sigma_m") != nullptr);
  TrackedPose nan_start = start;
  nan_start.t.x() = NAN;
  e = RefinePose(ref.points, {}, nan_start, s.Frame(), RefinerConfig{});
  REQUIRE(!e.ok());
  CHECK(std::strstr(e.status().message(), "start") != nullptr);
  DepthFrame short_frame = s.Frame();
  short_frame.depth_m = short_frame.depth_m.first(10);
  e = RefinePose(ref.points, {}, start, short_frame, RefinerConfig{});
  REQUIRE(!e.ok());
  CHECK(std::strstr(e.status().message(), "depth has 10 pixels") != nullptr);

  const DepthFrame f = s.Frame();
  alloc::Scope scope;
  const Result<RefineResult> again = RefinePose(ref.points, {}, start, f, RefinerConfig{});
  CHECK(scope.allocations() == 0);
  CHECK(again.ok());
}

TEST_CASE("EstimateReferenceNormals: a box's face points get their face's normal (within 3 deg, 12 at worst), facing the camera") {
  auto [s, rng, ref] = RenderBox(1u, false);
  std::vector<Eigen::Vector3f> normals(ref.points.size());
  std::vector<std::uint32_t> order(ref.points.size());
  const Eigen::Vector3f camera = -ref.truth.t.cast<float>();  // the camera in the reference frame
  REQUIRE(EstimateReferenceNormals(ref.points, camera, order, normals).ok());
  // Each point's face from the box geometry: the axis where it lies on the box's surface.
  const Eigen::Matrix3d rt = s.r.transpose();
  std::size_t interior = 0, right = 0, near = 0;
  for (std::size_t i = 0; i < ref.points.size(); ++i) {
    const Eigen::Vector3d local = rt * (ref.points[i].cast<double>() + ref.truth.t - s.t);
    int axis = 0;
    for (int a = 1; a < 3; ++a)
      if (std::abs(std::abs(local[a]) - s.h[a]) < std::abs(std::abs(local[axis]) - s.h[axis])) axis = a;
    // Points within 2 cm of another face's plane sit at an edge: their 8 nearest (the filter's
    // stride subsample: rows of points ~1 cm apart) span two faces.
    bool at_edge = false;
    for (int a = 0; a < 3; ++a)
      if (a != axis && s.h[a] - std::abs(local[a]) < 0.02) at_edge = true;
    CHECK(normals[i].dot(ref.points[i] - camera) < 0.0f);
    if (at_edge) continue;
    ++interior;
    const Eigen::Vector3d face = s.r.col(axis) * (local[axis] > 0.0 ? 1.0 : -1.0);
    if (normals[i].cast<double>().dot(face) > std::cos(3.0 * kDeg)) ++right;
    if (normals[i].cast<double>().dot(face) > std::cos(12.0 * kDeg)) ++near;
  }
  REQUIRE(interior > 50);
  CHECK(near == interior);          // measured: all within 10.7 deg
  CHECK(right >= interior * 9 / 10);  // measured: 73 of 74 within 3 deg
  // Fewer than 3 points: no normal; short buffers: refused.
  const std::vector<Eigen::Vector3f> two(ref.points.begin(), ref.points.begin() + 2);
  REQUIRE(EstimateReferenceNormals(two, camera, order, normals).ok());
  CHECK(normals[0] == Eigen::Vector3f::Zero());
  CHECK(EstimateReferenceNormals(ref.points, camera, std::span<std::uint32_t>(order).first(3), normals).code() ==
        StatusCode::kInvalidArgument);
}

TEST_CASE("RefinePose: reference normals turned away from the camera associate nothing; a prior holds the start") {
  auto [s, rng, ref] = RenderBox(1u, false);
  std::vector<Eigen::Vector3f> normals(ref.points.size());
  std::vector<std::uint32_t> order(ref.points.size());
  REQUIRE(EstimateReferenceNormals(ref.points, -ref.truth.t.cast<float>(), order, normals).ok());
  const TrackedPose start = Perturbed(ref.truth, Eigen::Vector3d(0.003, -0.002, 0.002), Eigen::Vector3d(0, 1, 0), 2.0 * kDeg);
  const Result<RefineResult> with = RefinePose(ref.points, normals, start, s.Frame(), RefinerConfig{});
  REQUIRE(with.ok());
  CHECK(TranslationError(with->pose, ref.truth) < 1e-4);
  CHECK(AngleError(with->pose, ref.truth) < 0.05 * kDeg);
  std::vector<Eigen::Vector3f> away = normals;
  for (Eigen::Vector3f& n : away) n = -n;
  const Result<RefineResult> none = RefinePose(ref.points, away, start, s.Frame(), RefinerConfig{});
  REQUIRE(none.ok());
  CHECK(none->used == 0);
  CHECK(none->pose.t == start.t);
  // A prior far stronger than the frame (1 µm, 1 µrad) keeps the start; a zero one changes nothing.
  Eigen::Matrix<double, 6, 6> strong = Eigen::Matrix<double, 6, 6>::Identity() * 1e12;
  const Result<RefineResult> held = RefinePose(ref.points, normals, start, s.Frame(), RefinerConfig{}, &strong);
  REQUIRE(held.ok());
  CHECK(TranslationError(held->pose, start) < 2e-6);
  CHECK(AngleError(held->pose, start) < 2e-6);
  const Eigen::Matrix<double, 6, 6> zero = Eigen::Matrix<double, 6, 6>::Zero();
  const Result<RefineResult> free = RefinePose(ref.points, normals, start, s.Frame(), RefinerConfig{}, &zero);
  REQUIRE(free.ok());
  CHECK(TranslationError(free->pose, with->pose) < 1e-9);
  // Normals of another count, a non-finite prior: refused.
  CHECK(RefinePose(ref.points, std::span<const Eigen::Vector3f>(normals).first(4), start, s.Frame(), RefinerConfig{})
            .status()
            .code() == StatusCode::kInvalidArgument);
  Eigen::Matrix<double, 6, 6> bad = zero;
  bad(2, 2) = NAN;
  CHECK(std::strstr(RefinePose(ref.points, normals, start, s.Frame(), RefinerConfig{}, &bad).status().message(),
                    "prior") != nullptr);
}

}  // namespace gw
