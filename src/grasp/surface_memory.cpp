#include "grasp/surface_memory.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include <Eigen/Geometry>

#include "geometry/sym_eigen3.h"

namespace gw {

void SurfaceMemory::Clear() {
  for (Cell& c : cells_) c.samples = 0;
  used_ = 0;
  dropped_ = 0;
}

void SurfaceMemory::Add(std::span<const Point> points, const Eigen::Vector3f& centre,
                        float radius) {
  const float r2 = radius * radius;
  constexpr float kLimit = static_cast<float>(std::numeric_limits<std::int16_t>::max());
  for (const Point& q : points) {
    if (q.valid == 0 || (q.p - centre).squaredNorm() > r2) continue;
    std::array<std::int16_t, 3> key{};
    bool in_range = true;
    for (int a = 0; a < 3; ++a) {
      const float i = std::floor(q.p[a] / kSurfaceCellSize);
      if (!(i >= -kLimit && i <= kLimit)) {
        in_range = false;
        break;
      }
      key[static_cast<std::size_t>(a)] = static_cast<std::int16_t>(i);
    }
    if (!in_range) {
      ++dropped_;
      continue;
    }
    const std::uint32_t h = (static_cast<std::uint32_t>(static_cast<std::uint16_t>(key[0])) * 73856093u) ^
                            (static_cast<std::uint32_t>(static_cast<std::uint16_t>(key[1])) * 19349663u) ^
                            (static_cast<std::uint32_t>(static_cast<std::uint16_t>(key[2])) * 83492791u);
    std::size_t slot = h & (kSurfaceCells - 1);
    bool stored = false;
    for (std::size_t probe = 0; probe < kSurfaceCells; ++probe) {
      Cell& c = cells_[slot];
      if (c.samples == 0) {
        c.key = key;
        c.samples = 1;
        c.sum = q.p;
        ++used_;
        stored = true;
        break;
      }
      if (c.key == key) {
        if (c.samples < std::numeric_limits<std::uint16_t>::max()) {
          ++c.samples;
          c.sum += q.p;
        }
        stored = true;  // a full cell's mean is settled: further samples change nothing
        break;
      }
      slot = (slot + 1) & (kSurfaceCells - 1);
    }
    if (!stored) ++dropped_;
  }
}

const SurfaceMemory::Cell* SurfaceMemory::Nearest(const Eigen::Vector3f& p, float& d2) const {
  const Cell* nearest = nullptr;
  d2 = std::numeric_limits<float>::max();
  for (const Cell& c : cells_) {
    if (c.samples < kMinCellSamples) continue;
    const float e2 = (c.sum / static_cast<float>(c.samples) - p).squaredNorm();
    if (e2 < d2) {
      d2 = e2;
      nearest = &c;
    }
  }
  return nearest;
}

float SurfaceMemory::NearestDistance(const Eigen::Vector3f& p) const {
  float d2 = 0.0f;
  return Nearest(p, d2) != nullptr ? std::sqrt(d2) : kNone;
}

float SurfaceMemory::SurfaceDistance(const Eigen::Vector3f& p,
                                     const Eigen::Vector3f& viewpoint) const {
  float best = 0.0f;
  const Cell* nearest = Nearest(p, best);
  if (nearest == nullptr) return kNone;
  const Eigen::Vector3d centre = (nearest->sum / static_cast<float>(nearest->samples)).cast<double>();
  const double r2 = static_cast<double>(kPlaneRadius) * kPlaneRadius;
  // Weighted by samples: where noise spreads a surface over two layers of cells, each
  // layer's mean is biased (a conditional mean), the samples' mean is not.
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();
  double weight = 0.0;
  int n = 0;
  for (const Cell& c : cells_) {
    if (c.samples < kMinCellSamples) continue;
    // Relative to the nearest cell: the second moments of small offsets keep their precision.
    const Eigen::Vector3d q = (c.sum / static_cast<float>(c.samples)).cast<double>() - centre;
    if (q.squaredNorm() > r2) continue;
    const double w = c.samples;
    sum += w * q;
    outer += w * q * q.transpose();
    weight += w;
    ++n;
  }
  if (n < kMinPlaneCells) return kNone;
  const Eigen::Vector3d mean = sum / weight;
  const Eigen::Matrix3d cov = outer / weight - mean * mean.transpose();
  Eigen::Vector3d normal = SymmetricEigen3(cov).vectors.col(0);
  const Eigen::Vector3d m = centre + mean;
  if (normal.dot(viewpoint.cast<double>() - m) < 0.0) normal = -normal;
  const float plane = static_cast<float>(normal.dot(p.cast<double>() - m));
  const float bound = std::sqrt(best);
  if (plane >= bound) return plane;
  // p is nearer to the plane than to any cell: over a hole in the memory, beside the patch's
  // edge, or behind the surface. Over a hole (p in front of the surface, on the viewpoint's
  // side) the surface around it surrounds p's foot on the plane, and the plane of that ring is
  // the surface under p; beside an edge it does not, and the nearest cell bounds the distance.
  // Behind the surface p is not over this face at all (a fingertip on a thin plate's or a cup's
  // hidden far side lies behind the seen face's plane): the nearest cell bounds it too.
  if (!(plane > 0.0f)) return bound;
  const Eigen::Vector3d foot = p.cast<double>() - static_cast<double>(plane) * normal;
  const Eigen::Vector3d a = normal.unitOrthogonal(), b = normal.cross(a);
  const double fill2 = static_cast<double>(kFillRadius) * kFillRadius;
  std::array<bool, 4> quadrant{};
  sum.setZero();
  outer.setZero();
  weight = 0.0;
  n = 0;
  for (const Cell& c : cells_) {
    if (c.samples < kMinCellSamples) continue;
    const Eigen::Vector3d q = (c.sum / static_cast<float>(c.samples)).cast<double>() - foot;
    const double off = normal.dot(q);
    if (std::fabs(off) > static_cast<double>(kFillTolerance) || (q - off * normal).squaredNorm() > fill2) continue;
    quadrant[(a.dot(q) >= 0.0 ? 1u : 0u) + (b.dot(q) >= 0.0 ? 2u : 0u)] = true;
    const double w = c.samples;
    sum += w * q;
    outer += w * q * q.transpose();
    weight += w;
    ++n;
  }
  if (!(quadrant[0] && quadrant[1] && quadrant[2] && quadrant[3]) || n < kMinPlaneCells) return bound;
  const Eigen::Vector3d ring_mean = sum / weight;
  Eigen::Vector3d ring_normal = SymmetricEigen3(outer / weight - ring_mean * ring_mean.transpose()).vectors.col(0);
  const Eigen::Vector3d at = foot + ring_mean;
  if (ring_normal.dot(viewpoint.cast<double>() - at) < 0.0) ring_normal = -ring_normal;
  return static_cast<float>(ring_normal.dot(p.cast<double>() - at));
}

}  // namespace gw
