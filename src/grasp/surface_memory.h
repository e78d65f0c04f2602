#pragma once
/// \file
/// SurfaceMemory: where an object's surface was, around one fingertip, before the hand acted on
/// it. A fixed-capacity table of kSurfaceCellSize cubes (camera frame), each holding the mean
/// of the object points that fell in it over the frames added. The object is motionless before
/// contact (the paper's t0), so averaging over frames brings a cell's depth noise (σ_z ≈ 1 mm
/// at 0.8 m for one point) down by √samples; a cell counts once it has kMinCellSamples samples.
/// FingertipContact remembers one per fingertip and asks, after contact, how far the fingertip
/// sphere reaches past the remembered surface (SurfaceDistance < radius): a rigid fingertip
/// there means the surface has given way.
/// Errors: none; a point whose cell finds no free slot (the table full) or whose coordinates
/// are outside the cell index range (±32767 cells, ±98 m) is not stored and is counted in
/// dropped(), never silently lost.
/// Memory: inline, kSurfaceCells × 20 bytes (10 KB). Complexity: Add O(points) (open
/// addressing, load ≤ 1), NearestDistance and SurfaceDistance O(kSurfaceCells). Never
/// allocates.

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include <Eigen/Core>

#include "geometry/point.h"

namespace gw {

/// Slots of a SurfaceMemory (a power of two).
inline constexpr std::size_t kSurfaceCells = 512;
/// m: edge of a remembered cell. 3 mm: about two voxels of the object cloud at 0.8 m, so a
/// cell gets a point in most frames; 512 cells cover ~4600 mm² of surface (a disc of ~38 mm).
inline constexpr float kSurfaceCellSize = 0.003f;
/// Samples before a cell counts (its mean has ~1/√3 of one point's noise or less).
inline constexpr int kMinCellSamples = 3;

/// m: the cells within this of the nearest one give SurfaceDistance's plane (a fingertip's
/// contact patch; a plane across a 35 mm cup's curvature lies ~0.5 mm inside it).
inline constexpr float kPlaneRadius = 0.008f;
/// Fewest cells for SurfaceDistance's plane.
inline constexpr int kMinPlaneCells = 5;
/// m: SurfaceDistance fills a hole in the memory (the surface under an approaching finger,
/// which the finger hides from the camera and the hand filter cuts around its tip) from the
/// cells up to this far around it: a 12 mm fingertip sphere, the hand filter's 8 mm margin and
/// a cell.
inline constexpr float kFillRadius = 0.025f;
/// m: ... those within this of the local plane (the same surface: a box's side face beyond an
/// edge lies centimetres off the top face's plane).
inline constexpr float kFillTolerance = 0.004f;

class SurfaceMemory {
 public:
  /// Forgets every cell and the dropped count.
  void Clear();
  /// Adds the valid points within `radius` (m) of `centre` to their cells.
  void Add(std::span<const Point> points, const Eigen::Vector3f& centre, float radius);
  /// Distance (m) from p to the nearest mean of a cell with at least kMinCellSamples samples;
  /// kNone if there is none.
  [[nodiscard]] float NearestDistance(const Eigen::Vector3f& p) const;
  /// Signed distance (m, > 0 on the viewpoint's side) from p to the remembered surface near
  /// it: the plane fitted (sample-weighted centroid and PCA normal, turned towards `viewpoint`)
  /// to the counted cells within kPlaneRadius of the counted cell nearest to p. Why not NearestDistance: the
  /// nearest of the dozens of noisy cell means under a fingertip is biased towards it by ~2σ
  /// of a cell (a 1.5 mm pinch read 2.4 mm); the plane averages them. Where that plane is
  /// nearer than NearestDistance(p), p is over a hole in the memory, beside the patch's edge or
  /// behind the surface: over a hole (p on the viewpoint's side of the plane, and counted cells
  /// within kFillTolerance of the plane and kFillRadius of p's foot on it in all four quadrants
  /// around the foot) the distance is to the plane of those cells; otherwise it is
  /// NearestDistance(p), since p is not under the extension of the plane (beside the edge) or
  /// not over this face (behind it: a fingertip on a thin plate's hidden far side).
  /// kNone if fewer than kMinPlaneCells cells are there. O(kSurfaceCells).
  [[nodiscard]] float SurfaceDistance(const Eigen::Vector3f& p,
                                      const Eigen::Vector3f& viewpoint) const;
  /// Cells in use (with any number of samples), and points not stored since Clear.
  [[nodiscard]] std::size_t cells() const { return used_; }
  [[nodiscard]] std::size_t dropped() const { return dropped_; }

  static constexpr float kNone = 1e30f;

 private:
  struct Cell {
    std::array<std::int16_t, 3> key;
    std::uint16_t samples;  // 0 = free slot
    Eigen::Vector3f sum;
  };
  // The counted cell nearest to p (nullptr if none) and its squared distance.
  [[nodiscard]] const Cell* Nearest(const Eigen::Vector3f& p, float& d2) const;
  std::array<Cell, kSurfaceCells> cells_{};
  std::size_t used_ = 0;
  std::size_t dropped_ = 0;
};

}  // namespace gw
