#pragma once
/// \file
/// PipelineConfig: every parameter and capacity of the per-frame pipeline, with the paper's
/// defaults. Pure data; the YAML file that fills it is read at the edge (drivers/config/).
/// `ValidatePipelineConfig` gives the first out-of-range field by name.

#include <Eigen/Geometry>
#include <cstddef>

#include "core/status.h"
#include "geometry/point.h"
#include "grasp/deformation_detector.h"
#include "grasp/deformation_fsm.h"
#include "grasp/fingertip_contact.h"
#include "grasp/delta_modulator.h"
#include "grasp/grasp_evaluation.h"
#include "grasp/plate_bend.h"
#include "grasp/signature.h"
#include "grasp/surface_displacement.h"
#include "perception/euclidean_segmenter.h"
#include "perception/supervoxel_segmenter.h"
#include "perception/hand_crop.h"
#include "perception/hand_link_filter.h"
#include "perception/table_removal.h"
#include "perception/workspace.h"
#include "tracking/pose_particle_filter.h"

namespace gw {

/// The ObjectSegmenter backends (`segmenter.kind`); the names are the YAML values.
/// The paper's tracker on P^O (tracking/pose_particle_filter.h) as the pipeline runs it: off by
/// default (its figures are in the README); the keys the configuration file sets (tracker.*),
/// the rest of TrackerConfig at its defaults.
struct TrackingConfig {
  bool enabled = false;
  std::uint32_t max_particles = 500;
  std::uint32_t min_particles = 50;
  float epsilon = 0.2f;
  KldZMode z_mode = KldZMode::kFox;
  std::uint32_t reference_points = 256;
  float process_noise_position_m = 0.001f;  ///< per frame
  float process_noise_rotation_rad = 0.008f;  ///< per frame
  std::uint32_t lost_frames = 10;
  /// The motion model's noise grows ×2 per frame (up to max_noise_scale) while the estimate
  /// explains less than this share of the observed reference points (the object slipped away).
  float tracking_inlier_fraction = 0.8f;
  float max_noise_scale = 16.0f;
  bool replace_target = true;  ///< the paper's Γ(t−1) < γ(t) rule
  /// Gauss–Newton steps that align the estimate to the frame's surface (the filter's step 4b,
  /// tracking/pose_refiner.h), 0..20; 0: the paper's estimate, the particles' mean.
  std::uint32_t refine_iterations = 0;
  /// γ(t) > Γ(t−1) (the frame the target rule fires) pulses the FSM as a deformation channel
  /// (grasp/deformation_decision.h kChannelGamma); off: reported only (CSV), as the paper's other
  /// appearance cues.
  bool gamma_pulses = false;
};
inline constexpr const char* kKldZModeNames[] = {"fox", "pcl"};
/// The filter's configuration from the pipeline's.
[[nodiscard]] TrackerConfig ToTrackerConfig(const TrackingConfig& c);

enum class SegmenterKind : std::uint8_t { kEuclidean = 0, kSupervoxel = 1 };
inline constexpr const char* kSegmenterKindNames[] = {"euclidean", "supervoxel"};

struct CapacityConfig {
  std::size_t max_crop_points = 120000;  ///< points inside the workspace sphere
  std::size_t max_voxels = 60000;        ///< after the voxel grid (scene, before table removal)
  std::size_t max_object_points = 10000; ///< P^O (a sponge at 0.8 m: ~800; hull work memory ~400 B/point)
  /// 5 mm cells of the displacement channel's reference and of each frame (~220 B each): a
  /// 25 x 9 cm plate seen face-on is ~900.
  std::size_t max_surface_cells = 4096;
};

struct CurvatureConfig {
  /// m: neighbourhood radius r of Eq. 9. Sized to the fingertip dents the monitor must see
  /// (Gaussian dents of sigma 1.2-1.8 cm under a 1.2 cm fingertip): a neighbourhood has to span
  /// the dent's curved core. Per-point noise falls like 1/r² (c ≈ 2σ_z²/r² on a plane) while a
  /// dent's c grows like r²: at 1.5 cm a 6 mm brick dent (c ≈ 0.002) was below the noise
  /// (0.007); at 2.5 cm the noise is ~0.0025 and the dent ~3x larger.
  float radius = 0.025f;
  int min_neighbors = 8;     ///< fewer -> the point gets no curvature
  /// Curvature is evaluated at the centroids of a voxel grid over P^O with leaf = this × the
  /// workspace leaf (neighbourhoods still use every point of P^O). 1 = at every point of P^O (the
  /// paper). 3 (~6 mm apart) cuts the stage 4x and gives less correlated histogram samples.
  float query_leaf_factor = 3.0f;
};

struct PipelineConfig {
  Intrinsics intrinsics;
  float depth_scale = 1000.0f;  ///< raw depth units per metre (OpenNI: mm)
  /// Camera <- hand base (Eq. 3). With an arm, the run loop composes Eq. 15 into it.
  Eigen::Isometry3f camera_T_base = Eigen::Isometry3f::Identity();
  WorkspaceConfig workspace;
  CropConfig crop;
  HandFilterConfig hand_filter;  ///< which points are the hand's own
  TableConfig table;
  SegmenterConfig segmenter;
  float segment_leaf_factor = 2.5f;  ///< linking distance >= this × voxel leaf
  /// Which ObjectSegmenter backend gives P^O. The supervoxel backend's voxel_resolution is the
  /// workspace leaf each frame (its seed_resolution at least that); its min_points,
  /// max_seed_distance and touch_distance are the segmenter's.
  SegmenterKind segmenter_kind = SegmenterKind::kEuclidean;
  SupervoxelConfig supervoxel;
  CurvatureConfig curvature;
  SignatureConfig signature;
  DeltaConfig delta;
  DetectorConfig detector;
  /// hold_frames 2 (paper: 3): with the shape channel and the calibrated μ + 4σ threshold a
  /// single noise pulse is rare after contact, and each frame of hold is a frame of latency
  /// (docs/decisions.md).
  FsmConfig fsm{2, 0};
  /// Deformation pulses count only once a fingertip has touched the object (FingertipContact's
  /// latched touched(): a fingertip sphere within contact.touch_gap of O(t)).
  bool deformation_requires_contact = true;
  /// No deformation pulses once the grasp has lost contact (GraspEvaluation's kContactLost fired
  /// on an earlier frame): a slipping or falling object changes its view, not its shape.
  bool deformation_ends_at_contact_loss = true;
  /// The fingertip–object contact test (gates deformation, ends reference tracking).
  FingertipContactConfig contact;
  /// The bend of a plate-like object (grasp/plate_bend.h): replaces the shape channel for plates.
  PlateBendConfig plate;
  /// The seen surface's displacement since t0, rigid motion out (grasp/surface_displacement.h):
  /// with the fingertip indentation, what decides `deformed` (deformation.threshold_mm).
  DisplacementConfig displacement;
  /// The appearance channels (the paper's Δ-modulated signature, the shape features, the plate
  /// bend) pulse the FSM too. Off: they are measured and reported (CSV) but do not decide: they
  /// react to fingers covering the object and to its rigid motion, not only to deformation.
  bool signature_pulses = false;
  /// Until fingertip contact the detector's reference follows the signature (the mean of the
  /// last detector.reference_frames frames; DeformationDetector step 6), so t0 is the moment
  /// of contact and the view changing as the hand approaches is not a deformation.
  bool reference_until_contact = true;
  GraspEvaluationConfig evaluation;
  CapacityConfig capacity;
  /// The KLD particle filter after segmentation (tracker.*): γ(t), Γ(t), the pose, tracking-lost.
  TrackingConfig tracking;
};

/// First invalid field, named, e.g. "curvature.radius must be in (0, 0.1] m".
[[nodiscard]] Status ValidatePipelineConfig(const PipelineConfig& cfg);

}  // namespace gw
