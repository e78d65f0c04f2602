#pragma once
/// \file
/// Pipeline: one RGB-D frame + one joint sample in, the paper's measurements and the grasp
/// events out (Fig. 3's whole chain), with every buffer sized at construction.
///
///   depth ─▶ HandCrop ─▶ VoxelGrid ─▶ table out ─▶ hand points marked ─▶ ObjectSegmenter ─▶ P^O
///   depth, P^O ─▶ PoseParticleFilter (tracker.enabled): γ(t), Γ(t), the object's pose
///   joints ─▶ ForwardKinematics ─▶ Workspace, HandHull            │
///   P^O ─▶ ObjectHull, Intersection ─┐     P^O ─▶ curvature ─▶ Signature ─▶ DeformationDetector
///                                    └──────▶ GraspEvaluation ◀── DeformationFsm ◀┘
///
/// Memory: `Init` carves everything from the Arena (sizing pass first; see core/arena.h); Process
/// allocates nothing. Complexity per frame: O(crop pixels + P^O × curvature neighbours).
/// Errors from Process: kInvalidArgument for frames that do not match the config (sizes, joint
/// count) and for joint values beyond the hand's limits (CheckJoints: the frame is not
/// processed); stage failures that are facts about the scene (no object, hand out of view) are not
/// errors: they come back in FrameOutput::stage_status with the frame still measured.

#include <cstdint>
#include <span>

#include "app/pipeline_config.h"
#include "core/arena.h"
#include "core/fixed_vector.h"
#include "geometry/curvature.h"
#include "geometry/radius_search.h"
#include "geometry/voxel_grid.h"
#include "kinematics/forward_kinematics.h"
#include "kinematics/hand_model.h"
#include "tracking/pose_particle_filter.h"
#include "grasp/deformation_decision.h"
#include "grasp/finger_stall.h"
#include "grasp/fingertip_contact.h"
#include "grasp/grasp_cycle.h"
#include "grasp/fingertip_indentation.h"
#include "grasp/plate_bend.h"
#include "grasp/surface_displacement.h"
#include "grasp/object_hull.h"

namespace gw {

/// Monotonic nanoseconds, injected by the caller (the core reads no clock).
using NowFn = std::uint64_t (*)();

enum class Stage : std::uint8_t {
  kKinematics, kCrop, kVoxel, kTable, kHandFilter, kSegment, kTracker, kHulls, kCurvature, kMonitor, kCount
};
inline constexpr std::size_t kStageCount = static_cast<std::size_t>(Stage::kCount);
/// "kinematics", "crop", ...
const char* StageName(Stage s);

struct FrameInput {
  std::uint32_t frame = 0;
  std::span<const std::uint16_t> depth;  ///< width × height
  std::span<const std::uint8_t> rgb;     ///< empty or width × height × 3
  std::span<const float> joints;         ///< model's actuated order, rad
};

struct FrameCounts {
  std::uint32_t crop = 0, hand_marked = 0, voxels = 0, table_removed = 0, object = 0,
                curvature_valid = 0, dropped = 0;
};

struct FrameOutput {
  FrameMeasurements measurements;
  FixedVector<GraspEvent, 4> events;
  DetectorOutput detector;
  DeformationDecision decision;  ///< the pulse the FSM received, the channels raised, the gate
  FrameCounts counts;
  Workspace workspace;
  bool table_found = false;
  float fingertip_gap = FingertipContact::kNoGap;  ///< m, smallest fingertip–O gap (+inf: none)
  bool touching = false;    ///< a fingertip within contact.touch_gap of O this frame
  bool touched = false;     ///< a fingertip has touched O: the latch (the detector's t0 has passed)
  std::uint32_t stopped_tips = 0;  ///< fingertips stopped against the object (FingerStall::stopped)
  /// This frame ended the grasp (GraspCycle: evaluation.rearm_frames frames with the hand off the
  /// object): the pipeline was Reset after it, and the next frame starts a new grasp.
  bool grasp_ended = false;
  float indentation = 0.0f; ///< m, FingertipIndentation::indentation() (a tip past the remembered surface)
  bool indenting = false;   ///< indentation > contact.indent_depth: a deformation pulse
  float plate_bend = 0.0f;  ///< m, PlateBend::displacement() of a plate-like object (0: none)
  bool bending = false;     ///< plate_bend >= plate.bend: a deformation pulse
  float displacement = 0.0f;       ///< m, SurfaceDisplacement::displacement() (the seen surface since t0)
  float displacement_floor = 0.0f; ///< m, its noise floor calibrated before contact
  bool displaced = false;          ///< displacement >= the channel's threshold after contact: a pulse
  std::uint32_t covisible_cells = 0;  ///< cells compared with the reference this frame
  /// segmenter.kind supervoxel: supervoxels of the scene, and those merged into P^O (else 0).
  std::uint32_t supervoxels = 0;
  std::uint32_t object_supervoxels = 0;
  /// tracker.enabled: the particle filter's frame (γ(t) = particles, Γ(t), the pose of the
  /// reference, target_replaced, lost); tracker_on false and tracker zero otherwise, and on the
  /// frame that sets a target.
  bool tracker_on = false;
  TrackerOutput tracker;
  float curvature_mean = 0.0f;
  Status stage_status;  ///< first non-fatal stage problem of this frame (OK if none)
  std::uint64_t stage_ns[kStageCount] = {};
  std::uint64_t total_ns = 0;
};

class Pipeline {
 public:
  /// Seeds the supervoxel backend keeps (1024: a 0.15 m workspace at R_seed 1.5 cm is ~450
  /// cells; the adjacency bitset is 128 KiB).
  static constexpr std::size_t kMaxSupervoxels = 1024;
  /// `model` must outlive the pipeline. Validates the config. Sizing and real passes alike.
  [[nodiscard]] Status Init(const PipelineConfig& cfg, const HandModel& model, Arena& arena);
  void set_clock(NowFn now) { now_ = now; }
  /// Camera <- base for the following frames (Eq. 15 with an arm pose).
  void set_camera_T_base(const Eigen::Isometry3f& t) { cfg_.camera_T_base = t; }

