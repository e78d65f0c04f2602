#include "geometry/quickhull.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cfloat>
#include <cmath>

namespace gw {
namespace {

constexpr std::int32_t kNone = -1;

template <typename T>
Status Take(Arena& arena, std::size_t n, std::span<T>& out) {
  auto r = arena.Allocate<T>(n);
  if (!r.ok()) return r.status();
  out = *r;
  return Status::Ok();
}

}  // namespace

std::size_t Quickhull::BytesPerPoint() {
  const std::size_t per_point = sizeof(Eigen::Vector3d) + sizeof(std::int32_t) +
                                3 * sizeof(std::uint32_t) + sizeof(HorizonEdge) + sizeof(Plane);
  const std::size_t per_facet =
      sizeof(Facet) + 3 * sizeof(std::int32_t) + sizeof(DfsFrame) + sizeof(HullFacet);
  return per_point + 2 * per_facet;
}

Status Quickhull::Init(Arena& arena, std::size_t max_points) {
  if (max_points > kMaxCapacity) {
    return InvalidArgument("quickhull: max_points %zu exceeds %zu", max_points, kMaxCapacity);
  }
  const std::size_t nf = std::max<std::size_t>(4, 2 * max_points);
  GW_RETURN_IF_ERROR(Take(arena, max_points, p_));
  GW_RETURN_IF_ERROR(Take(arena, max_points, next_));
  GW_RETURN_IF_ERROR(Take(arena, max_points, mark_));
  GW_RETURN_IF_ERROR(Take(arena, max_points, pending_));
  GW_RETURN_IF_ERROR(Take(arena, max_points, vertices_));
  GW_RETURN_IF_ERROR(Take(arena, max_points, horizon_));
  GW_RETURN_IF_ERROR(Take(arena, max_points, new_plane_));
  GW_RETURN_IF_ERROR(Take(arena, nf, facet_));
  GW_RETURN_IF_ERROR(Take(arena, nf, free_));
  GW_RETURN_IF_ERROR(Take(arena, nf, visible_));
  GW_RETURN_IF_ERROR(Take(arena, nf, work_));
  GW_RETURN_IF_ERROR(Take(arena, nf, dfs_));
  GW_RETURN_IF_ERROR(Take(arena, nf, out_facets_));
  max_points_ = max_points;
  Clear();
  return Status::Ok();
}

void Quickhull::Clear() {
  points_ = {};
  n_ = 0;
  facet_high_ = 0;
  num_free_ = 0;
  num_work_ = 0;
  num_visible_ = 0;
  num_horizon_ = 0;
  skipped_ = 0;
  volume_ = 0.0;
  area_ = 0.0;
  num_facets_ = 0;
  num_vertices_ = 0;
}

Status Quickhull::Degenerate(const char* what) {
  return FailedPrecondition("quickhull: degenerate input: %s (%zu points)", what, n_);
}

bool Quickhull::Contains(const Eigen::Vector3d& x, double eps) const {
  if (num_facets_ == 0) return false;
  for (std::size_t i = 0; i < num_facets_; ++i) {
    const HullFacet& f = out_facets_[i];
    if (f.normal.dot(x) + f.offset > eps) return false;
  }
  return true;
}

bool Quickhull::MakePlane(std::uint32_t a, std::uint32_t b, std::uint32_t c, Plane& out) const {
  const Eigen::Vector3d& pa = p_[a];
  const Eigen::Vector3d& pb = p_[b];
  const Eigen::Vector3d& pc = p_[c];
  Eigen::Vector3d n = (pb - pa).cross(pc - pa);
  const double len = n.norm();
  if (!(len > 0.0) || !std::isfinite(len)) return false;
  n /= len;
  out.n = n;
  out.d = -n.dot((pa + pb + pc) / 3.0);
  return true;
}

std::int32_t Quickhull::AllocFacet() {
  std::int32_t id;
  if (num_free_ > 0) {
    id = free_[--num_free_];
  } else if (facet_high_ < facet_.size()) {
    id = static_cast<std::int32_t>(facet_high_++);
  } else {
    return kNone;
  }
  Facet& f = facet_[id];
  f.head = kNone;
  f.far = kNone;
  f.far_dist = 0.0;
  f.stamp = 0;
  f.alive = 1;
  f.visible = 0;
  // f.queued is kept: a stale work-stack entry for this slot now stands for the new facet.
  return id;
}

void Quickhull::AddOutside(std::int32_t f, std::uint32_t i, double dist) {
  Facet& F = facet_[f];
  next_[i] = F.head;
  F.head = static_cast<std::int32_t>(i);
  if (F.far == kNone || dist > F.far_dist) {
    F.far = static_cast<std::int32_t>(i);
    F.far_dist = dist;
  }
}

void Quickhull::RemoveOutside(std::int32_t f, std::uint32_t i) {
  Facet& F = facet_[f];
  const auto ii = static_cast<std::int32_t>(i);
  std::int32_t prev = kNone;
  for (std::int32_t k = F.head; k != kNone; prev = k, k = next_[k]) {
    if (k == ii) {
      if (prev == kNone) {
        F.head = next_[k];
      } else {
        next_[prev] = next_[k];
      }
      break;
    }
  }
  if (F.far == ii) {
    F.far = kNone;
    F.far_dist = 0.0;
    for (std::int32_t k = F.head; k != kNone; k = next_[k]) {
      const double d = F.n.dot(p_[k]) + F.d;
      if (F.far == kNone || d > F.far_dist) {
        F.far = k;
        F.far_dist = d;
      }
    }
  }
}

void Quickhull::Push(std::int32_t f) {
  Facet& F = facet_[f];
  if (F.queued) return;
  F.queued = 1;
  work_[num_work_++] = f;  // each slot is queued at most once: num_work_ <= facet_.size()
}

Status Quickhull::Compute(std::span<const Eigen::Vector3f> pts) {
  Clear();
  if (facet_.empty() || p_.size() != max_points_) {
    return FailedPrecondition("quickhull: Init was not called with a real arena");
  }
  const std::size_t n = pts.size();
  if (n > max_points_) {
    return ResourceExhausted("quickhull: %zu points exceed the capacity of %zu (%zu dropped)", n,
                             max_points_, n - max_points_);
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!pts[i].allFinite()) return InvalidArgument("quickhull: point %zu is not finite", i);
  }
  points_ = pts;
  n_ = n;
  if (n == 0) return Degenerate("no points");
  if (n < 4) return Degenerate("fewer than 4 points");

