#pragma once
/// \file
/// Ray / primitive intersections for the simulator: plane, box (also the thin box of the
/// insole and the table slab), sphere, closed cylinder, open thin-walled cylinder (a cup),
/// capsule (hand links).
///
/// Every `Intersect(ray, prim, t_min, hit)` looks for the nearest surface point o + t d with
/// t_min < t < hit.t; when it finds one it overwrites `hit` (t, unit normal, colour) and returns
/// true, otherwise it leaves `hit` alone and returns false. So a scene is rendered by calling
/// Intersect on every primitive with the same Hit (nearest wins). The ray direction need not be
/// unit length (t is then in units of |d|: camera rays with d.z = 1 give t = depth).
/// Normals point out of the material (for a closed solid seen from outside they face the ray;
/// the plane's normal is flipped to face the ray). Rays starting inside a closed solid are not
/// supported (the entry surface behind the origin is not reported). All O(1), no memory.

#include <Eigen/Geometry>
#include <cstdint>
#include <limits>

#include "sim/camera.h"

namespace gw::sim {

struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
};

struct Hit {
  float t = std::numeric_limits<float>::infinity();
  Eigen::Vector3f n = Eigen::Vector3f::UnitZ();
  Rgb colour;
  int part = 0;  ///< Which surface of the primitive (see each primitive), for deformation fields.
  [[nodiscard]] bool valid() const { return t < std::numeric_limits<float>::infinity(); }
};

/// Points x with n.x = offset (n unit). Two-sided.
struct Plane {
  Eigen::Vector3f n = Eigen::Vector3f::UnitZ();
  float offset = 0.0f;
  Rgb colour;
};

/// Oriented box: `pose` maps box coordinates (centred, axis-aligned, |x_i| <= half_i) to the
/// frame the rays are in. A thin box (insole, table top) is a box with one small half extent.
/// part = 0..5: face -x, +x, -y, +y, -z, +z.
struct Box {
  Eigen::Isometry3f pose = Eigen::Isometry3f::Identity();
  Eigen::Vector3f half = Eigen::Vector3f::Constant(0.5f);
  Rgb colour;
};

struct Sphere {
  Eigen::Vector3f c = Eigen::Vector3f::Zero();
  float r = 1.0f;
  Rgb colour;
};

/// Closed solid cylinder around the local z axis, |z| <= half_height, radius `radius`.
/// part 0 = side, 1 = bottom cap (-z), 2 = top cap (+z).
struct Cylinder {
  Eigen::Isometry3f pose = Eigen::Isometry3f::Identity();
  float radius = 0.5f;
  float half_height = 0.5f;
  Rgb colour;
};

/// Open thin-walled cylinder (a cup / plastic glass) around local z: outer radius `radius`,
/// from z = 0 (closed bottom, `bottom` thick) to z = height (open top), wall `wall` thick.
/// part 0 = outer wall (normal radial out), 1 = inner wall (normal towards the axis),
/// 2 = rim (+z), 3 = outer bottom (-z), 4 = inner bottom (+z).
struct OpenCylinder {
  Eigen::Isometry3f pose = Eigen::Isometry3f::Identity();
  float radius = 0.035f;
  float height = 0.10f;
  float wall = 0.0015f;
  float bottom = 0.002f;
  Rgb colour;
};

/// All points within r of segment a-b. part 0 = cylindrical body, 1 = cap at a, 2 = cap at b.
struct Capsule {
  Eigen::Vector3f a = Eigen::Vector3f::Zero();
  Eigen::Vector3f b = Eigen::Vector3f::UnitZ();
  float r = 0.01f;
  Rgb colour;
};

bool Intersect(const Ray& ray, const Plane& p, float t_min, Hit& hit);
bool Intersect(const Ray& ray, const Box& b, float t_min, Hit& hit);
bool Intersect(const Ray& ray, const Sphere& s, float t_min, Hit& hit);
bool Intersect(const Ray& ray, const Cylinder& c, float t_min, Hit& hit);
bool Intersect(const Ray& ray, const OpenCylinder& c, float t_min, Hit& hit);
bool Intersect(const Ray& ray, const Capsule& c, float t_min, Hit& hit);

/// Signed distance from p to a box given in its own (centred) coordinates: < 0 inside.
float BoxSignedDistanceLocal(const Eigen::Vector3f& p, const Eigen::Vector3f& half);

/// A bounding sphere of each primitive (for screen-space culling).
Sphere Bound(const Box& b);
Sphere Bound(const Cylinder& c);
Sphere Bound(const OpenCylinder& c);
Sphere Bound(const Capsule& c);

}  // namespace gw::sim
