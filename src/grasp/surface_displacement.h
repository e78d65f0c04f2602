#pragma once
/// \file
/// SurfaceDisplacement: how far, in millimetres, the object's SEEN surface has moved from where
/// it was before the hand acted on it, with the object's rigid motion taken out — the physical
/// quantity "deformed" means (the truth's own definition: some surface point displaced by
/// deformation.threshold_mm, 3 mm). A deformation channel (deformation_decision.h).
///
/// Reference (before the contact latch, the paper's t0: the object is still): P^O's points go
/// into cells of `cell` metres (camera frame; larger for an object beyond ~0.8 m, see
/// kCellPerSigma); a reference cell is the mean of every point that
/// fell in it over the pre-contact frames and counts once seen in kMinReferenceFrames frames.
/// Points within `hand_margin` of the hand's posed link shapes (HandPose::shapes) are never
/// remembered: an approaching finger, its veil and the hand filter's cut around it are not the
/// object's surface.
/// Measurement (every frame): the current points are binned the same way ("current cells");
/// cells within `hand_margin` of the hand are dropped (hidden by or cut around a finger NOW). A
/// current cell is compared only where the surface is seen both then and now: it must fall,
/// after the rigid motion, within one cell (26-neighbourhood, at most `gate` from the mean) of a
/// counted reference cell whose local plane (PCA of the reference cells around it) is defined
/// and whose normal agrees with the current cell's own within kMaxNormalAngle (a side of a box
/// turned into view lies next to the old top face's edge but is no displacement of it). Its
/// displacement is the signed distance from the current cell mean to that plane.
/// Rigid motion: a robust point-to-plane ICP (Geman–McClure weights of scale `robust_scale`,
/// `icp_iterations` Gauss–Newton steps, centred on the correspondences, damped), warm-started
/// from the previous frame's pose: a lifted, slid or turned object is aligned back onto its
/// reference before anything is measured; a dent (residual ≫ robust_scale) barely pulls the fit.
/// A smooth deformation is partly a rigid motion (a plate's bend is partly a tilt), so the fit
/// takes up some of it: the motion is applied only once it explains the surface — the fitted
/// pose puts ≥ 70 % of the co-visible cells within 1 mm (or the noise floor) of their planes and
/// the still pose puts fewer than half as many cells as the fit pairs there (an object that slid
/// along its own faces overlaps its old place with a shrinking part the still pose still
/// explains) — and the palm has moved 2 mm since the latch
/// (the arm carries the object) or the fitted motion moves the object by the threshold where
/// the fingertips are (it slips through a still hand) (moved(); it latches until Reset). A bend
/// leaves the held part where it was and the hand still; a lifted, slid or turned object moves
/// all of it. Until then each frame's fit starts from rest (a face that leaves a slide
/// unconstrained cannot drift it frame after frame) and, where the last frame's fit explained the
/// surface (70 % within 1 mm) and moved on by its step lies more than a cell from rest, from
/// that too, kept only where it puts 9/8 as many cells within 1 mm of their planes (a block
/// sliding along its own face reads as still until it turns, and by then the fit from rest has
/// centimetres and degrees to find at once), from then on from the last frame's pose
/// and from that pose moved on by the last frame's step (constant velocity: an object sliding
/// out of the hand, 1 cm a frame, is otherwise followed a step behind, and the lag reads as a
/// displacement of its whole surface); the prediction is kept only where it puts 9/8 as many
/// cells within 1 mm of their planes.
/// Displacement: cell displacements are averaged per reference cell and then over each cell's
/// 3×3×3 neighbourhood of measured reference cells ("patch", at least `min_patch_cells` of
/// them): displacement() = the largest |patch mean|. The patch averages the per-cell noise
/// (σ_z of a Kinect point ≈ 1.4 mm·z², fewer points per cell at range) so that a patch of ~1 cm²
/// reads a 3 mm motion with a noise floor far below it; a single mixed pixel cannot reach it.
/// Noise floor: before contact the same measurement against the reference being built (from
/// kMinReferenceFrames frames on, every 4th frame) reads only noise; its largest value is noise_floor(), and the
/// effective threshold is max(threshold, kFloorMargin × noise_floor()) (stated by
/// threshold_m()). A dent hidden under a fingertip is not seen: FingertipIndentation measures it
/// from the kinematics (fingertip_indentation.h).
/// Errors: none per frame (a frame without usable cells reads 0); points outside the cell index
/// range (±32767 cells) or beyond the table's capacity are counted in dropped(). Init:
/// kResourceExhausted from the arena, kInvalidArgument for a bad config (ValidateDisplacementConfig).
/// Memory: from the Arena at Init, two open-addressing tables of 2·max_cells slots
/// (~100 B per slot) plus index lists. Complexity per frame O(points + cells·(27 + shapes) +
/// icp_iterations·cells·27). Never allocates after Init.

