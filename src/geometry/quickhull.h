#pragma once
/// \file
/// 3-D convex hull by quickhull (Barber, Dobkin, Huhdanpaa, ACM TOMS 1996), triangulated,
/// allocation-free after Init, bounded capacity.
///
/// The hull is kept as a closed, consistently oriented triangle mesh. Coplanar neighbouring
/// triangles are NOT merged: a unit cube yields 12 triangles, and a face with extra points on it
/// may be split into more triangles with the same plane.
///
/// Numerics: the input is converted to double and shifted by its first point. A point counts as
/// "outside" a facet when its distance exceeds eps = 3 * DBL_EPSILON *
/// (max|x| + max|y| + max|z|) of the shifted coordinates (qhull's rounding bound), so points on
/// or within eps of the hull surface never become vertices. Degeneracy (duplicates, collinear,
/// coplanar) is judged against tol = max(kDegenerateRel * bounding-box diagonal,
/// kFloatResolution * max |input coordinate|): the largest distance of a point from the line
/// (plane) of the initial simplex must exceed tol, so sets that are flat only up to the float
/// rounding of their coordinates count as coplanar. If inserting a point would make the visible
/// region something other than a disc (possible only within rounding of a degenerate
/// configuration) the point is skipped and counted in skipped_points(); it then lies within
/// rounding distance of the hull.
///
/// Complexity: O(n log n) expected (random or typical scanned input), O(n^2) worst case
/// (e.g. all points on a sphere in adversarial order). Memory: BytesPerPoint() = 400 bytes of
/// the arena per max_points (facet capacity 2 * max_points), nothing per call.
///
/// Outside sets (Barber et al.): a point is assigned to the facet it is furthest above among the
/// initial four, later among the facets that replace its facet; facets are processed first-in
/// first-out, each time adding the furthest point of the facet's outside set.

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <span>

#include "core/arena.h"
#include "core/status.h"

namespace gw {

/// One triangular hull facet. Outward plane: normal.dot(x) + offset <= 0 inside. `v` are indices
/// into the input span of the last Compute, counter-clockwise seen from outside. |normal| == 1.
struct HullFacet {
  std::uint32_t v[3];
  Eigen::Vector3d normal;
  double offset;
};

class Quickhull {
 public:
  /// Relative tolerance (to the bounding-box diagonal) below which the input is degenerate.
  static constexpr double kDegenerateRel = 1e-9;
  /// Float input resolution (4 * FLT_EPSILON) relative to the largest absolute coordinate.
  static constexpr double kFloatResolution = 4.0 * 1.1920928955078125e-07;
  /// Largest supported capacity (facet ids are 32-bit signed).
  static constexpr std::size_t kMaxCapacity = std::size_t{1} << 28;

  /// Sizes all work memory for up to max_points input points (facets, horizon, outside sets ...).
  /// Errors: kInvalidArgument if max_points > kMaxCapacity; the arena's kResourceExhausted.
  /// O(max_points).
  [[nodiscard]] Status Init(Arena& arena, std::size_t max_points);

  /// Computes the convex hull of pts (metres). Errors, each leaving volume()==area()==0 and no
  /// facets or vertices:
  ///  - more than max_points points -> kResourceExhausted (nothing computed, points() empty);
  ///  - a non-finite coordinate -> kInvalidArgument (points() empty);
  ///  - degenerate input (fewer than 4 points, all coincident, collinear, coplanar) ->
  ///    kFailedPrecondition with a message naming the degeneracy (points() == pts);
  ///  - facet capacity exhausted (cannot happen for a well-formed hull, F <= 2n-4) ->
  ///    kResourceExhausted;
  ///  - Init missing or done with a sizing arena -> kFailedPrecondition.
  /// Complexity O(n log n) expected, O(n^2) worst; no allocation.
  [[nodiscard]] Status Compute(std::span<const Eigen::Vector3f> pts);