  Eigen::Vector3d lo = pts[0].cast<double>();
  Eigen::Vector3d hi = lo;
  for (std::size_t i = 1; i < n; ++i) {
    const Eigen::Vector3d q = pts[i].cast<double>();
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  center_ = 0.5 * (lo + hi);
  Eigen::Vector3d amax = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    p_[i] = pts[i].cast<double>() - center_;
    amax = amax.cwiseMax(p_[i].cwiseAbs());
    mark_[i] = 0;
  }
  mark_stamp_ = 0;
  stamp_ = 0;
  eps_ = 3.0 * DBL_EPSILON * amax.sum();
  const double diag = (hi - lo).norm();
  if (!(diag > 0.0)) return Degenerate("all points coincide");
  const double tol = std::max(kDegenerateRel * diag, 10.0 * eps_);

  // Initial simplex (Barber et al. section 4): extreme points on the axes, the most distant pair,
  // then the point furthest from their line, then the point furthest from that plane.
  std::uint32_t ext[6] = {0, 0, 0, 0, 0, 0};
  for (std::uint32_t i = 1; i < n; ++i) {
    for (int a = 0; a < 3; ++a) {
      if (p_[i][a] < p_[ext[2 * a]][a]) ext[2 * a] = i;
      if (p_[i][a] > p_[ext[2 * a + 1]][a]) ext[2 * a + 1] = i;
    }
  }
  std::uint32_t i0 = ext[0], i1 = ext[1];
  double best = -1.0;
  for (int a = 0; a < 6; ++a) {
    for (int b = a + 1; b < 6; ++b) {
      const double d2 = (p_[ext[a]] - p_[ext[b]]).squaredNorm();
      if (d2 > best) {
        best = d2;
        i0 = ext[a];
        i1 = ext[b];
      }
    }
  }
  if (!(std::sqrt(best) > tol)) return Degenerate("all points coincide");
  const Eigen::Vector3d u = (p_[i1] - p_[i0]).normalized();
  std::uint32_t i2 = i0;
  best = -1.0;
  for (std::uint32_t i = 0; i < n; ++i) {
    const double d = (p_[i] - p_[i0]).cross(u).norm();
    if (d > best) {
      best = d;
      i2 = i;
    }
  }
  if (!(best > tol)) return Degenerate("points are collinear");
  const Eigen::Vector3d w = (p_[i1] - p_[i0]).cross(p_[i2] - p_[i0]).normalized();
  std::uint32_t i3 = i0;
  best = -1.0;
  for (std::uint32_t i = 0; i < n; ++i) {
    const double d = std::abs(w.dot(p_[i] - p_[i0]));
    if (d > best) {
      best = d;
      i3 = i;
    }
  }
  if (!(best > tol)) return Degenerate("points are coplanar");
  if (w.dot(p_[i3] - p_[i0]) > 0.0) std::swap(i1, i2);  // i3 must lie below (i0, i1, i2)

