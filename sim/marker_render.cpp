#include "sim/marker_render.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace gw::sim {

namespace {

struct TagGeometry {
  Eigen::Matrix3d r;  // camera_T_tag
  Eigen::Vector3d t;
  Eigen::Vector3d n;
  double d = 0.0;  // n · p = d on the tag's plane
  const calib::TagPattern* pattern = nullptr;
};

struct Hit {
  double z = std::numeric_limits<double>::infinity();
  double grey = 0.0;
};

// The nearest surface of the board along d (d.z = 1: the ray parameter is the depth).
Hit Trace(const Eigen::Vector3d& d, const std::vector<TagGeometry>& tags, double half,
          const TagGeometry& plate, const Eigen::Vector4d& plate_box, const MarkerBoardScene& s) {
  Hit best;
  for (const TagGeometry& g : tags) {
    const double den = g.n.dot(d);
    if (std::abs(den) < 1e-12) continue;
    const double z = g.d / den;
    if (!(z > 0.0) || z >= best.z) continue;
    const Eigen::Vector3d q = g.r.transpose() * (z * d - g.t);
    const calib::TagPattern& p = *g.pattern;
    // Tag coordinates [-1, 1] over the width_at_border cells (calibration/tag_pattern.h).
    const double tx = q.x() / half, ty = q.y() / half;
    const int cx = static_cast<int>(std::floor((tx + 1.0) * 0.5 * p.width_at_border));
    const int cy = static_cast<int>(std::floor((ty + 1.0) * 0.5 * p.width_at_border));
    if (cx < p.min_coord || cy < p.min_coord || cx >= p.min_coord + p.total_width ||
        cy >= p.min_coord + p.total_width) {
      continue;
    }
    best.z = z;
    best.grey = p.White(cx, cy) ? s.white : s.black;
  }
  const double den = plate.n.dot(d);
  if (std::abs(den) > 1e-12) {
    const double z = plate.d / den;
    // Tags printed on the plate win the tie (same plane). 1e-6 relative: a rotation that is
    // orthonormal only to float precision (a rig read from a file) tilts a tag's plane off the
    // plate's by ~1e-7 times the tag's offset, more than a tighter margin would cover.
    if (z > 0.0 && z * (1.0 + 1e-6) < best.z) {
      const Eigen::Vector3d q = plate.r.transpose() * (z * d - plate.t);
      if (q.x() >= plate_box(0) && q.x() <= plate_box(1) && q.y() >= plate_box(2) && q.y() <= plate_box(3)) {
        best.z = z;
        best.grey = s.white;
      }
    }
  }
  return best;
}

}  // namespace

