#include "geometry/convex_intersection.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cfloat>
#include <cmath>

namespace gw {
namespace {


inline double Dist(const Eigen::Vector3d& n, double d, const Eigen::Vector3d& x) {
  return n.x() * x.x() + n.y() * x.y() + n.z() * x.z() + d;
}

std::size_t FacetCapacity(std::size_t max_points) {
  return std::max<std::size_t>(4, 2 * max_points);
}

}  // namespace

Status ConvexIntersection::Init(Arena& arena, std::size_t max_points_a, std::size_t max_points_b) {
  const std::size_t fa = FacetCapacity(max_points_a);
  const std::size_t fb = FacetCapacity(max_points_b);
  // A triangle clipped by k planes keeps at most 3 + k vertices; a few spare for rounding.
  const std::size_t poly = 6 + std::max(fa, fb);
  GW_RETURN_IF_ERROR(arena.Allocate(fa, planes_a_));
  GW_RETURN_IF_ERROR(arena.Allocate(fb, planes_b_));
  GW_RETURN_IF_ERROR(arena.Allocate(poly, poly0_));
  GW_RETURN_IF_ERROR(arena.Allocate(poly, poly1_));
  GW_RETURN_IF_ERROR(arena.Allocate(poly, dist_));
  return Status::Ok();
}

Result<double> ConvexIntersection::Volume(const Quickhull& a, const Quickhull& b) {
  if (poly0_.empty()) {
    return FailedPrecondition("convex intersection: Init was not called with a real arena");
  }
  const std::size_t na = a.facets().size();
  const std::size_t nb = b.facets().size();
  if (na == 0 || nb == 0) return 0.0;
  if (na > planes_a_.size()) {
    return ResourceExhausted(
        "convex intersection: hull A has %zu facets, capacity %zu (%zu dropped)", na,
        planes_a_.size(), na - planes_a_.size());
  }
  if (nb > planes_b_.size()) {
    return ResourceExhausted(
        "convex intersection: hull B has %zu facets, capacity %zu (%zu dropped)", nb,
        planes_b_.size(), nb - planes_b_.size());
  }

  const auto box_of = [](const Quickhull& h) {
    Box box{Eigen::Vector3d::Constant(DBL_MAX), Eigen::Vector3d::Constant(-DBL_MAX)};
    for (std::uint32_t v : h.vertex_indices()) {
      const Eigen::Vector3d x = h.points()[v].cast<double>();
      box.lo = box.lo.cwiseMin(x);
      box.hi = box.hi.cwiseMax(x);
    }
    return box;
  };
  Box box_a = box_of(a);
  Box box_b = box_of(b);
  const double absmax = std::max({box_a.lo.cwiseAbs().maxCoeff(), box_a.hi.cwiseAbs().maxCoeff(),
                                  box_b.lo.cwiseAbs().maxCoeff(), box_b.hi.cwiseAbs().maxCoeff()});
  eps_ = 16.0 * DBL_EPSILON * absmax;
  const Eigen::Vector3d lo = box_a.lo.cwiseMax(box_b.lo);
  const Eigen::Vector3d hi = box_a.hi.cwiseMin(box_b.hi);
  if (((hi - lo).array() <= eps_).any()) return 0.0;  // disjoint or touching boxes

  // Shift everything to the centre of the common box so the fan volumes are small numbers.
  origin_ = 0.5 * (lo + hi);
  box_a = Box{box_a.lo - origin_, box_a.hi - origin_};
  box_b = Box{box_b.lo - origin_, box_b.hi - origin_};
  // Keep only the planes of one hull that cut the other hull's bounding box: a plane with the
  // whole box inside cannot clip anything, a plane with the whole box outside separates them.
  std::size_t ka = 0, kb = 0;
  bool separated = false;
  const auto load = [&](const Quickhull& h, const Box& other, std::span<Plane> out) {
    const Eigen::Vector3d c = 0.5 * (other.lo + other.hi);
    const Eigen::Vector3d half = 0.5 * (other.hi - other.lo);
    std::size_t k = 0;
    for (const HullFacet& f : h.facets()) {
      const Plane pl{f.normal, f.offset + f.normal.dot(origin_)};
      const double dc = Dist(pl.n, pl.d, c);
      const double spread = std::abs(pl.n.x()) * half.x() + std::abs(pl.n.y()) * half.y() +
                            std::abs(pl.n.z()) * half.z();
      if (dc - spread > eps_) separated = true;
      if (dc + spread >= -eps_) out[k++] = pl;
    }
    return k;
  };
  ka = load(a, box_b, planes_a_);
  kb = load(b, box_a, planes_b_);
  if (separated) return 0.0;
  double vol6 = 0.0;
  GW_RETURN_IF_ERROR(Accumulate(a, planes_b_.first(kb), box_b, false, vol6));
  GW_RETURN_IF_ERROR(Accumulate(b, planes_a_.first(ka), box_a, true, vol6));
  return std::clamp(vol6 / 6.0, 0.0, std::min(a.volume(), b.volume()));
}

Status ConvexIntersection::Accumulate(const Quickhull& src, std::span<const Plane> clip,
                                      const Box& clip_box, bool drop_same_coplanar, double& vol6) {
  const auto pts = src.points();
  const std::size_t cap = poly0_.size();
  for (const HullFacet& f : src.facets()) {
    Eigen::Vector3d* cur = poly0_.data();
    Eigen::Vector3d* nxt = poly1_.data();
    for (int e = 0; e < 3; ++e) cur[e] = pts[f.v[e]].cast<double>() - origin_;
    const Eigen::Vector3d tlo = cur[0].cwiseMin(cur[1]).cwiseMin(cur[2]);
    const Eigen::Vector3d thi = cur[0].cwiseMax(cur[1]).cwiseMax(cur[2]);
    if ((tlo.array() > clip_box.hi.array() + eps_).any() ||
        (thi.array() < clip_box.lo.array() - eps_).any()) {
      continue;  // this triangle cannot meet the other hull
    }
    std::size_t k = 3;
    bool keep = true;
    for (const Plane& pl : clip) {
      int pos = 0, neg = 0;
      for (std::size_t i = 0; i < k; ++i) {
        double d = Dist(pl.n, pl.d, cur[i]);
        if (std::abs(d) <= eps_) d = 0.0;  // on the plane
        dist_[i] = d;
        pos += d > 0.0 ? 1 : 0;
        neg += d < 0.0 ? 1 : 0;
      }
      if (pos == 0) {
        // Entirely inside, or lying in the plane. A piece of B lying in a facet plane of A with
        // the same orientation is already counted by A's own facet: drop it here.
        if (neg == 0 && drop_same_coplanar && pl.n.dot(f.normal) > 0.0) {
          keep = false;
          break;
        }
        continue;
      }
      if (neg == 0) {  // outside, or touching the plane along an edge/vertex only
        keep = false;
        break;
      }
      // Sutherland-Hodgman against one plane: keep d <= 0, insert the strict crossings.
      std::size_t m = 0;
      for (std::size_t i = 0; i < k; ++i) {
        const std::size_t j = (i + 1 == k) ? 0 : i + 1;
        const double di = dist_[i], dj = dist_[j];
        if (di <= 0.0) {
          if (m == cap)
            return ResourceExhausted("convex intersection: clip polygon exceeds %zu vertices", cap);
          nxt[m++] = cur[i];
        }
        if ((di < 0.0 && dj > 0.0) || (di > 0.0 && dj < 0.0)) {
          if (m == cap)
            return ResourceExhausted("convex intersection: clip polygon exceeds %zu vertices", cap);
          nxt[m++] = cur[i] + (cur[j] - cur[i]) * (di / (di - dj));
        }
      }
      std::swap(cur, nxt);
      k = m;
      if (k < 3) {
        keep = false;
        break;
      }
    }
    if (!keep) continue;
    // Divergence theorem: 6 * volume of the cone from the origin over the fan of this piece.
    const Eigen::Vector3d& x0 = cur[0];
    for (std::size_t i = 1; i + 1 < k; ++i) vol6 += x0.dot(cur[i].cross(cur[i + 1]));
  }
  return Status::Ok();
}

}  // namespace gw
