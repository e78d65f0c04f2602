// Pipeline on an analytic scene: a tilted table and a sphere, ray-cast in this test, with a
// three-finger "hand" placed around the sphere by fixed URDF joints (camera_T_base = identity).
#include "app/pipeline.h"

#include <doctest/doctest.h>

#include <Eigen/Core>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "core/alloc_counter.h"

namespace gw {
namespace {

const Eigen::Vector3f kN = Eigen::Vector3f(0, -1, -0.6f).normalized();  // table normal, to camera
const Eigen::Vector3f kTable(0, 0.12f, 0.85f);                          // a point on the table
constexpr float kR = 0.04f;                                              // sphere radius
Eigen::Vector3f SphereCentre() { return kTable + kR * kN; }

std::string Xyz(const Eigen::Vector3f& p) {
  char b[96];
  std::snprintf(b, sizeof(b), "%.6f %.6f %.6f", p.x(), p.y(), p.z());
  return b;
}

std::string HandUrdf() {
  const Eigen::Vector3f c = SphereCentre();
  const Eigen::Vector3f e1 = kN.cross(Eigen::Vector3f::UnitX()).normalized();
  const Eigen::Vector3f e2 = kN.cross(e1).normalized();
  std::string s = "<robot name='probe'><link name='base'/><link name='palm'/><link name='wrist'/>";
  s += "<joint name='palm_fix' type='fixed'><parent link='base'/><child link='palm'/><origin xyz='" +
       Xyz(c + 0.07f * kN) + "'/></joint>";
  s += "<joint name='wrist' type='revolute'><parent link='base'/><child link='wrist'/>"
       "<axis xyz='0 0 1'/><limit lower='-1' upper='1' effort='1' velocity='1'/></joint>";
  const Eigen::Vector3f dirs[3] = {e1, -0.5f * e1 + 0.866f * e2, -0.5f * e1 - 0.866f * e2};
  for (int i = 0; i < 3; ++i) {
    const std::string n = "tip" + std::to_string(i);
    s += "<link name='" + n + "'/><joint name='" + n + "_fix' type='fixed'><parent link='palm'/><child link='" +
         n + "'/><origin xyz='" + Xyz(0.065f * dirs[i] - 0.07f * kN) + "'/></joint>";
  }
  return s + "</robot>";
}

struct Scene {
  Intrinsics k;
  std::vector<std::uint16_t> depth;
};

// The table and the sphere, the sphere moved by `offset` (camera frame, m) from SphereCentre().
Scene Render(const Eigen::Vector3f& offset = Eigen::Vector3f::Zero()) {
  Scene sc;
  sc.depth.assign(sc.k.width * sc.k.height, 0);
  const Eigen::Vector3f c = SphereCentre() + offset;
  for (int v = 0; v < sc.k.height; ++v) {
    for (int u = 0; u < sc.k.width; ++u) {
      const Eigen::Vector3f d((u - sc.k.cx) / sc.k.fx, (v - sc.k.cy) / sc.k.fy, 1.0f);
      float t = INFINITY;
      const float dn = d.dot(kN);
      if (std::fabs(dn) > 1e-6f) {
        const float tp = kTable.dot(kN) / dn;
        if (tp > 0) t = tp;
      }
      const float a = d.squaredNorm(), b = -2 * d.dot(c), cc = c.squaredNorm() - kR * kR;
      const float disc = b * b - 4 * a * cc;
      if (disc >= 0) {
        const float ts = (-b - std::sqrt(disc)) / (2 * a);
        if (ts > 0 && ts < t) t = ts;
      }
      if (std::isfinite(t) && t < 4.0f) sc.depth[v * sc.k.width + u] = static_cast<std::uint16_t>(std::lround(t * 1000.0f));
    }
  }
  return sc;
}

struct Fixture {
  HandModel model;
  PipelineConfig cfg;
  std::vector<std::byte> memory;
  Pipeline pipeline;
  std::size_t sized = 0;
  explicit Fixture(SegmenterKind kind = SegmenterKind::kEuclidean, bool tracker = false) {
    cfg.segmenter_kind = kind;
    cfg.tracking.enabled = tracker;
    REQUIRE(HandModel::Parse(HandUrdf(), model).ok());
    const std::string_view tips[] = {"tip0", "tip1", "tip2"};
    REQUIRE(model.SetKeyLinks(tips, "palm").ok());
    cfg.hand_filter.margin = 0.002f;  // the probe hand has no body: bones of bone_radius
    cfg.hand_filter.bone_radius = 0.004f;
    Arena sizing;
    REQUIRE(pipeline.Init(cfg, model, sizing).ok());
    sized = sizing.used();
    memory.resize(sizing.used() + Arena::kSlack);
    Arena arena(memory);
    REQUIRE(pipeline.Init(cfg, model, arena).ok());
  }
};

TEST_CASE("pipeline finds the sphere between the fingers and measures it") {
  Fixture f;
  Scene sc = Render();
  const float q[1] = {0.0f};
  FrameOutput out;
  FrameInput in{0, sc.depth, {}, q};
  REQUIRE(f.pipeline.Process(in, out).ok());
  INFO("stage status: " << out.stage_status.message());
  CHECK(out.measurements.object_found);
  CHECK(out.table_found);
  CHECK(out.workspace.min_tip_palm == doctest::Approx(std::hypot(0.065f, 0.07f)).scale(0).epsilon(1e-3));
  // Every object point lies on the sphere (depth quantised to 1 mm, voxel centroids ~1 mm).
  REQUIRE(out.counts.object > 100);
  const Eigen::Vector3f c = SphereCentre();
  for (const Point& p : f.pipeline.object_points()) CHECK(std::fabs((p.p - c).norm() - kR) < 0.003f);
  // The visible cap is less than the ball, more than a quarter of it.
  const double ball = 4.0 / 3.0 * M_PI * kR * kR * kR;
  CHECK(out.measurements.object_volume < ball);
  CHECK(out.measurements.object_volume > 0.15 * ball);
  // The hand hull (palm + 3 tips: a tetrahedron) contains part of the object.
  CHECK(out.measurements.hand_volume > 0.0);
  CHECK(out.measurements.intersection_volume > 0.0);
  CHECK(out.measurements.intersection_volume <= out.measurements.object_volume + 1e-12);
  // Noise-free sphere: curvature ≈ r²/(24R²) on the interior of the cap (0.016 at the default
  // r = 2.5 cm). (Relative check by hand: doctest's Approx adds an absolute 1.0 scale.) Edge
  // points of the cap have one-sided neighbourhoods and read higher, so allow a factor of 2 on
  // the mean.
  const double r = f.pipeline.config().curvature.radius;
  const double expect = r * r / (24 * kR * kR);
  CHECK(out.curvature_mean > 0.5 * expect);
  CHECK(out.curvature_mean < 2.0 * expect);
}

TEST_CASE("pipeline with segmenter.kind supervoxel: the same sphere, supervoxel counts out, 0 allocations") {
  Fixture e;
  Fixture f(SegmenterKind::kSupervoxel);
  CHECK(f.sized > e.sized);  // the supervoxel backend's memory only when selected
  Scene sc = Render();
  const float q[1] = {0.0f};
  FrameOutput out, ref;
  FrameInput in{0, sc.depth, {}, q};
  REQUIRE(e.pipeline.Process(in, ref).ok());
  CHECK(ref.supervoxels == 0);
  REQUIRE(f.pipeline.Process(in, out).ok());
  INFO("stage status: " << out.stage_status.message());
  CHECK(out.measurements.object_found);
  CHECK(out.supervoxels > 5);
  CHECK(out.object_supervoxels >= 1);
  CHECK(out.object_supervoxels <= out.supervoxels);
  const Eigen::Vector3f c = SphereCentre();
  REQUIRE(out.counts.object > 100);
  for (const Point& p : f.pipeline.object_points()) CHECK(std::fabs((p.p - c).norm() - kR) < 0.003f);
  // The sphere alone is one connected surface: both backends give nearly the same P^O.
  CHECK(out.counts.object <= ref.counts.object + ref.counts.object / 20);
  CHECK(out.counts.object >= ref.counts.object - ref.counts.object / 20);
  alloc::Scope scope;
  for (std::uint32_t i = 1; i <= 20; ++i) {
    in.frame = i;
    REQUIRE(f.pipeline.Process(in, out).ok());
  }
  CHECK(scope.allocations() == 0);
}

TEST_CASE("pipeline with tracker.enabled: the target is the first P^O, then the pose follows the sphere; 0 allocations") {
  Fixture off;
  Fixture f(SegmenterKind::kEuclidean, true);
  CHECK(f.sized > off.sized);  // the filter's memory only when enabled
  const float q[1] = {0.0f};
  FrameOutput out;
  Scene sc = Render();
  FrameInput in{0, sc.depth, {}, q};
  REQUIRE(f.pipeline.Process(in, out).ok());
  CHECK_FALSE(out.tracker_on);  // this frame set the target
  Eigen::Vector3f centroid = Eigen::Vector3f::Zero();
  for (const Point& p : f.pipeline.object_points()) centroid += p.p;
  centroid /= static_cast<float>(f.pipeline.object_points().size());
  // The sphere slides 1 mm per frame along x and 0.5 mm along y (camera frame), 12 frames; the
  // reference's origin is the first P^O's centroid, so the pose is that centroid moved with it.
  std::vector<Scene> moved;
  for (int i = 1; i <= 12; ++i) moved.push_back(Render(Eigen::Vector3f(0.001f * static_cast<float>(i), 0.0005f * static_cast<float>(i), 0.0f)));
  alloc::Scope scope;
  for (std::uint32_t i = 1; i <= 12; ++i) {
    const Eigen::Vector3f offset(0.001f * static_cast<float>(i), 0.0005f * static_cast<float>(i), 0.0f);
    in = FrameInput{i, moved[i - 1].depth, {}, q};
    REQUIRE(f.pipeline.Process(in, out).ok());
    REQUIRE(out.tracker_on);
    CHECK(out.tracker.particles >= f.cfg.tracking.min_particles);
    CHECK(out.tracker.particles <= f.cfg.tracking.max_particles);
    CHECK_FALSE(out.tracker.lost);
    // 3.5 mm: the depth is quantised to 1 mm here, and with the paper's target rule on each
    // replacement keeps that frame's error (pose_particle_filter.h states the drift).
    const Eigen::Vector3f expected = centroid + offset;
    CHECK((out.tracker.pose.t.cast<float>() - expected).norm() < 0.0035f);
  }
  CHECK(scope.allocations() == 0);
  CHECK(out.tracker.inlier_fraction > 0.9);
  // Without the sphere (an empty scene) the likelihood collapses: lost after tracker.lost_frames.
  std::vector<std::uint16_t> empty(sc.depth.size(), 0);
  bool lost = false;
  for (std::uint32_t i = 13; i < 13 + f.cfg.tracking.lost_frames + 2 && !lost; ++i) {
    in = FrameInput{i, empty, {}, q};
    REQUIRE(f.pipeline.Process(in, out).ok());
    lost = out.tracker_on && out.tracker.lost;
  }
  CHECK(lost);
  // Recovery: the next frame with an object sets a new target.
  sc = Render();
  in = FrameInput{40, sc.depth, {}, q};
  REQUIRE(f.pipeline.Process(in, out).ok());
  in.frame = 41;
  REQUIRE(f.pipeline.Process(in, out).ok());
  CHECK(out.tracker_on);
  CHECK_FALSE(out.tracker.lost);
}

TEST_CASE("pipeline: 1000 steady-state frames allocate nothing") {
  Fixture f;
  Scene sc = Render();
  const float q[1] = {0.1f};
  FrameOutput out;
  FrameInput in{0, sc.depth, {}, q};
  REQUIRE(f.pipeline.Process(in, out).ok());
  Eigen::internal::set_is_malloc_allowed(false);
  alloc::Scope scope;
  for (std::uint32_t i = 1; i <= 1000; ++i) {
    in.frame = i;
    if (!f.pipeline.Process(in, out).ok()) break;
  }
  const auto n = scope.allocations();
  Eigen::internal::set_is_malloc_allowed(true);
  CHECK(n == 0);
  CHECK(out.measurements.frame == 1000);
  CHECK(out.measurements.object_found);
  CHECK(out.events.empty());  // a motionless scene: no deformation, no contact loss
}

TEST_CASE("pipeline rejects frames that do not match the configuration") {
  Fixture f;
  Scene sc = Render();
  FrameOutput out;
  const float q[2] = {0, 0};
  CHECK(f.pipeline.Process(FrameInput{0, sc.depth, {}, std::span(q, 2)}, out).code() == StatusCode::kInvalidArgument);
  CHECK(f.pipeline.Process(FrameInput{0, std::span(sc.depth).first(10), {}, std::span(q, 1)}, out).code() == StatusCode::kInvalidArgument);
  std::vector<std::uint8_t> rgb(7);
  CHECK(f.pipeline.Process(FrameInput{0, sc.depth, rgb, std::span(q, 1)}, out).code() == StatusCode::kInvalidArgument);
  Pipeline fresh;
  CHECK(fresh.Process(FrameInput{0, sc.depth, {}, std::span(q, 1)}, out).code() == StatusCode::kFailedPrecondition);
}

TEST_CASE("pipeline: a too-small arena or a bad config fails cleanly") {
  Fixture f;
  std::vector<std::byte> small(f.sized / 2);
  Arena arena(small);
  Pipeline p;
  CHECK(p.Init(f.cfg, f.model, arena).code() == StatusCode::kResourceExhausted);
  PipelineConfig bad = f.cfg;
  bad.curvature.radius = -1;
  Arena sizing;
  CHECK(p.Init(bad, f.model, sizing).code() == StatusCode::kInvalidArgument);
  PipelineConfig bad_indent = f.cfg;
  bad_indent.contact.indent_depth = -0.001f;
  const Status s = ValidatePipelineConfig(bad_indent);
  CHECK(s.code() == StatusCode::kInvalidArgument);
  CHECK(std::string(s.message()).find("contact.indent_depth") != std::string::npos);
  PipelineConfig bad_plate = f.cfg;
  bad_plate.plate.threshold = 0.1f;
  const Status sp = ValidatePipelineConfig(bad_plate);
  CHECK(sp.code() == StatusCode::kInvalidArgument);
  CHECK(std::string(sp.message()).find("plate.bend") != std::string::npos);
}

}  // namespace
}  // namespace gw
