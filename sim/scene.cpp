#include "sim/scene.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace gw::sim {
namespace {

constexpr float kDegToRad = std::numbers::pi_v<float> / 180.0f;

// Conservative pixel rectangle of a camera-frame sphere (corners of its bounding box).
ScreenRect Project(const Sphere& s, const Intrinsics& k) {
  ScreenRect r;
  const int w = k.width, h = k.height;
  if (s.c.z() + s.r <= 1e-3f) return r;  // behind the camera
  if (s.c.z() - s.r <= 1e-3f) return ScreenRect{0, w - 1, 0, h - 1};
  float umin = 1e30f, umax = -1e30f, vmin = 1e30f, vmax = -1e30f;
  for (int i = 0; i < 8; ++i) {
    const float x = s.c.x() + ((i & 1) ? s.r : -s.r);
    const float y = s.c.y() + ((i & 2) ? s.r : -s.r);
    const float z = s.c.z() + ((i & 4) ? s.r : -s.r);
    const float u = k.fx * x / z + k.cx, v = k.fy * y / z + k.cy;
    umin = std::min(umin, u);
    umax = std::max(umax, u);
    vmin = std::min(vmin, v);
    vmax = std::max(vmax, v);
  }
  r.u0 = std::max(0, static_cast<int>(std::floor(umin)) - 1);
  r.u1 = std::min(w - 1, static_cast<int>(std::ceil(umax)) + 1);
  r.v0 = std::max(0, static_cast<int>(std::floor(vmin)) - 1);
  r.v1 = std::min(h - 1, static_cast<int>(std::ceil(vmax)) + 1);
  return r;
}

std::uint8_t Shade(std::uint8_t c, float lambert) {
  const float v = static_cast<float>(c) * (0.35f + 0.65f * std::clamp(lambert, 0.0f, 1.0f));
  return static_cast<std::uint8_t>(std::min(v + 0.5f, 255.0f));  // v >= 0: truncation rounds
}

}  // namespace

void FrameBuffers::Resize(int w, int h) {
  width = w;
  height = h;
  const std::size_t n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  depth.resize(n);
  rgb.resize(3 * n);
  ideal_depth.resize(n);
  cos_incidence.resize(n);
  label.resize(n);
}

Status Scene::Init(const SceneConfig& cfg) {
  if (cfg.width <= 0 || cfg.height <= 0 || cfg.width > 4096 || cfg.height > 4096) {
    return InvalidArgument("render size %dx%d out of range", cfg.width, cfg.height);
  }
  if (!(cfg.fps > 0.0f) || !(cfg.camera_distance > 0.1f) || !(cfg.depth_scale > 0.0f)) {
    return InvalidArgument("fps, camera_distance (> 0.1 m) and depth_scale must be positive");
  }
  if (!(cfg.focal >= 50.0f && cfg.focal <= 5000.0f)) {
    return InvalidArgument("focal length %g px not in 50..5000", static_cast<double>(cfg.focal));
  }
  if (!(std::fabs(cfg.principal_offset_u) < 320.0f) || !(std::fabs(cfg.principal_offset_v) < 240.0f)) {
    return InvalidArgument("principal offset (%g, %g) px leaves the 640x480 image",
                           static_cast<double>(cfg.principal_offset_u), static_cast<double>(cfg.principal_offset_v));
  }
  if (!(cfg.object_scale >= 0.1f && cfg.object_scale <= 10.0f)) {
    return InvalidArgument("object scale %g not in 0.1..10", static_cast<double>(cfg.object_scale));
  }
  cfg_ = cfg;
  Intrinsics k;  // 640x480: the defaults (525, 319.5, 239.5) for the default config, exactly
  k.fx = k.fy = cfg.focal;
  k.cx += cfg.principal_offset_u;
  k.cy += cfg.principal_offset_v;
  const Camera full = [&] {
    const float el = cfg.camera_elevation_deg * kDegToRad;
    const float az = cfg.camera_azimuth_deg * kDegToRad;
    const Eigen::Vector3f target(0.0f, 0.0f, cfg.target_height);
    // Azimuth 0: camera on the -y side; positive azimuth turns it counter-clockwise (from above).
    const Eigen::Vector3f back(std::sin(az), -std::cos(az), 0.0f);
    const Eigen::Vector3f eye = target + cfg.camera_distance * (std::cos(el) * back +
                                                               std::sin(el) * Eigen::Vector3f::UnitZ());
    const Eigen::Vector3f right(std::cos(az), std::sin(az), 0.0f);
    return Camera::LookAt(eye, target, right, k);
  }();
  camera_ = full.Resized(cfg.width, cfg.height);
  camera_T_world_ = camera_.camera_T_world();

  const Eigen::Matrix3f r = camera_T_world_.linear();
  table_.half = Eigen::Vector3f(0.6f, 0.45f, 0.02f);
  table_.pose = camera_T_world_ * Eigen::Translation3f(0.0f, 0.15f, -0.02f);
  table_.colour = Rgb{140, 120, 100};
  auto plane = [&](const Eigen::Vector3f& n_world, const Eigen::Vector3f& p_world, Rgb c) {
    Plane p;
    p.n = r * n_world;
    p.offset = p.n.dot(camera_T_world_ * p_world);
    p.colour = c;
    return p;
  };
  floor_ = plane(Eigen::Vector3f::UnitZ(), Eigen::Vector3f(0.0f, 0.0f, -0.75f), Rgb{95, 95, 100});
  wall_ = plane(Eigen::Vector3f::UnitY(), Eigen::Vector3f(0.0f, 1.6f, 0.0f), Rgb{200, 200, 190});

  object_ = DeformableObject(cfg.object, cfg.seed, cfg.object_scale);
  SetObjectPose(Eigen::Isometry3f::Identity());

  KinectNoiseConfig nc = cfg.noise_config;
  nc.enabled = cfg.noise;
  nc.depth_scale = cfg.depth_scale;
  noise_ = KinectNoise(nc);
  return Status::Ok();
}