#include <cstddef>
#include <cstdint>
#include <span>

#include <Eigen/Geometry>

#include "core/arena.h"
#include "core/status.h"
#include "geometry/point.h"
#include "kinematics/forward_kinematics.h"

namespace gw {

struct DisplacementConfig {
  /// mm: deformation.threshold_mm, a surface displaced this far (rigid motion out) is deformed.
  float threshold_mm = 3.0f;
  float cell = 0.005f;         ///< m: cell edge (reference and current) near the camera, in [0.002, 0.02]; larger at range (kCellPerSigma)
  float hand_margin = 0.010f;  ///< m beyond the hand's link shapes: not seen as the object, [0, 0.05]
  int min_patch_cells = 4;     ///< measured reference cells a patch needs, 1..27
  float robust_scale = 0.001f; ///< m: ICP Geman–McClure scale, (0, 0.02]
  int icp_iterations = 5;      ///< 0 = no rigid alignment, ..20
};

/// The cell grows with the range: cell(z) = max(`cell`, kCellPerSigma × σ_z(z)), at most
/// kMaxCell, with σ_z(z) = kAxialNoisePerM2 · z² the depth sensor's axial noise (a Kinect's,
/// Khoshelham & Elberink 2012: 1.4 mm at 1 m) at the object's range, the median depth of P^O in
/// the reference's first frame, fixed for the grasp. Beyond ~0.8 m a 5 mm cell is finer than
/// the depth noise and the disparity step (3.5 mm at 1.1 m): a flat face's points straddle two
/// layers of cells, its patches spread 1–2 mm out of their planes (λ0/Σλ 0.06–0.12 at 1.1 m),
/// fail the flatness bound, and nothing is measured. 5.5 σ_z is the 5 mm cell at 0.8 m; chosen
/// on the development suites (the 5 mm cell from 0.65 m on gave an early event there; from
/// 0.9 m on, less of the gain), never on a held-out one.
inline constexpr float kCellPerSigma = 5.5f;
inline constexpr float kAxialNoisePerM2 = 1.425e-3f;  ///< m of σ_z per m² of range
inline constexpr float kMaxCell = 0.02f;               ///< m

/// Frames a reference cell must be seen in before it counts.
inline constexpr int kMinReferenceFrames = 3;
/// Normals of a current cell and its reference cell must agree within this (degrees).
inline constexpr float kMaxNormalAngleDeg = 35.0f;
/// The effective threshold is at least this × the calibrated noise floor.
inline constexpr float kFloorMargin = 1.5f;

/// kInvalidArgument naming the bad field ("deformation.threshold_mm ...").
[[nodiscard]] Status ValidateDisplacementConfig(const DisplacementConfig& config);

class SurfaceDisplacement {
 public:
  /// Carves the tables for up to `max_cells` cells each (sizing and real passes alike) and
  /// stores `config` (validated). Resets.
  [[nodiscard]] Status Init(Arena& arena, const DisplacementConfig& config, std::size_t max_cells);
  /// A new grasp: no reference, identity motion, no floor.
  void Reset();

  /// One frame of P^O (`points`, camera frame) with the hand's pose. `remember`: before the
  /// contact latch (the reference grows and the noise floor is calibrated); false: after it
  /// (the reference is frozen, the rigid motion tracked). `viewpoint` orients the normals (the
  /// camera: the origin). Always succeeds; see the file comment.
  void Update(std::span<const Point> points, const HandPose& pose, bool remember,
              const Eigen::Vector3f& viewpoint);
  /// A frame without an object: displacement 0 this frame (reference and motion kept).
  void NoObject();

