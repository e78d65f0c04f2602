#include "geometry/quickhull.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cfloat>
#include <cmath>

namespace gw {
namespace {

constexpr std::int32_t kNone = -1;

// Signed distance of x from the plane (n, d). Scalar on purpose: for 3-vectors it beats the
// SSE2 packet code Eigen emits at -O2 in the hot loops.
inline double Dist(const Eigen::Vector3d& n, double d, const Eigen::Vector3d& x) {
  return n.x() * x.x() + n.y() * x.y() + n.z() * x.z() + d;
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
  GW_RETURN_IF_ERROR(arena.Allocate(max_points, p_));
  GW_RETURN_IF_ERROR(arena.Allocate(max_points, next_));
  GW_RETURN_IF_ERROR(arena.Allocate(max_points, mark_));
  GW_RETURN_IF_ERROR(arena.Allocate(max_points, pending_));
  GW_RETURN_IF_ERROR(arena.Allocate(max_points, vertices_));
  GW_RETURN_IF_ERROR(arena.Allocate(max_points, horizon_));
  GW_RETURN_IF_ERROR(arena.Allocate(max_points, new_plane_));
  GW_RETURN_IF_ERROR(arena.Allocate(nf, facet_));
  GW_RETURN_IF_ERROR(arena.Allocate(nf, free_));
  GW_RETURN_IF_ERROR(arena.Allocate(nf, visible_));
  GW_RETURN_IF_ERROR(arena.Allocate(nf, work_));
  GW_RETURN_IF_ERROR(arena.Allocate(nf, dfs_));
  GW_RETURN_IF_ERROR(arena.Allocate(nf, out_facets_));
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
  work_head_ = 0;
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
    if (Dist(f.normal, f.offset, x) > eps) return false;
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
  n *= 1.0 / len;
  out.n = n;
  out.d = -n.dot((pa + pb + pc) / 3.0);
  return true;
}

std::int32_t Quickhull::AllocFacet() {
  std::int32_t id;
  if (num_free_ > 0) {
    // A slot freed during this Compute: its queued flag is kept, because a stale work-queue
    // entry for the slot now stands for the new facet.
    id = free_[--num_free_];
  } else if (facet_high_ < facet_.size()) {
    id = static_cast<std::int32_t>(facet_high_++);
    facet_[id].queued = 0;  // first use in this Compute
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
  return id;
}

void Quickhull::AddOutside(std::int32_t f, std::uint32_t i, double dist) {
  Facet& F = facet_[f];
  next_[i] = F.head;
  F.head = static_cast<std::int32_t>(i);
  // far_dist starts at 0 and every added dist exceeds eps > 0: no kNone test needed.
  const bool further = dist > F.far_dist;
  F.far = further ? static_cast<std::int32_t>(i) : F.far;
  F.far_dist = further ? dist : F.far_dist;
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
      const double d = Dist(F.n, F.d, p_[k]);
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
  // FIFO ring; each slot is queued at most once, so num_work_ <= facet_.size().
  work_[(work_head_ + num_work_) % work_.size()] = f;
  ++num_work_;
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

  // Work relative to the first point: coordinates become as small as the extent, which keeps
  // rounding proportional to the object rather than to its distance from the camera.
  center_ = pts[0].cast<double>();
  // Initial simplex (Barber et al. section 4): extreme points on the axes, the most distant pair,
  // then the point furthest from their line, then the point furthest from that plane.
  std::uint32_t ext[6] = {0, 0, 0, 0, 0, 0};
  double ext_val[6] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  for (std::uint32_t i = 0; i < n; ++i) {
    const Eigen::Vector3d q = pts[i].cast<double>() - center_;
    p_[i] = q;
    mark_[i] = 0;
    for (int a = 0; a < 3; ++a) {
      if (q[a] < ext_val[2 * a]) {
        ext_val[2 * a] = q[a];
        ext[2 * a] = i;
      }
      if (q[a] > ext_val[2 * a + 1]) {
        ext_val[2 * a + 1] = q[a];
        ext[2 * a + 1] = i;
      }
    }
  }
  const Eigen::Vector3d lo(ext_val[0], ext_val[2], ext_val[4]);
  const Eigen::Vector3d hi(ext_val[1], ext_val[3], ext_val[5]);
  mark_stamp_ = 0;
  stamp_ = 0;
  eps_ = 3.0 * DBL_EPSILON * lo.cwiseAbs().cwiseMax(hi.cwiseAbs()).sum();
  const double diag = (hi - lo).norm();
  if (!(diag > 0.0)) return Degenerate("all points coincide");
  const double absmax =
      std::max((lo + center_).cwiseAbs().maxCoeff(), (hi + center_).cwiseAbs().maxCoeff());
  const double tol = std::max({kDegenerateRel * diag, kFloatResolution * absmax, 10.0 * eps_});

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
    const double d2 = (p_[i] - p_[i0]).cross(u).squaredNorm();
    if (d2 > best) {
      best = d2;
      i2 = i;
    }
  }
  if (!(std::sqrt(best) > tol)) return Degenerate("points are collinear");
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
    const std::int32_t f = work_[work_head_];
    work_head_ = (work_head_ + 1) % work_.size();
    --num_work_;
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

Status Quickhull::BuildSimplex(std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t d) {
  const std::uint32_t tri[4][3] = {{a, b, c}, {a, d, b}, {b, d, c}, {c, d, a}};
  std::int32_t ids[4];
  for (int k = 0; k < 4; ++k) {
    ids[k] = AllocFacet();  // slots 0..3: facet_.size() >= 4
    Plane pl;
    if (ids[k] == kNone || !MakePlane(tri[k][0], tri[k][1], tri[k][2], pl)) {
      return Internal("quickhull: initial simplex is degenerate");
    }
    Facet& F = facet_[ids[k]];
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
          if (G.v[j] == vb && G.v[(j + 1) % 3] == va) {
            F.nb[e] = ids[g];
            F.nbe[e] = static_cast<std::uint8_t>(j);
          }
        }
      }
    }
  }
  for (std::uint32_t i = 0; i < n_; ++i) {
    if (i == a || i == b || i == c || i == d) continue;
    // The facet the point is furthest above (branch-free argmax: the winner is unpredictable).
    int best_k = 0;
    double best_d = Dist(facet_[ids[0]].n, facet_[ids[0]].d, p_[i]);
    for (int k = 1; k < 4; ++k) {
      const double dist = Dist(facet_[ids[k]].n, facet_[ids[k]].d, p_[i]);
      best_k = dist > best_d ? k : best_k;
      best_d = dist > best_d ? dist : best_d;
    }
    if (best_d > eps_) AddOutside(ids[best_k], i, best_d);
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
    const std::uint8_t j = F.nbe[e];
    Facet& G = facet_[g];
    if (G.stamp != stamp_) {
      G.stamp = stamp_;
      G.visible = (Dist(G.n, G.d, p) > eps_) ? 1 : 0;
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
    return ResourceExhausted("quickhull: facet capacity %zu exhausted (%zu dropped)", facet_.size(),
                             m - available);
  }

  std::size_t np = 0;
  for (std::size_t k = 0; k < num_visible_; ++k) {
    const std::int32_t vf = visible_[k];
    for (std::int32_t i = facet_[vf].head; i != kNone; i = next_[i]) {
      pending_[np] = static_cast<std::uint32_t>(i);
      np += static_cast<std::uint32_t>(i) != pi ? 1 : 0;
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
    F.nbe[0] = h.nb_edge;
    F.nbe[1] = 2;
    F.nbe[2] = 1;
    facet_[h.nb].nb[h.nb_edge] = id;
    facet_[h.nb].nbe[h.nb_edge] = 0;
  }

  for (std::size_t t = 0; t < np; ++t) {
    const std::uint32_t q = pending_[t];
    const Eigen::Vector3d& x = p_[q];
    // Assign to the new facet the point is furthest above (branch-free argmax over the
    // contiguous copies of the new planes), or drop it if it is above none.
    std::size_t best_k = 0;
    double best_d = Dist(new_plane_[0].n, new_plane_[0].d, x);
    for (std::size_t k = 1; k < m; ++k) {
      const double dist = Dist(new_plane_[k].n, new_plane_[k].d, x);
      best_k = dist > best_d ? k : best_k;
      best_d = dist > best_d ? dist : best_d;
    }
    if (best_d > eps_) AddOutside(visible_[best_k], q, best_d);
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