void Scene::SetObjectPose(const Eigen::Isometry3f& world_T_object) {
  world_T_object_ = world_T_object;
  object_.SetPose(camera_T_world_ * world_T_object);
}

Status Scene::Render(float t_seconds, std::span<const Capsule> hand,
                     std::span<const SurfaceContact> contacts, FrameBuffers& out) {
  const long frame = std::lround(static_cast<double>(t_seconds) * cfg_.fps);
  return RenderFrame(static_cast<std::uint32_t>(std::max(0L, frame)), hand, contacts, out);
}

Status Scene::RenderFrame(std::uint32_t frame, std::span<const Capsule> hand,
                          std::span<const SurfaceContact> contacts, FrameBuffers& out) {
  GW_RETURN_IF_ERROR(object_.SetContacts(contacts));
  const Intrinsics& k = camera_.k;
  const int w = k.width, h = k.height;
  out.Resize(w, h);

  const ScreenRect obj_rect = Project(object_.Bound(), k);
  hand_rects_.resize(hand.size());
  std::vector<ScreenRect>& hand_rects = hand_rects_;
  for (std::size_t i = 0; i < hand.size(); ++i) hand_rects[i] = Project(Bound(hand[i]), k);

  for (int v = 0; v < h; ++v) {
    row_active_.clear();
    for (std::size_t i = 0; i < hand.size(); ++i) {
      if (v >= hand_rects[i].v0 && v <= hand_rects[i].v1) row_active_.push_back(static_cast<int>(i));
    }
    const bool obj_row = v >= obj_rect.v0 && v <= obj_rect.v1;
    for (int u = 0; u < w; ++u) {
      const Ray ray = camera_.PixelRayCamera(static_cast<float>(u), static_cast<float>(v));
      Hit hit;
      PixelLabel label = PixelLabel::kNone;
      if (Intersect(ray, table_, 0.0f, hit)) label = PixelLabel::kTable;
      if (cfg_.background) {
        if (Intersect(ray, floor_, 0.0f, hit)) label = PixelLabel::kBackground;
        if (Intersect(ray, wall_, 0.0f, hit)) label = PixelLabel::kBackground;
      }
      if (obj_row && u >= obj_rect.u0 && u <= obj_rect.u1 && object_.Intersect(ray, 0.0f, hit)) {
        label = PixelLabel::kObject;
      }
      for (int i : row_active_) {
        const ScreenRect& r = hand_rects[static_cast<std::size_t>(i)];
        if (u < r.u0 || u > r.u1) continue;
        if (Intersect(ray, hand[static_cast<std::size_t>(i)], 0.0f, hit)) label = PixelLabel::kHand;
      }
      const std::size_t idx = static_cast<std::size_t>(v) * w + u;
      out.label[idx] = static_cast<std::uint8_t>(label);
      if (label == PixelLabel::kNone) {
        out.ideal_depth[idx] = 0.0f;
        out.cos_incidence[idx] = 0.0f;
        out.rgb[3 * idx] = out.rgb[3 * idx + 1] = out.rgb[3 * idx + 2] = 0;
        continue;
      }
      const float c = std::fabs(hit.n.dot(ray.d)) / ray.d.norm();
      out.ideal_depth[idx] = hit.t;  // d.z = 1: t is the depth
      out.cos_incidence[idx] = c;
      out.rgb[3 * idx] = Shade(hit.colour.r, c);
      out.rgb[3 * idx + 1] = Shade(hit.colour.g, c);
      out.rgb[3 * idx + 2] = Shade(hit.colour.b, c);
    }
  }
  return noise_.Apply(out.ideal_depth, out.cos_incidence, k, cfg_.seed, frame, out.depth);
}

}  // namespace gw::sim
