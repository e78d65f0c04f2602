#pragma once
/// \file
/// Scene: a static Kinect-like camera looking down at a table with one deformable object and a
/// robot hand (capsules), rendered by ray casting into depth (uint16, depth_scale units per
/// metre) and RGB (8-bit x 3), plus the ideal depth and per-pixel labels as ground truth.
///
/// World frame: table top at z = 0, z up; the object's footprint is centred at the origin.
/// The camera sits `camera_distance` from the object's centre (a point `target_height` above
/// the table), `camera_elevation_deg` above the horizontal, on the -y side (azimuth 0) looking
/// at it with image x = world +x (Mateo et al. 2016, Fig. 2: 0.6-1.0 m, 30-45 deg down).
/// Background: a 1.2 x 0.9 m table slab (grey-brown), a floor 0.75 m below and a back wall.
/// Hand capsules and fingertip probes are given in the CAMERA frame (what ForwardKinematics
/// returns with camera_T_base). Shading: Lambert with the light at the camera.
/// Memory: FrameBuffers are std::vectors sized by Render; scratch lists grow on first use, so
/// a steady-state Render into an already sized FrameBuffers allocates nothing.
/// Complexity O(pixels x (background + primitives overlapping the pixel's row range)).

#include <cstdint>
#include <span>
#include <vector>

#include "core/status.h"
#include "sim/camera.h"
#include "sim/kinect_noise.h"
#include "sim/objects.h"
#include "sim/primitives.h"

namespace gw::sim {

enum class PixelLabel : std::uint8_t { kNone = 0, kBackground = 1, kTable = 2, kObject = 3, kHand = 4 };

struct FrameBuffers {
  int width = 0, height = 0;
  std::vector<std::uint16_t> depth;   ///< raw, depth_scale units per metre; 0 = no reading
  std::vector<std::uint8_t> rgb;      ///< 3 bytes per pixel, row-major
  std::vector<float> ideal_depth;     ///< metres, before noise (0 = nothing hit)
  std::vector<float> cos_incidence;   ///< |cos| between view ray and surface normal
  std::vector<std::uint8_t> label;    ///< PixelLabel per pixel (nearest surface)
  void Resize(int w, int h);
};

struct SceneConfig {
  ObjectKind object = ObjectKind::kSponge;
  int grasp = 0;               ///< grasp variant 0..2 (hand pose offsets, used by the sequence)
  std::uint32_t seed = 1;      ///< noise and the glass's buckling phases
  bool noise = true;           ///< false: ideal depth (rounded to the depth scale only)
  int frames = 250;
  float fps = 30.0f;
  int width = 640, height = 480;  ///< render size; intrinsics scale from their 640x480 values
  float focal = 525.0f;           ///< fx = fy at 640x480 (pixels)
  float principal_offset_u = 0.0f;  ///< cx - 319.5 at 640x480 (pixels)
  float principal_offset_v = 0.0f;  ///< cy - 239.5 at 640x480 (pixels)
  float object_scale = 1.0f;      ///< DeformableObject size_scale
  float depth_scale = 5000.0f;
  float camera_distance = 0.8f;       ///< m, camera to the target point
  float camera_elevation_deg = 40.0f; ///< view direction below the horizontal
  float camera_azimuth_deg = 0.0f;    ///< rotation of the camera about the world z axis
  float target_height = 0.04f;        ///< m above the table the camera looks at
  bool background = true;             ///< floor and wall (the table is always there)
  KinectNoiseConfig noise_config;     ///< `noise` and `depth_scale` above override enabled/depth_scale
};

/// Pixel rectangle (inclusive bounds; empty when u1 < u0).
struct ScreenRect {
  int u0 = 0, u1 = -1, v0 = 0, v1 = -1;
};

class Scene {
 public:
  /// Errors: kInvalidArgument for a non-positive size, fps, distance or depth scale, a focal
  /// length outside 50..5000 px, a principal offset that leaves the image, an object scale
  /// outside 0.1..10.
  [[nodiscard]] Status Init(const SceneConfig& cfg);

  [[nodiscard]] const SceneConfig& config() const { return cfg_; }
  /// The camera at the render resolution.
  [[nodiscard]] const Camera& camera() const { return camera_; }
  [[nodiscard]] Eigen::Isometry3f camera_T_world() const { return camera_T_world_; }
  [[nodiscard]] DeformableObject& object() { return object_; }
  [[nodiscard]] const DeformableObject& object() const { return object_; }
  /// Rigid pose of the object in the world (identity = resting at the origin).
  void SetObjectPose(const Eigen::Isometry3f& world_T_object);
  [[nodiscard]] const Eigen::Isometry3f& world_T_object() const { return world_T_object_; }

  /// Renders the frame at time t (the noise is seeded with (seed, round(t * fps))).
  /// `contacts` (object frame, e.g. from DeformableObject::Probe) drive the deformation; pass
  /// the same list again or an empty one. Errors: from SetContacts, from KinectNoise.
  [[nodiscard]] Status Render(float t_seconds, std::span<const Capsule> hand_capsules,
                              std::span<const SurfaceContact> contacts, FrameBuffers& out);
  /// The same with an explicit frame index for the noise seed.
  [[nodiscard]] Status RenderFrame(std::uint32_t frame, std::span<const Capsule> hand_capsules,
                                   std::span<const SurfaceContact> contacts, FrameBuffers& out);

 private:
  SceneConfig cfg_;
  Camera camera_;
  Eigen::Isometry3f camera_T_world_ = Eigen::Isometry3f::Identity();
  Eigen::Isometry3f world_T_object_ = Eigen::Isometry3f::Identity();
  Box table_;                  // camera frame
  Plane floor_, wall_;         // camera frame
  DeformableObject object_;    // pose = camera_T_object
  KinectNoise noise_;
  std::vector<int> row_active_;
  std::vector<ScreenRect> hand_rects_;
};

}  // namespace gw::sim
