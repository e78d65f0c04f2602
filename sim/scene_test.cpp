#include "sim/scene.h"

#include <doctest/doctest.h>

#include <Eigen/Core>
#include <cmath>
#include <vector>

#include "core/alloc_counter.h"

namespace gw::sim {
namespace {

SceneConfig Small(ObjectKind kind, bool noise) {
  SceneConfig c;
  c.object = kind;
  c.noise = noise;
  c.width = 160;
  c.height = 120;
  return c;
}

}  // namespace

TEST_CASE("camera: look-at frame, projection of the target, resized intrinsics") {
  const Camera c = Camera::LookAt(Eigen::Vector3f(0, -0.6f, 0.5f), Eigen::Vector3f(0, 0, 0.04f),
                                  Eigen::Vector3f::UnitX());
  const Eigen::Matrix3f r = c.world_T_camera.linear();
  CHECK((r.transpose() * r - Eigen::Matrix3f::Identity()).norm() < 1e-5f);
  CHECK(r.determinant() == doctest::Approx(1.0f));
  CHECK(r.col(0).x() == doctest::Approx(1.0f));  // image x = world x
  CHECK(r.col(1).z() < 0.0f);                     // image y points down
  float u = 0.0f, v = 0.0f;
  REQUIRE(c.Project(c.camera_T_world() * Eigen::Vector3f(0, 0, 0.04f), &u, &v));
  CHECK(u == doctest::Approx(319.5f));
  CHECK(v == doctest::Approx(239.5f));
  const Camera s = c.Resized(160, 120);
  CHECK(s.k.fx == doctest::Approx(131.25f));
  CHECK(s.k.cx == doctest::Approx(79.5f));
  CHECK(s.k.cy == doctest::Approx(59.5f));
  // A pixel ray's parameter is the depth.
  const Ray ray = c.PixelRayWorld(100.0f, 50.0f);
  const Eigen::Vector3f p = c.camera_T_world() * (ray.o + 0.7f * ray.d);
  CHECK(p.z() == doctest::Approx(0.7f));
  REQUIRE(c.Project(p, &u, &v));
  CHECK(u == doctest::Approx(100.0f));
  CHECK(v == doctest::Approx(50.0f));
}

TEST_CASE("ideal render of the table plane: exact depth per pixel (within the depth scale)") {
  Scene scene;
  SceneConfig cfg = Small(ObjectKind::kBrick, false);
  cfg.background = false;
  REQUIRE(scene.Init(cfg).ok());
  FrameBuffers fb;
  REQUIRE(scene.RenderFrame(0, {}, {}, fb).ok());
  const Camera& cam = scene.camera();
  const Eigen::Vector3f eye = cam.world_T_camera.translation();
  int table = 0, none = 0, object = 0;
  for (int v = 0; v < fb.height; ++v) {
    for (int u = 0; u < fb.width; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * fb.width + u;
      const auto label = static_cast<PixelLabel>(fb.label[i]);
      if (label == PixelLabel::kNone) {
        ++none;
        CHECK(fb.depth[i] == 0);
        continue;
      }
      if (label == PixelLabel::kObject) ++object;
      if (label != PixelLabel::kTable) continue;
      const Ray r = cam.PixelRayWorld(static_cast<float>(u), static_cast<float>(v));
      const double t = -static_cast<double>(eye.z()) / r.d.z();  // table top: world z = 0
      const Eigen::Vector3f p = eye + static_cast<float>(t) * r.d;
      if (std::fabs(p.x()) > 0.59f || p.y() < -0.29f || p.y() > 0.59f) continue;  // slab edges
      ++table;
      CHECK(fb.ideal_depth[i] == doctest::Approx(t).epsilon(1e-5));
      CHECK(std::abs(static_cast<int>(fb.depth[i]) - static_cast<int>(std::lround(t * 5000.0))) <= 1);
    }
  }
  CHECK(table > 5000);
  CHECK(none > 0);  // above the table, nothing (no wall) is hit
  CHECK(object > 20);
}

TEST_CASE("projector shadow of a box on the table falls on its -x (image left) side") {
  Scene scene;
  SceneConfig cfg = Small(ObjectKind::kBrick, true);
  cfg.width = 320;
  cfg.height = 240;
  cfg.noise_config.axial = cfg.noise_config.quantize = cfg.noise_config.veils = false;
  cfg.noise_config.dropout = 0.0f;
  cfg.noise_config.grazing_deg = 90.0f;
  REQUIRE(scene.Init(cfg).ok());
  FrameBuffers fb;
  REQUIRE(scene.RenderFrame(0, {}, {}, fb).ok());
  int left = 0, right = 0, rows = 0;
  for (int v = 0; v < fb.height; ++v) {
    int u0 = -1, u1 = -1;
    for (int u = 0; u < fb.width; ++u) {
      if (fb.label[static_cast<std::size_t>(v) * fb.width + u] == static_cast<std::uint8_t>(PixelLabel::kObject)) {
        if (u0 < 0) u0 = u;
        u1 = u;
      }
    }
    if (u0 < 0) continue;
    ++rows;
    for (int u = 0; u < fb.width; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * fb.width + u;
      if (fb.label[i] == static_cast<std::uint8_t>(PixelLabel::kTable) && fb.depth[i] == 0) {
        if (u < u0) ++left;
        if (u > u1) ++right;
      }
    }
  }
  CHECK(rows > 20);
  CHECK(left > rows);  // at least a pixel per row
  CHECK(right == 0);
  // Projector moved to -x: the shadow moves to the right.
  cfg.noise_config.baseline = -0.075f;
  REQUIRE(scene.Init(cfg).ok());
  REQUIRE(scene.RenderFrame(0, {}, {}, fb).ok());
  int left2 = 0, right2 = 0;
  for (int v = 0; v < fb.height; ++v) {
    int u0 = -1, u1 = -1;
    for (int u = 0; u < fb.width; ++u) {
      if (fb.label[static_cast<std::size_t>(v) * fb.width + u] == static_cast<std::uint8_t>(PixelLabel::kObject)) {
        if (u0 < 0) u0 = u;
        u1 = u;
      }
    }
    if (u0 < 0) continue;
    for (int u = 0; u < fb.width; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * fb.width + u;
      if (fb.label[i] == static_cast<std::uint8_t>(PixelLabel::kTable) && fb.depth[i] == 0) {
        if (u < u0) ++left2;
        if (u > u1) ++right2;
      }
    }
  }
  CHECK(left2 == 0);
  CHECK(right2 > rows);
}

TEST_CASE("hand capsules occlude, contacts dent the object, rendering is deterministic") {
  Scene a, b, c;
  SceneConfig cfg = Small(ObjectKind::kSponge, true);
  REQUIRE(a.Init(cfg).ok());
  REQUIRE(b.Init(cfg).ok());
  cfg.seed = 2;
  REQUIRE(c.Init(cfg).ok());
  // A capsule between the camera and the sponge's front face.
  const Eigen::Isometry3f cw = a.camera_T_world();
  Capsule cap;
  cap.a = cw * Eigen::Vector3f(-0.03f, -0.1f, 0.02f);
  cap.b = cw * Eigen::Vector3f(0.03f, -0.1f, 0.02f);
  cap.r = 0.01f;
  const std::vector<Capsule> hand = {cap};
  FrameBuffers fa, fb, fc, fd;
  REQUIRE(a.Render(1.0f, hand, {}, fa).ok());
  REQUIRE(b.Render(1.0f, hand, {}, fb).ok());
  REQUIRE(c.Render(1.0f, hand, {}, fc).ok());
  REQUIRE(a.Render(1.0f + 1.0f / 30.0f, hand, {}, fd).ok());
  CHECK(fa.depth == fb.depth);
  CHECK(fa.rgb == fb.rgb);
  CHECK(fa.depth != fc.depth);  // other seed
  CHECK(fa.depth != fd.depth);  // next frame: other noise
  CHECK(fa.rgb == fd.rgb);      // colour is noise-free
  int hand_px = 0, obj_px = 0;
  for (std::uint8_t l : fa.label) {
    hand_px += l == static_cast<std::uint8_t>(PixelLabel::kHand);
    obj_px += l == static_cast<std::uint8_t>(PixelLabel::kObject);
  }
  CHECK(hand_px > 10);
  CHECK(obj_px > 50);
  // A fingertip pressing the front face 1 cm deep: the ideal depth there grows.
  SurfaceContact contact;
  const Eigen::Vector3f tip_world(0.0f, -0.035f - 0.002f, 0.02f);
  REQUIRE(a.object().Probe(cw * tip_world, 0.012f, &contact));
  FrameBuffers fe, ff;
  REQUIRE(a.RenderFrame(0, {}, {}, fe).ok());
  REQUIRE(a.RenderFrame(0, {}, std::span<const SurfaceContact>(&contact, 1), ff).ok());
  float u = 0.0f, v = 0.0f;
  REQUIRE(a.camera().Project(cw * Eigen::Vector3f(0, -0.035f, 0.02f), &u, &v));
  const std::size_t i = static_cast<std::size_t>(std::lround(v)) * fe.width + static_cast<std::size_t>(std::lround(u));
  CHECK(fe.label[i] == static_cast<std::uint8_t>(PixelLabel::kObject));
  CHECK(ff.ideal_depth[i] - fe.ideal_depth[i] > 0.005f);
  CHECK(a.object().MaxDisplacement() == doctest::Approx(0.01f).epsilon(0.05));
}

TEST_CASE("steady-state Render into sized buffers makes no allocation") {
  Scene s;
  REQUIRE(s.Init(Small(ObjectKind::kGlass, true)).ok());
  Capsule cap;
  cap.a = Eigen::Vector3f(0, 0, 0.6f);
  cap.b = Eigen::Vector3f(0.05f, 0, 0.6f);
  const std::vector<Capsule> hand(5, cap);
  FrameBuffers fb;
  REQUIRE(s.RenderFrame(0, hand, {}, fb).ok());  // sizes everything
  Eigen::internal::set_is_malloc_allowed(false);
  gw::alloc::Scope scope;
  const Status st = s.RenderFrame(1, hand, {}, fb);
  const auto allocations = scope.allocations();
  Eigen::internal::set_is_malloc_allowed(true);
  CHECK(st.ok());
  CHECK(allocations == 0);
}

TEST_CASE("focal length and principal offset: the target projects to the shifted principal point") {
  Scene def;
  REQUIRE(def.Init(SceneConfig{}).ok());
  CHECK(def.camera().k.fx == 525.0f);  // the defaults, exactly
  CHECK(def.camera().k.fy == 525.0f);
  CHECK(def.camera().k.cx == 319.5f);
  CHECK(def.camera().k.cy == 239.5f);
  for (float az : {0.0f, 75.0f, -140.0f}) {
    SceneConfig c;
    c.focal = 580.0f;
    c.principal_offset_u = 17.0f;
    c.principal_offset_v = -12.0f;
    c.camera_distance = 0.55f;
    c.camera_elevation_deg = 65.0f;
    c.camera_azimuth_deg = az;
    Scene s;
    REQUIRE(s.Init(c).ok());
    const Intrinsics& k = s.camera().k;
    CHECK(k.fx == 580.0f);
    CHECK(k.fy == 580.0f);
    CHECK(k.cx == doctest::Approx(336.5f));
    CHECK(k.cy == doctest::Approx(227.5f));
    // The camera looks at the target: it projects to (cx, cy) and lies 0.55 m ahead.
    const Eigen::Vector3f t = s.camera_T_world() * Eigen::Vector3f(0, 0, c.target_height);
    float u = 0.0f, v = 0.0f;
    REQUIRE(s.camera().Project(t, &u, &v));
    CHECK(u == doctest::Approx(336.5f));
    CHECK(v == doctest::Approx(227.5f));
    CHECK(t.norm() == doctest::Approx(0.55f));
    // Elevation: the view direction is 65 deg below the horizontal.
    const Eigen::Vector3f z_world = s.camera().world_T_camera.linear().col(2);
    CHECK(std::asin(-z_world.z()) == doctest::Approx(65.0f * 3.14159265f / 180.0f));
    // A point 10 cm to the world's right at the target's depth moves the image by f * 0.1 / z.
    SceneConfig small = c;
    small.width = 160;
    small.height = 120;
    Scene q;
    REQUIRE(q.Init(small).ok());
    CHECK(q.camera().k.fx == doctest::Approx(145.0f));
    CHECK(q.camera().k.cx == doctest::Approx((336.5f + 0.5f) / 4.0f - 0.5f));
  }
  SceneConfig scaled;
  scaled.object = ObjectKind::kCan;
  scaled.object_scale = 1.2f;
  Scene s;
  REQUIRE(s.Init(scaled).ok());
  CHECK(s.object().LocalBox().max().z() == doctest::Approx(1.2f * 0.115f));
}

TEST_CASE("scene config errors") {
  Scene s;
  SceneConfig c;
  c.width = 0;
  CHECK(s.Init(c).code() == StatusCode::kInvalidArgument);
  c = SceneConfig{};
  c.fps = 0.0f;
  CHECK(s.Init(c).code() == StatusCode::kInvalidArgument);
  c = SceneConfig{};
  c.focal = 0.0f;
  CHECK(s.Init(c).code() == StatusCode::kInvalidArgument);
  c = SceneConfig{};
  c.principal_offset_u = 400.0f;
  CHECK(s.Init(c).code() == StatusCode::kInvalidArgument);
  c = SceneConfig{};
  c.object_scale = 0.0f;
  CHECK(s.Init(c).code() == StatusCode::kInvalidArgument);
  c = SceneConfig{};
  c.object_scale = std::nanf("");
  CHECK(s.Init(c).code() == StatusCode::kInvalidArgument);
}

}  // namespace gw::sim
