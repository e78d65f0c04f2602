#pragma once
/// \file
/// A test scene for the tracker: a box ray cast into an organized depth frame (pinhole, QVGA)
/// in front of a wall, with Kinect-like axial noise, an optional dent and hand patch, and the
/// known rigid trajectory the tracker tests and the tracker benchmark replay. Test code: it uses
/// std::vector.

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "geometry/point.h"
#include "tracking/pose_particle_filter.h"
#include "tracking/rng.h"

namespace gw::testing {

inline constexpr double kDeg = 3.14159265358979323846 / 180.0;

inline Intrinsics Qvga() {
  Intrinsics k;
  k.fx = k.fy = 262.5f;
  k.cx = 159.5f;
  k.cy = 119.5f;
  k.width = 320;
  k.height = 240;
  return k;
}

// A box (half extents h, pose R, t) in front of a wall at z = wall, ray cast per pixel, with
// Kinect-like axial noise σ_z = 1.5e-3·z² and an optional dent: a paraboloid depression of
// depth `dent` and radius `dent_radius` in the box face z_box = -h.z (the face the camera sees
// first), pushed along the ray. An optional hand: a camera-facing square patch at depth
// hand_z covering pixels [hand_u0, hand_u1) x [hand_v0, hand_v1), marked in the mask.
struct Scene {
  Intrinsics k = Qvga();
  Eigen::Vector3d h{0.06, 0.045, 0.035};
  Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t{0.0, 0.0, 0.75};
  double wall = 1.1;
  double dent = 0.0, dent_radius = 0.03;
  bool show_box = true;
  bool hand = false;
  int hand_u0 = 0, hand_u1 = 0, hand_v0 = 0, hand_v1 = 0;
  double hand_z = 0.6;
  double noise = 1.5e-3;
  // An optional twin: a second box of the same size and orientation at twin_t, drawn in the
  // depth but not part of P^O (a surface where the tracked object is not).
  bool twin = false;
  Eigen::Vector3d twin_t{0.0, 0.0, 0.75};

  std::vector<float> depth;
  std::vector<std::uint8_t> mask;
  std::vector<Point> object;  // P^O: back-projected box pixels

  void Render(Pcg32& rng) {
    const int w = k.width, hgt = k.height;
    depth.assign(w * hgt, 0.0f);
    mask.assign(w * hgt, 0);
    object.clear();
    const Eigen::Matrix3d rt = r.transpose();
    const Eigen::Vector3d ob = rt * (-t);
    const Eigen::Vector3d ob_twin = rt * (-twin_t);
    // The ray parameter of the first hit of the box (origin ob in box coordinates), or +inf.
    auto hit_box = [&](const Eigen::Vector3d& o, const Eigen::Vector3d& db, int& axis) {
      double t0 = -1e9, t1 = 1e9;
      axis = -1;
      for (int a = 0; a < 3; ++a) {
        if (std::fabs(db[a]) < 1e-12) {
          if (std::fabs(o[a]) > h[a]) return 1e30;
          continue;
        }
        double ta = (-h[a] - o[a]) / db[a], tb = (h[a] - o[a]) / db[a];
        if (ta > tb) std::swap(ta, tb);
        if (ta > t0) {
          t0 = ta;
          axis = a;
        }
        t1 = std::min(t1, tb);
      }
      return (t0 <= t1 && t0 > 0.0) ? t0 : 1e30;
    };
    for (int v = 0; v < hgt; ++v) {
      for (int u = 0; u < w; ++u) {
        const Eigen::Vector3d d((u - k.cx) / k.fx, (v - k.cy) / k.fy,
                                1.0);  // depth = ray parameter
        double z = wall;
        bool on_box = false;
        const Eigen::Vector3d db = rt * d;
        if (twin) {
          int axis = -1;
          z = std::min(z, hit_box(ob_twin, db, axis));
        }
        if (show_box) {
          int axis = -1;
          const double t0 = hit_box(ob, db, axis);
          if (t0 < z) {
            z = t0;
            on_box = true;
            const Eigen::Vector3d hit = ob + t0 * db;
            if (dent > 0.0 && axis == 2 && hit.z() < 0.0 && db.z() > 0.0) {
              const double rho2 = hit.x() * hit.x() + hit.y() * hit.y();
              const double R2 = dent_radius * dent_radius;
              if (rho2 < R2) z += dent * (1.0 - rho2 / R2) / db.z();
            }
          }
        }
        const bool in_hand = hand && u >= hand_u0 && u < hand_u1 && v >= hand_v0 && v < hand_v1;
        if (in_hand && hand_z < z) {
          z = hand_z;
          on_box = false;
          mask[v * w + u] = 1;
        }
        const double zn = z + rng.Normal() * noise * z * z;
        depth[v * w + u] = static_cast<float>(zn);
        if (on_box) {
          Point p;
          p.p = Eigen::Vector3f(static_cast<float>(d.x() * zn), static_cast<float>(d.y() * zn),
                                static_cast<float>(zn));
          p.valid = kPointValid;
          object.push_back(p);
        }
      }
    }
  }

  DepthFrame Frame() const {
    DepthFrame f;
    f.depth_m = depth;
    f.hand_mask = mask;
    f.intrinsics = k;
    return f;
  }
};

inline Eigen::Matrix3d Rot(const Eigen::Vector3d& axis, double angle) {
  return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}

// The known trajectory: 10 segments of 30 frames, each 3 mm and 1° per frame along a direction
// and about an axis (in the camera frame, about the box centre); odd segments retrace the even
// ones, so the box stays in view: 300 frames.
struct Trajectory {
  static constexpr int kFrames = 300;
  Eigen::Vector3d dir[5] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 0}, {-1, 0, 1}};
  Eigen::Vector3d axis[5] = {{0, 1, 0}, {1, 0, 0}, {0, 0, 1}, {1, 1, 0}, {0, 1, 1}};
  void Step(int frame, Scene& s) const {  // frame >= 1: the motion into `frame`
    const int seg = (frame - 1) / 30;
    const int j = seg / 2;
    const double sign = seg % 2 == 0 ? 1.0 : -1.0;
    s.t += sign * 0.003 * dir[j].normalized();
    s.r = Rot(axis[j], sign * 1.0 * kDeg) * s.r;
  }
};

inline Scene StartScene() {
  Scene s;
  s.r = Rot({0, 1, 0}, 30 * kDeg) * Rot({1, 0, 0}, -25 * kDeg);
  return s;
}

// The filter's pose in truth: the reference frame rides with the box.
struct Truth {
  Eigen::Matrix3d r0;
  Eigen::Vector3d t0, c0;
  TrackedPose At(const Scene& s) const {
    TrackedPose p;
    const Eigen::Matrix3d dr = s.r * r0.transpose();
    p.q = Eigen::Quaterniond(dr);
    p.t = dr * (c0 - t0) + s.t;
    return p;
  }
};

}  // namespace gw::testing