  /// Processes one frame. See the file comment for errors.
  [[nodiscard]] Status Process(const FrameInput& in, FrameOutput& out);
  /// What Process says of a joint sample before processing it: kInvalidArgument naming the
  /// joint when the count is wrong or a value is not finite or beyond its URDF limits by more
  /// than kJointLimitMarginRad / kJointLimitMarginM (kinematics/forward_kinematics.h), so a
  /// caller can count such frames and go on. kFailedPrecondition before Init. O(joints).
  [[nodiscard]] Status CheckJoints(std::span<const float> joints) const;
  /// Forgets the reference signature and grasp state (a new grasp).
  [[nodiscard]] Status Reset();
  /// Init again with `cfg` (same model) over the memory the last real Init was given
  /// (arena_region()): a configuration change without a new allocation. The grasp state is
  /// reset. Errors: Init's (kResourceExhausted when `cfg`'s capacities do not fit the region:
  /// the pipeline must then be rebuilt with a config that fits before Process);
  /// kFailedPrecondition before a real Init. O(Init); allocation-free.
  [[nodiscard]] Status Rebuild(const PipelineConfig& cfg) {
    if (model_ == nullptr || arena_region_.data() == nullptr) return FailedPrecondition("pipeline: Rebuild before Init");
    Arena arena(arena_region_);
    return Init(cfg, *model_, arena);
  }
  /// From the start of this pipeline's memory to the end of the arena of the last real Init.
  [[nodiscard]] std::span<std::byte> arena_region() const { return arena_region_; }

  [[nodiscard]] const PipelineConfig& config() const { return cfg_; }
  [[nodiscard]] const HandPose& hand_pose() const { return pose_; }
  [[nodiscard]] std::span<const Point> object_points() const { return object_.span(); }
  /// The scene the segmenter was given by the last Process: the voxels after table removal, the
  /// hand's points marked kPointHand (empty when the frame stopped before segmentation).
  [[nodiscard]] std::span<const Point> segmenter_scene() const { return voxels_.span(); }
  /// segmenter.kind supervoxel: the backend, with the config and labels of its last Segment
  /// (tools: bench/pcl_peer). Not initialised with the Euclidean backend.
  [[nodiscard]] const SupervoxelSegmenter& supervoxel_segmenter() const { return supervoxels_; }
  /// The table plane in use (found by RANSAC within table.refit_every frames), or null.
  [[nodiscard]] const Plane* table_plane() const { return table_valid_ ? &table_plane_ : nullptr; }
  [[nodiscard]] std::span<const float> curvature() const;
  [[nodiscard]] const Signature& signature() const { return signature_; }
  /// The points the curvature of the last frame was evaluated at (same order as curvature()).
  [[nodiscard]] std::span<const Point> curvature_points() const { return curvature_points_; }

 private:
  std::uint64_t Now() const { return now_ != nullptr ? now_() : 0; }

  PipelineConfig cfg_;
  const HandModel* model_ = nullptr;
  NowFn now_ = nullptr;
  std::span<std::byte> arena_region_;
  HandPose pose_;
  SpanVector<Point> crop_;
  SpanVector<Point> voxels_;
  SpanVector<Point> object_;
  SpanVector<Point> curvature_queries_;
  std::span<float> curvature_;
  std::span<const Point> curvature_points_;
  std::size_t curvature_n_ = 0;
  Plane table_plane_;
  bool table_valid_ = false;
  int table_age_ = 0;
  VoxelGrid voxel_grid_;
  VoxelGrid query_grid_;
  EuclideanSegmenter segmenter_;
  SupervoxelSegmenter supervoxels_;  // Init only with segmenter.kind: supervoxel
  RadiusSearch curvature_index_;
  HandHull hand_hull_;
  ObjectHull object_hull_;
  Intersection intersection_;
  FingertipContact contact_;
  FingertipIndentation indentation_;
  PlateBend plate_;
  SurfaceDisplacement displacement_;
  PoseParticleFilter tracker_;  // Init only with tracker.enabled
  std::span<std::uint8_t> object_mask_;  // the pixels of P^O(t) for the tracker (tracker.enabled)
  bool tracker_target_ = false;  // a target is set for this grasp
  Signature signature_;
  DeformationDetector detector_;
  DeformationFsm fsm_;
  GraspEvaluation evaluation_;
  FingerStall finger_stall_;  // the fingers the object holds back, and their release
  GraspCycle cycle_;  // when the grasp is over (grasp/grasp_cycle.h): Reset, the next grasp re-armed
};

}  // namespace gw