Status RenderMarkerBoard(const Intrinsics& k, const MarkerBoardScene& s, std::span<std::uint8_t> rgb,
                         std::span<std::uint16_t> depth, float depth_scale) {
  const std::size_t n = static_cast<std::size_t>(k.width) * k.height;
  if (rgb.size() != 3 * n) return InvalidArgument("marker render: rgb has %zu bytes, expected %zu", rgb.size(), 3 * n);
  if (!depth.empty() && depth.size() != n) return InvalidArgument("marker render: depth has %zu values, expected %zu", depth.size(), n);
  if (!(depth_scale > 0.0f)) return InvalidArgument("marker render: depth_scale must be > 0");
  if (s.supersample < 1 || s.supersample > 8) return InvalidArgument("marker render: supersample %d outside 1..8", s.supersample);
  if (!(s.blur_sigma >= 0.0 && s.blur_sigma <= 5.0)) return InvalidArgument("marker render: blur_sigma %g outside 0..5 px", s.blur_sigma);
  GW_RETURN_IF_ERROR(calib::ValidateBoard(s.board));
  if (s.patterns.size() != s.board.tag_count) {
    return InvalidArgument("marker render: %zu patterns for %zu tags", s.patterns.size(), s.board.tag_count);
  }
  const double half = 0.5 * s.board.tag_size;
  std::vector<TagGeometry> tags;
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  std::vector<Eigen::Vector3d> outline;  // board-frame points bounding what is drawn
  for (std::size_t i = 0; i < s.board.tag_count; ++i) {
    const calib::TagPattern& p = s.patterns[i];
    if (p.id != s.board.tags[i].id || p.width_at_border < 1 || p.total_width < p.width_at_border ||
        p.total_width > calib::TagPattern::kMaxWidth) {
      return InvalidArgument("marker render: pattern %zu does not fit tag %d", i, s.board.tags[i].id);
    }
    const Eigen::Isometry3d c_T_t = s.camera_T_board * s.board.tags[i].board_T_tag;
    TagGeometry g{c_T_t.linear(), c_T_t.translation(), c_T_t.linear().col(2), 0.0, &p};
    g.d = g.n.dot(g.t);
    tags.push_back(g);
    const double lo = 2.0 * p.min_coord / p.width_at_border - 1.0;
    const double hi = 2.0 * (p.min_coord + p.total_width) / p.width_at_border - 1.0;
    const double e = half * std::max(std::abs(lo), std::abs(hi));
    for (const double sx : {-e, e}) {
      for (const double sy : {-e, e}) {
        const Eigen::Vector3d b = s.board.tags[i].board_T_tag * Eigen::Vector3d(sx, sy, 0.0);
        outline.push_back(b);
        x0 = std::min(x0, b.x()); x1 = std::max(x1, b.x());
        y0 = std::min(y0, b.y()); y1 = std::max(y1, b.y());
      }
    }
  }
  const Eigen::Vector4d box(x0 - s.plate_margin, x1 + s.plate_margin, y0 - s.plate_margin, y1 + s.plate_margin);
  for (const double bx : {box(0), box(1)}) {
    for (const double by : {box(2), box(3)}) outline.emplace_back(bx, by, 0.0);
  }
  TagGeometry plate{s.camera_T_board.linear(), s.camera_T_board.translation(), s.camera_T_board.linear().col(2), 0.0, nullptr};
  plate.d = plate.n.dot(plate.t);

  // Only the pixels the board can cover (all of them if part of it is behind the camera).
  int u0 = 0, u1 = k.width - 1, v0 = 0, v1 = k.height - 1;
  bool in_front = true;
  double pu0 = 1e30, pu1 = -1e30, pv0 = 1e30, pv1 = -1e30;
  for (const Eigen::Vector3d& b : outline) {
    const Eigen::Vector3d p = s.camera_T_board * b;
    if (!(p.z() > 1e-6)) { in_front = false; break; }
    const double u = k.fx * p.x() / p.z() + k.cx, v = k.fy * p.y() / p.z() + k.cy;
    pu0 = std::min(pu0, u); pu1 = std::max(pu1, u); pv0 = std::min(pv0, v); pv1 = std::max(pv1, v);
  }
  if (in_front) {
    u0 = std::max(0, static_cast<int>(std::floor(pu0)) - 1);
    u1 = std::min(k.width - 1, static_cast<int>(std::ceil(pu1)) + 1);
    v0 = std::max(0, static_cast<int>(std::floor(pv0)) - 1);
    v1 = std::min(k.height - 1, static_cast<int>(std::ceil(pv1)) + 1);
  }

  std::mt19937 gen(s.seed);
  const auto uniform = [&gen] { return (static_cast<double>(gen()) + 0.5) / 4294967296.0; };
  const int ss = s.supersample;
  if (u1 < u0 || v1 < v0) return Status::Ok();
  // Pass 1: each pixel's anti-aliased grey (partly covered pixels blend with what the scene
  // drew there), and whether the board covers it at all.
  const int bw = u1 - u0 + 1, bh = v1 - v0 + 1;
  std::vector<double> grey(static_cast<std::size_t>(bw) * bh);
  std::vector<std::uint8_t> covered_px(grey.size(), 0);
  for (int v = v0; v <= v1; ++v) {
    for (int u = u0; u <= u1; ++u) {
      double sum = 0.0;
      int covered = 0;
      for (int j = 0; j < ss; ++j) {
        for (int i = 0; i < ss; ++i) {
          const double su = u - 0.5 + (i + 0.5) / ss, sv = v - 0.5 + (j + 0.5) / ss;
          const Hit h = Trace({(su - k.cx) / k.fx, (sv - k.cy) / k.fy, 1.0}, tags, half, plate, box, s);
          if (std::isfinite(h.z)) {
            sum += h.grey;
            ++covered;
          }
        }
      }
      const std::size_t idx = static_cast<std::size_t>(v) * k.width + u;
      const double under = (rgb[3 * idx] + rgb[3 * idx + 1] + rgb[3 * idx + 2]) / 3.0;
      const std::size_t b = static_cast<std::size_t>(v - v0) * bw + (u - u0);
      grey[b] = (sum + (ss * ss - covered) * under) / (ss * ss);
      covered_px[b] = covered > 0;
    }
  }
  // Pass 2: the optics' blur, a separable Gaussian of blur_sigma px (3 sigma each side).
  if (s.blur_sigma > 0.0) {
    const int r = static_cast<int>(std::ceil(3.0 * s.blur_sigma));
    std::vector<double> w(static_cast<std::size_t>(2 * r + 1));
    double wsum = 0.0;
    for (int i = -r; i <= r; ++i) wsum += w[static_cast<std::size_t>(i + r)] = std::exp(-0.5 * i * i / (s.blur_sigma * s.blur_sigma));
    for (double& x : w) x /= wsum;
    std::vector<double> tmp(grey.size());
    for (int pass = 0; pass < 2; ++pass) {  // rows, then columns; the box's edge is clamped
      for (int y = 0; y < bh; ++y) {
        for (int x = 0; x < bw; ++x) {
          double acc = 0.0;
          for (int i = -r; i <= r; ++i) {
            const int xx = pass == 0 ? std::clamp(x + i, 0, bw - 1) : x;
            const int yy = pass == 1 ? std::clamp(y + i, 0, bh - 1) : y;
            acc += w[static_cast<std::size_t>(i + r)] * grey[static_cast<std::size_t>(yy) * bw + xx];
          }
          tmp[static_cast<std::size_t>(y) * bw + x] = acc;
        }
      }
      grey.swap(tmp);
    }
  }
  // Pass 3: the sensor's grey-level noise; written where the board covers the pixel.
  for (int v = v0; v <= v1; ++v) {
    for (int u = u0; u <= u1; ++u) {
      const std::size_t b = static_cast<std::size_t>(v - v0) * bw + (u - u0);
      if (!covered_px[b]) continue;
      const std::size_t idx = static_cast<std::size_t>(v) * k.width + u;
      const double r1 = uniform(), r2 = uniform();
      const double g = grey[b] + s.noise_grey * std::sqrt(-2.0 * std::log(r1)) * std::cos(6.283185307179586 * r2);
      const auto g8 = static_cast<std::uint8_t>(std::clamp(std::lround(g), 0L, 255L));
      rgb[3 * idx] = rgb[3 * idx + 1] = rgb[3 * idx + 2] = g8;
      if (!depth.empty()) {
        const Hit c = Trace({(u - static_cast<double>(k.cx)) / k.fx, (v - static_cast<double>(k.cy)) / k.fy, 1.0}, tags, half, plate, box, s);
        if (std::isfinite(c.z)) {
          const double raw = std::round(c.z * depth_scale);
          if (raw >= 1.0 && raw <= 65535.0 && (depth[idx] == 0 || raw < depth[idx])) {
            depth[idx] = static_cast<std::uint16_t>(raw);
          }
        }
      }
    }
  }
  return Status::Ok();
}

}  // namespace gw::sim