  /// Hull volume in m^3 (0 if the last Compute failed).
  double volume() const { return volume_; }
  /// Hull surface area in m^2 (0 if the last Compute failed, including flat input).
  double area() const { return area_; }
  /// Triangular facets of the hull (empty if the last Compute failed).
  std::span<const HullFacet> facets() const { return {out_facets_.data(), num_facets_}; }
  /// The input of the last Compute (the caller's memory; it must outlive its use here).
  std::span<const Eigen::Vector3f> points() const { return points_; }
  /// Indices of hull vertices, each once, ascending.
  std::span<const std::uint32_t> vertex_indices() const {
    return {vertices_.data(), num_vertices_};
  }
  /// True if x is inside or on the hull within eps (all facets: normal.dot(x) + offset <= eps).
  /// False if there is no hull. O(facets).
  bool Contains(const Eigen::Vector3d& x, double eps = 1e-12) const;

  /// Points skipped because inserting them would break the surface topology (see \file).
  std::size_t skipped_points() const { return skipped_; }
  std::size_t max_points() const { return max_points_; }
  /// Facet capacity (2 * max_points, at least 4).
  std::size_t max_facets() const { return facet_.size(); }
  /// Arena bytes Init needs per point (excluding alignment padding).
  static std::size_t BytesPerPoint();

 private:
  // Working facet. Edge i runs v[i] -> v[(i+1)%3]; nb[i] is the facet across it.
  struct Facet {
    Eigen::Vector3d n;
    double d;
    double far_dist;
    std::uint32_t v[3];
    std::int32_t nb[3];
    std::uint8_t nbe[3];  // index of the shared edge inside nb[i]
    std::int32_t head;    // first point of the outside set, -1 if empty
    std::int32_t far;     // furthest outside point, -1 if empty
    std::uint32_t stamp;
    std::uint8_t alive, visible, queued;
  };
  struct HorizonEdge {
    std::uint32_t a, b;  // a -> b as seen in the visible facet
    std::int32_t nb;     // the non-visible facet across the edge
    std::uint8_t nb_edge;
  };
  struct DfsFrame {
    std::int32_t f;
    std::uint8_t start, k, count;
  };
  struct Plane {
    Eigen::Vector3d n;
    double d;
  };

  void Clear();
  Status Degenerate(const char* what);
  Status BuildSimplex(std::uint32_t i0, std::uint32_t i1, std::uint32_t i2, std::uint32_t i3);
  // Inserts the furthest point of facet f, or skips it (counted in skipped_) if its visible
  // region is not a disc. Errors: facet capacity.
  Status AddPoint(std::int32_t f);
  bool ComputeHorizon(std::int32_t f0, const Eigen::Vector3d& p);
  bool MakePlane(std::uint32_t a, std::uint32_t b, std::uint32_t c, Plane& out) const;
  std::int32_t AllocFacet();
  void AddOutside(std::int32_t f, std::uint32_t i, double dist);
  void RemoveOutside(std::int32_t f, std::uint32_t i);
  void Push(std::int32_t f);
  void Finish();

  std::size_t max_points_ = 0;
  std::span<Eigen::Vector3d> p_;   // shifted double copies of the input
  std::span<std::int32_t> next_;   // outside-set links
  std::span<std::uint32_t> mark_;  // per-point stamp
  std::span<std::uint32_t> pending_;
  std::span<Facet> facet_;
  std::span<std::int32_t> free_;
  std::span<std::int32_t> visible_;
  std::span<DfsFrame> dfs_;
  std::span<std::int32_t> work_;
  std::span<HorizonEdge> horizon_;
  std::span<Plane> new_plane_;
  std::span<HullFacet> out_facets_;
  std::span<std::uint32_t> vertices_;

  std::span<const Eigen::Vector3f> points_;
  Eigen::Vector3d center_ = Eigen::Vector3d::Zero();
  double eps_ = 0.0;
  std::size_t n_ = 0;
  std::size_t facet_high_ = 0;  // slots [0, facet_high_) have been used
  std::size_t num_free_ = 0;
  std::size_t num_work_ = 0;
  std::size_t work_head_ = 0;
  std::size_t num_visible_ = 0;
  std::size_t num_horizon_ = 0;
  std::uint32_t stamp_ = 0;
  std::uint32_t mark_stamp_ = 0;
  std::size_t skipped_ = 0;

  double volume_ = 0.0;
  double area_ = 0.0;
  std::size_t num_facets_ = 0;
  std::size_t num_vertices_ = 0;
};

}  // namespace gw