  /// m: the largest patch displacement this frame (0 when nothing is co-visible).
  [[nodiscard]] float displacement() const { return displacement_; }
  /// m: the largest displacement read before contact (noise only).
  [[nodiscard]] float noise_floor() const { return floor_; }
  /// m: max(threshold_mm / 1000, kFloorMargin × noise_floor()).
  [[nodiscard]] float threshold_m() const;
  /// After the latch and displacement() >= threshold_m().
  [[nodiscard]] bool displaced() const { return measuring_ && displacement_ >= threshold_m(); }
  /// Current cells compared with the reference this frame (the co-visible surface).
  [[nodiscard]] std::size_t covisible_cells() const { return covisible_; }
  /// Counted reference cells, and current cells dropped as the hand's this frame.
  [[nodiscard]] std::size_t reference_cells() const { return counted_; }
  [[nodiscard]] std::size_t hand_cells() const { return hand_cells_; }
  /// reference <- current: the object's rigid motion since the reference (inverse).
  [[nodiscard]] const Eigen::Isometry3f& reference_T_current() const { return motion_; }
  /// The object has moved rigidly since the latch (its motion is taken out of the measure).
  [[nodiscard]] bool moved() const { return moved_; }
  /// Forgets the last frame's step: the next frame's fit starts from the last pose only (tests
  /// compare the two starts with it).
  void ForgetStep() { step_ = Eigen::Isometry3f::Identity(); }
  /// Forgets the last frame's fit and step: the next frame's fit starts from rest only, as long
  /// as the object is not known to move (tests compare the starts with it).
  void ForgetMotion() {
    if (!moved_) last_motion_ = Eigen::Isometry3f::Identity();
    step_ = Eigen::Isometry3f::Identity();
  }
  /// m: this grasp's cell edge (CellAt the object's range; `cell` until the first reference frame).
  [[nodiscard]] float cell() const { return cell_; }
  /// m: the cell edge for an object at `depth` metres (see kCellPerSigma).
  [[nodiscard]] float CellAt(float depth) const;
  /// Points not binned since Reset (out of range or table full).
  [[nodiscard]] std::size_t dropped() const { return dropped_; }
  [[nodiscard]] const DisplacementConfig& config() const { return config_; }

  struct RefCell;
  struct CurCell;

 private:
  void BuildCurrent(std::span<const Point> points, const HandPose& pose, const Eigen::Vector3f& viewpoint);
  void Remember();
  void ReferenceNormals(const Eigen::Vector3f& viewpoint);
  // Pairs current cells with reference planes under `t` (reference <- current); returns the
  // count. Fills pair_cur_/pair_ref_.
  std::size_t Correspond(const Eigen::Isometry3f& t);
  void Align();
  // Largest |motion_·c − c| over the current pairs' cells.
  [[nodiscard]] float MotionSize() const;
  // The fitted motion moves the surface by more than the inlier band, puts ≥ 70 % of the
  // co-visible cells within that band of their planes, and the still pose leaves < 50 % there:
  // a rigid motion, not a deformation that a tilt partly fits. Leaves the still pose's pairs.
  // Pairs the cells under t; the count of pairs within the inlier band.
  std::size_t InBand(const Eigen::Isometry3f& t);
  [[nodiscard]] bool RigidMotionExplains();
  // The displacement under `t`: Correspond(t), then MeasurePairs.
  float Measure(const Eigen::Isometry3f& t);
  // The displacement of the pairs Correspond made last (the largest patch mean).
  float MeasurePairs();

  DisplacementConfig config_;
  std::span<RefCell> ref_;
  std::span<CurCell> cur_;
  std::span<std::uint32_t> ref_used_, cur_used_;
  std::span<std::uint32_t> pair_cur_, pair_ref_;
  std::span<float> pair_d_;
  std::size_t ref_count_ = 0, cur_count_ = 0, pairs_ = 0;
  std::size_t counted_ = 0, covisible_ = 0, hand_cells_ = 0, dropped_ = 0;
  std::uint32_t stamp_ = 0;
  int frames_ = 0;
  float cell_ = 0.005f;
  bool measuring_ = false;
  bool moved_ = false;  // the object moves rigidly: its fitted motion is taken out
  bool fit_explained_ = false;  // the last frame's fit put >= 70 % of its pairs in band
  Eigen::Vector3f palm_at_latch_ = Eigen::Vector3f::Zero();
  bool normals_current_ = false;
  Eigen::Isometry3f motion_ = Eigen::Isometry3f::Identity();
  Eigen::Isometry3f last_motion_ = Eigen::Isometry3f::Identity();  // motion_ of the last measured frame
  Eigen::Isometry3f step_ = Eigen::Isometry3f::Identity();         // last_motion_ of the frame before⁻¹ · last_motion_
  float displacement_ = 0.0f;
  float floor_ = 0.0f;
};

}  // namespace gw
