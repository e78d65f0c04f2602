#include "app/pipeline.h"

#include "tracking/object_mask.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "perception/hand_link_filter.h"

namespace gw {

const char* StageName(Stage s) {
  switch (s) {
    case Stage::kKinematics: return "kinematics";
    case Stage::kCrop: return "crop";
    case Stage::kHandFilter: return "hand_filter";
    case Stage::kVoxel: return "voxel";
    case Stage::kTable: return "table";
    case Stage::kSegment: return "segment";
    case Stage::kTracker: return "tracker";
    case Stage::kHulls: return "hulls";
    case Stage::kCurvature: return "curvature";
    case Stage::kMonitor: return "monitor";
    case Stage::kCount: break;
  }
  return "?";
}

Status Pipeline::Init(const PipelineConfig& cfg, const HandModel& model, Arena& arena) {
  GW_RETURN_IF_ERROR(ValidatePipelineConfig(cfg));
  if (model.num_tips() == 0) return FailedPrecondition("pipeline: hand model has no fingertip links (SetKeyLinks)");
  cfg_ = cfg;
  model_ = &model;
  if (!arena.sizing()) {
    // Where this pipeline's memory starts and what the arena leaves it: Rebuild's region.
    Result<std::span<std::byte>> base = arena.Allocate<std::byte>(0);
    if (!base.ok()) return base.status();
    arena_region_ = std::span<std::byte>(base->data(), arena.capacity() - arena.used());
  }
  const CapacityConfig& c = cfg.capacity;
  std::span<Point> crop, voxels, object, queries;
  GW_RETURN_IF_ERROR(arena.Allocate(c.max_crop_points, crop));
  GW_RETURN_IF_ERROR(arena.Allocate(c.max_voxels, voxels));
  GW_RETURN_IF_ERROR(arena.Allocate(c.max_object_points, object));
  GW_RETURN_IF_ERROR(arena.Allocate(c.max_object_points, queries));
  GW_RETURN_IF_ERROR(arena.Allocate(c.max_object_points, curvature_));
  curvature_queries_.bind(queries);
  GW_RETURN_IF_ERROR(query_grid_.Init(arena, c.max_object_points));
  crop_.bind(crop);
  voxels_.bind(voxels);
  object_.bind(object);
  GW_RETURN_IF_ERROR(voxel_grid_.Init(arena, c.max_crop_points));
  GW_RETURN_IF_ERROR(segmenter_.Init(arena, c.max_voxels));
  // The supervoxel backend's memory only when it is the one in use (about 200 B per voxel).
  if (cfg.segmenter_kind == SegmenterKind::kSupervoxel) {
    GW_RETURN_IF_ERROR(supervoxels_.Init(arena, c.max_voxels, kMaxSupervoxels));
  }
  if (cfg.tracking.enabled) {
    GW_RETURN_IF_ERROR(tracker_.Init(ToTrackerConfig(cfg.tracking), arena));
    GW_RETURN_IF_ERROR(arena.Allocate(std::size_t{cfg.intrinsics.width} * cfg.intrinsics.height, object_mask_));
  }
  GW_RETURN_IF_ERROR(curvature_index_.Init(arena, c.max_object_points));
  GW_RETURN_IF_ERROR(hand_hull_.Init(arena));
  GW_RETURN_IF_ERROR(object_hull_.Init(arena, c.max_object_points));
  GW_RETURN_IF_ERROR(intersection_.Init(arena, c.max_object_points));
  GW_RETURN_IF_ERROR(displacement_.Init(arena, cfg.displacement, c.max_surface_cells));
  GW_RETURN_IF_ERROR(detector_.Configure(cfg.detector, cfg.delta));
  GW_RETURN_IF_ERROR(fsm_.Configure(cfg.fsm));
  GW_RETURN_IF_ERROR(contact_.Configure(cfg.contact, cfg.hand_filter.margin));
  GW_RETURN_IF_ERROR(indentation_.Configure(cfg.contact.indent_depth));
  GW_RETURN_IF_ERROR(evaluation_.Configure(cfg.evaluation));
  GW_RETURN_IF_ERROR(finger_stall_.Configure(cfg.evaluation.release_distance));
  GW_RETURN_IF_ERROR(cycle_.Configure(cfg.evaluation.rearm_frames));
  return Reset();
}

Status Pipeline::Reset() {
  table_valid_ = false;
  table_age_ = 0;
  GW_RETURN_IF_ERROR(detector_.Reset());
  fsm_.Reset();
  contact_.Reset();
  indentation_.Reset();
  plate_.Reset();
  displacement_.Reset();
  tracker_target_ = false;  // the next P^O is the new grasp's target
  GW_RETURN_IF_ERROR(evaluation_.Reset());
  finger_stall_.Reset();
  cycle_.Reset();
  return Status::Ok();
}

Status Pipeline::CheckJoints(std::span<const float> joints) const {
  if (model_ == nullptr) return FailedPrecondition("pipeline: Init was not called");
  const Status s = CheckJointLimits(*model_, joints);
  return s.ok() ? s : InvalidArgument("pipeline: %s", s.message());
}

std::span<const float> Pipeline::curvature() const { return curvature_.first(curvature_n_); }

Status Pipeline::Process(const FrameInput& in, FrameOutput& out) {
  if (model_ == nullptr) return FailedPrecondition("pipeline: Init was not called");
  const Intrinsics& k = cfg_.intrinsics;
  const std::size_t pixels = static_cast<std::size_t>(k.width) * k.height;
  if (in.depth.size() != pixels) return InvalidArgument("pipeline: depth has %zu pixels, config says %ux%u", in.depth.size(), k.width, k.height);
  if (!in.rgb.empty() && in.rgb.size() != 3 * pixels) return InvalidArgument("pipeline: rgb has %zu bytes, want %zu", in.rgb.size(), 3 * pixels);
  if (in.joints.size() != model_->num_actuated()) return InvalidArgument("pipeline: %zu joint values, hand has %zu actuated joints", in.joints.size(), model_->num_actuated());
  // A joint far beyond its limits is a corrupt or misconfigured sample: never turned into a
  // pose (ForwardKinematics would clamp it to a limit) or events.
  if (const Status j = CheckJoints(in.joints); !j.ok()) return j;

  out.events.clear();
  out.counts = FrameCounts{};
  out.detector = DetectorOutput{};
  out.stage_status = Status::Ok();
  out.table_found = false;
  out.curvature_mean = 0.0f;
  out.fingertip_gap = FingertipContact::kNoGap;
  out.touching = false;
  out.touched = false;
  out.stopped_tips = 0;
  out.grasp_ended = false;
  out.indentation = 0.0f;
  out.indenting = false;
  out.plate_bend = 0.0f;
  out.bending = false;
  out.displacement = 0.0f;
  out.displaced = false;
  out.covisible_cells = 0;
  out.supervoxels = 0;
  out.object_supervoxels = 0;
  curvature_points_ = {};
  std::fill(std::begin(out.stage_ns), std::end(out.stage_ns), 0);
  curvature_n_ = 0;
  crop_.clear();
  voxels_.clear();
  object_.clear();

  FrameMeasurements& m = out.measurements;
  m = FrameMeasurements{};
  m.frame = in.frame;

  const std::uint64_t t_start = Now();
  std::uint64_t t = t_start;
  auto lap = [&](Stage s) {
    const std::uint64_t n = Now();
    out.stage_ns[static_cast<std::size_t>(s)] = n - t;
    t = n;
  };
  auto note = [&](const Status& s) {
    if (!s.ok() && out.stage_status.ok()) out.stage_status = s;
  };

  // Hand: forward kinematics into the camera frame (Eq. 1–3), hand hull H(t), workspace.
  GW_RETURN_IF_ERROR(ForwardKinematics(*model_, in.joints, cfg_.camera_T_base, pose_));
  GW_RETURN_IF_ERROR(hand_hull_.Update(pose_));
  m.hand_volume = hand_hull_.volume();
  m.hand_centroid = hand_hull_.centroid();
  Result<Workspace> ws = ComputeWorkspace(pose_, cfg_.workspace);
  lap(Stage::kKinematics);

  bool have_object = false;
  if (!ws.ok()) {
    note(ws.status());
  } else {
    out.workspace = *ws;
    CropStats cs;
    // The tracked table (see TableConfig::reuse_frames) is cut in the crop already.
    const bool reuse = table_valid_ && table_age_ < cfg_.table.reuse_frames;
    CutPlane cut{table_plane_, cfg_.table.ransac.threshold + cfg_.table.keep_above};
    Status s = ExtractHandCrop(in.depth, in.rgb, k, cfg_.depth_scale, *ws, cfg_.crop, crop_, &cs,
                               reuse ? &cut : nullptr);
    if (reuse) out.counts.table_removed = cs.below_plane;
    note(s);
    out.counts.crop = static_cast<std::uint32_t>(crop_.size());
    out.counts.dropped += cs.dropped;
    lap(Stage::kCrop);
    if (s.ok() || s.code() == StatusCode::kResourceExhausted) {
      s = voxel_grid_.Filter(crop_.span(), ws->leaf, voxels_);
      note(s);
      out.counts.dropped += static_cast<std::uint32_t>(voxel_grid_.dropped());
      out.counts.voxels = static_cast<std::uint32_t>(voxels_.size());
      lap(Stage::kVoxel);
      if (reuse) {
        ++table_age_;
        out.table_found = true;
      } else {
        Result<TableResult> table = RemoveTable(cfg_.table, voxels_);
        note(table.status());
        table_valid_ = table.ok() && table->found;
        table_age_ = 0;
        if (table_valid_) {
          table_plane_ = table->plane;
          out.table_found = true;
          out.counts.table_removed = static_cast<std::uint32_t>(table->removed);
        }
      }
      lap(Stage::kTable);
      // Hand points are marked after voxelisation and table removal: the same test on a tenth of
      // the points. They stay in the scene as bridges for the segmenter.
      out.counts.hand_marked = static_cast<std::uint32_t>(MarkHandPoints(pose_, cfg_.hand_filter, voxels_));
      lap(Stage::kHandFilter);
      SegmentationHints hints;
      hints.seed = ws->centre;
      hints.hand_segments = pose_.segments.span();
      hints.fingertips = pose_.fingertips.span();
      if (cfg_.segmenter_kind == SegmenterKind::kSupervoxel) {
        // Voxels at the workspace leaf the scene was voxelised at; seeds no finer than that.
        SupervoxelConfig vc = cfg_.supervoxel;
        vc.voxel_resolution = ws->leaf;
        vc.seed_resolution = std::max(vc.seed_resolution, ws->leaf);
        vc.min_points = cfg_.segmenter.min_points;
        vc.max_seed_distance = cfg_.segmenter.max_seed_distance;
        vc.touch_distance = cfg_.segmenter.touch_distance;
        supervoxels_.set_config(vc);
        s = supervoxels_.Segment(voxels_.span(), hints, object_);
        out.supervoxels = static_cast<std::uint32_t>(supervoxels_.supervoxels());
        out.object_supervoxels = static_cast<std::uint32_t>(supervoxels_.object_supervoxels());
      } else {
        SegmenterConfig sc = cfg_.segmenter;
        sc.tolerance = std::max(sc.tolerance, cfg_.segment_leaf_factor * ws->leaf);
        segmenter_.set_config(sc);
        s = segmenter_.Segment(voxels_.span(), hints, object_);
      }
      note(s);
      have_object = (s.ok() || s.code() == StatusCode::kResourceExhausted) && !object_.empty();
      out.counts.object = static_cast<std::uint32_t>(object_.size());
      lap(Stage::kSegment);
    }
  }

  // The paper's tracker (Sec. 3.4): the first P^O of a grasp is its target; then every frame
  // moves the particles and scores them on the depth frame (also where segmentation found no
  // object this frame), P^O(t) is kept for the target rule. A collapse makes it lost: the
  // tracking-lost event (below) and a new target from the next P^O (recovery).
  out.tracker_on = false;
  out.tracker = TrackerOutput{};
  bool tracker_collapsed = false;
  if (cfg_.tracking.enabled) {
    if (!tracker_target_ || tracker_.lost()) {
      tracker_target_ = have_object && tracker_.SetTarget(object_.span()).ok();
    } else {
      DepthFrame frame;
      frame.depth_raw = in.depth;
      frame.depth_scale = cfg_.depth_scale;
      frame.intrinsics = k;
      // The table is background: the object laid onto it explains nothing; and where P^O(t) is
      // known, a pixel that is not the object's explains nothing either.
      if (table_valid_) frame.background_plane << table_plane_.normal, table_plane_.d;
      if (have_object && BuildObjectMask(object_.span(), k, out.workspace.leaf, object_mask_).ok()) {
        frame.object_mask = object_mask_;
      }
      Result<TrackerOutput> tracked = tracker_.Update(frame, have_object ? object_.span() : std::span<const Point>());
      note(tracked.status());
      if (tracked.ok()) {
        out.tracker_on = true;
        out.tracker = *tracked;
        tracker_collapsed = tracked->lost;
      }
    }
  }
  lap(Stage::kTracker);

  // O(t), I(t) (Eq. 12–14).
  if (have_object) {
    Status s = object_hull_.Update(object_.span());
    note(s);
    if (s.ok()) {
      s = intersection_.Update(hand_hull_, object_hull_);
      note(s);
    }
    m.object_found = true;
    m.object_volume = object_hull_.volume();
    m.intersection_volume = s.ok() ? intersection_.volume() : 0.0;
    m.object_centroid = object_hull_.centroid();
    // Seen from the camera (the origin of the camera frame); a failed hull is degenerate: no contact.
    const bool latched = contact_.touched();
    // Each tip's gap to the surface remembered so far (before the latch): the contact test
    // reads it next to the hull's.
    std::array<float, kMaxTips> remembered;
    const std::size_t n_remembered = latched ? 0
        : indentation_.RememberedGaps(pose_, contact_, cfg_.contact.fallback_radius, Eigen::Vector3f::Zero(), remembered);
    contact_.Update(pose_, object_hull_, std::span<const float>(remembered.data(), n_remembered));
    for (std::size_t tip = 0; tip < contact_.tips(); ++tip)
      m.tips_on_object += contact_.surface_gap(tip) <= cfg_.contact.touch_gap ? 1 : 0;
    indentation_.Update(pose_, contact_, latched, object_.span(), Eigen::Vector3f::Zero());
    // A plate's bend since the latch (plate_bend.h), seen from the camera.
    plate_.Update(object_.span(), pose_.fingertips.span(), Eigen::Vector3f::Zero(), contact_.touched());
    // The seen surface against where it was before the latch, the object's rigid motion out.
    displacement_.Update(object_.span(), pose_, !latched, Eigen::Vector3f::Zero());
  } else {
    contact_.NoObject();
    indentation_.NoObject();
    displacement_.NoObject();
  }
  // The fingers the object stops, from the joints alone (finger_stall.h): also on frames that
  // do not see the object.
  finger_stall_.Update(pose_, model_->palm_link(), contact_.touched());
  m.grip_released = finger_stall_.released();
  out.stopped_tips = static_cast<std::uint32_t>(finger_stall_.stopped());
  out.fingertip_gap = contact_.min_gap();
  out.touching = have_object && contact_.touching();
  out.touched = contact_.touched();
  out.indentation = indentation_.indentation();
  out.indenting = have_object && indentation_.indenting();
  const bool plate = cfg_.plate.threshold > 0.0f && plate_.plate();
  out.plate_bend = plate ? plate_.displacement() : 0.0f;
  out.bending = have_object && plate && plate_.displacement() >= cfg_.plate.threshold;
  out.displacement = displacement_.displacement();
  out.displacement_floor = displacement_.noise_floor();
  out.displaced = have_object && displacement_.displaced();
  out.covisible_cells = static_cast<std::uint32_t>(displacement_.covisible_cells());
  lap(Stage::kHulls);

  // Curvature (Eq. 9–11) on P^O, at every point or at a coarser subset of query points.
  if (have_object) {
    const float r = cfg_.curvature.radius;
    Status s = curvature_index_.Build(object_.span(), r);
    std::span<const Point> queries = object_.span();
    if (s.ok() && cfg_.curvature.query_leaf_factor > 1.0f) {
      s = query_grid_.Filter(object_.span(), cfg_.curvature.query_leaf_factor * out.workspace.leaf,
                             curvature_queries_);
      queries = curvature_queries_.span();
    }
    std::size_t n_valid = 0;
    if (s.ok()) {
      curvature_n_ = queries.size();
      curvature_points_ = queries;
      s = ComputeCurvatureAt(curvature_index_, queries, r, cfg_.curvature.min_neighbors,
                             curvature_.first(curvature_n_), &n_valid);
    }
    note(s);
    out.counts.curvature_valid = static_cast<std::uint32_t>(n_valid);
  }
  lap(Stage::kCurvature);

  // Signature -> Δ-modulation -> XOR -> pulse -> FSM -> events (Sec. 4.2–4.3).
  if (have_object && curvature_n_ > 0) {
    Status s = signature_.Compute(curvature(), cfg_.signature);
    note(s);
    if (s.ok()) {
      out.curvature_mean = signature_.mean();
      // Reference re-estimation until contact (DeformationDetector step 6): t0 = first contact.
      detector_.set_reference_tracking(cfg_.reference_until_contact && !contact_.touched());
      // The whole-object shape channel (shape_features.h) next to the histogram, seen from the
      // camera (the origin of the camera frame).
      ShapeFeatures shape;
      // For a plate the bend (plate_bend.h) measures in metres what the thickness measures in
      // units of its noise: the shape channel is not used.
      const bool have_shape = cfg_.detector.shape && !plate &&
          ComputeShapeFeatures(object_.span(), Eigen::Vector3f::Zero(), shape).ok();
      Result<DetectorOutput> d = detector_.Update(signature_, have_shape ? &shape : nullptr);
      note(d.status());
      if (d.ok()) out.detector = *d;
    }
  }
  // The channels' pulses, gated by the grasp's contact (grasp/deformation_decision.h). The
  // displacement channel measures the seen surface, the indentation channel a dent hidden under
  // a finger; the appearance channels count only with signature_pulses.
  DecisionGates gates{cfg_.deformation_requires_contact, cfg_.deformation_ends_at_contact_loss};
  gates.channels = cfg_.signature_pulses ? (kAllChannels & ~kChannelGamma) : kDisplacementChannels;
  if (cfg_.tracking.gamma_pulses) gates.channels |= kChannelGamma;
  out.decision = DecideDeformation(
      ChannelPulses{out.detector.pulse, out.detector.shape_pulse, out.indenting, out.bending, out.displaced,
                    out.tracker_on && out.tracker.target_replaced},
      ContactState{contact_.touched(), evaluation_.contact_lost()}, gates);
  m.fsm = fsm_.Update(out.decision.pulse);
  m.deformation_level = out.detector.level;
  evaluation_.Update(m, out.events);
  if (tracker_collapsed) evaluation_.TrackingCollapsed(m, out.events);
  // The hand let go (grasp/grasp_cycle.h): this frame's events are out, the next grasp starts over.
  // Started: a fingertip touched (t0), or a contact (I/O) was lost; I/O alone is no start, an
  // object standing in the open hand's hull has it before any finger moves.
  const bool started = contact_.touched() || evaluation_.contact_lost();
  if (cycle_.Update(started, out.touching, HandAperture(pose_.fingertips.span(), pose_.palm))) {
    out.grasp_ended = true;
    GW_RETURN_IF_ERROR(Reset());
  }
  lap(Stage::kMonitor);
  out.total_ns = t - t_start;
  return Status::Ok();
}

}  // namespace gw