  Status s = BuildSimplex(i0, i1, i2, i3);
  while (s.ok() && num_work_ > 0) {
    const std::int32_t f = work_[--num_work_];
    facet_[f].queued = 0;
    if (!facet_[f].alive || facet_[f].head == kNone) continue;
    s = AddPoint(f);
  }
  if (!s.ok()) {
    Clear();
    return s;
  }
  Finish();
  return Status::Ok();
}

Status Quickhull::BuildSimplex(std::uint32_t a, std::uint32_t b, std::uint32_t c,
                               std::uint32_t d) {
  const std::uint32_t tri[4][3] = {{a, b, c}, {a, d, b}, {b, d, c}, {c, d, a}};
  std::int32_t ids[4];
  for (int k = 0; k < 4; ++k) {
    ids[k] = AllocFacet();
    Facet& F = facet_[ids[k]];
    F.queued = 0;
    Plane pl;
    if (ids[k] == kNone || !MakePlane(tri[k][0], tri[k][1], tri[k][2], pl)) {
      return Internal("quickhull: initial simplex is degenerate");
    }
    F.n = pl.n;
    F.d = pl.d;
    for (int e = 0; e < 3; ++e) F.v[e] = tri[k][e];
  }
  for (int k = 0; k < 4; ++k) {
    Facet& F = facet_[ids[k]];
    for (int e = 0; e < 3; ++e) {
      const std::uint32_t va = F.v[e], vb = F.v[(e + 1) % 3];
      F.nb[e] = kNone;
      for (int g = 0; g < 4; ++g) {
        if (g == k) continue;
        const Facet& G = facet_[ids[g]];
        for (int j = 0; j < 3; ++j) {
          if (G.v[j] == vb && G.v[(j + 1) % 3] == va) F.nb[e] = ids[g];
        }
      }
    }
  }
  for (std::uint32_t i = 0; i < n_; ++i) {
    if (i == a || i == b || i == c || i == d) continue;
    for (int k = 0; k < 4; ++k) {
      const Facet& F = facet_[ids[k]];
      const double dist = F.n.dot(p_[i]) + F.d;
      if (dist > eps_) {
        AddOutside(ids[k], i, dist);
        break;
      }
    }
  }
  for (int k = 0; k < 4; ++k) {
    if (facet_[ids[k]].head != kNone) Push(ids[k]);
  }
  return Status::Ok();
}

bool Quickhull::ComputeHorizon(std::int32_t f0, const Eigen::Vector3d& p) {
  num_visible_ = 0;
  num_horizon_ = 0;
  facet_[f0].stamp = stamp_;
  facet_[f0].visible = 1;
  visible_[num_visible_++] = f0;
  std::size_t nd = 0;
  dfs_[nd++] = DfsFrame{f0, 0, 0, 3};
  // Depth-first walk over the visible facets, turning counter-clockwise inside each facet and
  // entering a neighbour just after the shared edge: for a disc-shaped visible region this emits
  // the horizon edges in order around the boundary.
  while (nd > 0) {
    DfsFrame& fr = dfs_[nd - 1];
    if (fr.k == fr.count) {
      --nd;
      continue;
    }
    const int e = (fr.start + fr.k) % 3;
    ++fr.k;
    const Facet& F = facet_[fr.f];
    const std::uint32_t va = F.v[e], vb = F.v[(e + 1) % 3];
    const std::int32_t g = F.nb[e];
    Facet& G = facet_[g];
    int j = -1;
    for (int t = 0; t < 3; ++t) {
      if (G.v[t] == vb && G.v[(t + 1) % 3] == va) j = t;
    }
    if (j < 0) return false;  // inconsistent neighbourhood: treat like a non-disc horizon
    if (G.stamp != stamp_) {
      G.stamp = stamp_;
      G.visible = (G.n.dot(p) + G.d > eps_) ? 1 : 0;
      if (G.visible) {
        visible_[num_visible_++] = g;
        dfs_[nd++] = DfsFrame{g, static_cast<std::uint8_t>((j + 1) % 3), 0, 2};
        continue;
      }
    }
    if (!G.visible) {
      if (num_horizon_ == horizon_.size()) return false;
      horizon_[num_horizon_++] = HorizonEdge{va, vb, g, j};
    }
  }
  return true;
}

Status Quickhull::AddPoint(std::int32_t f0) {
  const auto pi = static_cast<std::uint32_t>(facet_[f0].far);
  const Eigen::Vector3d p = p_[pi];
  ++stamp_;
  bool ok = ComputeHorizon(f0, p);
  const std::size_t m = num_horizon_;
  if (ok && m < 3) ok = false;
  if (ok) {
    ++mark_stamp_;
    for (std::size_t k = 0; k < m && ok; ++k) {
      const HorizonEdge& h = horizon_[k];
      if (mark_[h.a] == mark_stamp_ || h.b != horizon_[(k + 1) % m].a) ok = false;
      mark_[h.a] = mark_stamp_;
    }
  }
  for (std::size_t k = 0; k < m && ok; ++k) {
    ok = MakePlane(horizon_[k].a, horizon_[k].b, pi, new_plane_[k]);
  }
  if (!ok) {
    RemoveOutside(f0, pi);
    ++skipped_;
    if (facet_[f0].head != kNone) Push(f0);
    return Status::Ok();
  }
  const std::size_t available = num_free_ + num_visible_ + (facet_.size() - facet_high_);
  if (available < m) {
    return ResourceExhausted("quickhull: facet capacity %zu exhausted (%zu dropped)",
                             facet_.size(), m - available);
  }

  std::size_t np = 0;
  for (std::size_t k = 0; k < num_visible_; ++k) {
    const std::int32_t vf = visible_[k];
    for (std::int32_t i = facet_[vf].head; i != kNone; i = next_[i]) {
      if (static_cast<std::uint32_t>(i) != pi) pending_[np++] = static_cast<std::uint32_t>(i);
    }
    facet_[vf].alive = 0;
    facet_[vf].head = kNone;
    free_[num_free_++] = vf;
  }

  // New cone of facets (a_k, b_k, p). Edge 0 faces the old neighbour, edge 1 (b_k -> p) the
  // next new facet, edge 2 (p -> a_k) the previous one.
  // visible_ is no longer needed: it now holds the id of the k-th new facet.
  for (std::size_t k = 0; k < m; ++k) visible_[k] = AllocFacet();  // `available` checked above
  for (std::size_t k = 0; k < m; ++k) {
    const HorizonEdge& h = horizon_[k];
    const std::int32_t id = visible_[k];
    Facet& F = facet_[id];
    F.v[0] = h.a;
    F.v[1] = h.b;
    F.v[2] = pi;
    F.n = new_plane_[k].n;
    F.d = new_plane_[k].d;
    F.nb[0] = h.nb;
    F.nb[1] = visible_[(k + 1) % m];
    F.nb[2] = visible_[(k + m - 1) % m];
    facet_[h.nb].nb[h.nb_edge] = id;
  }

  for (std::size_t t = 0; t < np; ++t) {
    const std::uint32_t q = pending_[t];
    const Eigen::Vector3d& x = p_[q];
    for (std::size_t k = 0; k < m; ++k) {
      const Facet& F = facet_[visible_[k]];
      const double dist = F.n.dot(x) + F.d;
      if (dist > eps_) {
        AddOutside(visible_[k], q, dist);
        break;
      }
    }
  }
  for (std::size_t k = 0; k < m; ++k) {
    if (facet_[visible_[k]].head != kNone) Push(visible_[k]);
  }
  return Status::Ok();
}

void Quickhull::Finish() {
  double vol6 = 0.0;
  double area2 = 0.0;
  num_facets_ = 0;
  ++mark_stamp_;
  for (std::size_t s = 0; s < facet_high_; ++s) {
    const Facet& F = facet_[s];
    if (!F.alive) continue;
    const Eigen::Vector3d& a = p_[F.v[0]];
    const Eigen::Vector3d& b = p_[F.v[1]];
    const Eigen::Vector3d& c = p_[F.v[2]];
    vol6 += a.dot(b.cross(c));
    area2 += (b - a).cross(c - a).norm();
    HullFacet& out = out_facets_[num_facets_++];
    for (int e = 0; e < 3; ++e) {
      out.v[e] = F.v[e];
      mark_[F.v[e]] = mark_stamp_;
    }
    out.normal = F.n;
    out.offset = F.d - F.n.dot(center_);
  }
  num_vertices_ = 0;
  for (std::uint32_t i = 0; i < n_; ++i) {
    if (mark_[i] == mark_stamp_) vertices_[num_vertices_++] = i;
  }
  volume_ = vol6 / 6.0;
  area_ = 0.5 * area2;
}

}  // namespace gw
