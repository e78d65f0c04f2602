#include "app/pipeline_config.h"

#include <cmath>

namespace gw {
namespace {
Status Prefixed(const char* what, const Status& s) {
  if (s.ok()) return s;
  return Status(s.code(), "%s: %s", what, s.message());
}
}  // namespace

Status ValidatePipelineConfig(const PipelineConfig& c) {
  const Intrinsics& k = c.intrinsics;
  if (k.width < 16 || k.height < 16 || k.width > 4096 || k.height > 4096) {
    return InvalidArgument("camera: image size %ux%u not in [16,4096]", k.width, k.height);
  }
  if (!(k.fx > 0.0f) || !(k.fy > 0.0f) || !std::isfinite(k.cx) || !std::isfinite(k.cy)) {
    return InvalidArgument("camera: fx, fy must be > 0 and cx, cy finite");
  }
  if (!(c.depth_scale > 0.0f) || c.depth_scale > 1e6f) return InvalidArgument("camera: depth_scale must be in (0, 1e6]");
  if (!c.camera_T_base.matrix().allFinite()) return InvalidArgument("rig: camera_T_base is not finite");
  const WorkspaceConfig& w = c.workspace;
  if (!(w.radius_factor > 0.0f) || w.radius_factor > 10.0f) return InvalidArgument("workspace.radius_factor must be in (0, 10]");
  if (!(w.leaf_fraction > 0.0f) || w.leaf_fraction > 1.0f) return InvalidArgument("workspace.leaf_fraction must be in (0, 1]");
  if (!(w.min_leaf > 0.0f)) return InvalidArgument("workspace.min_leaf must be > 0");
  GW_RETURN_IF_ERROR(ValidateCropConfig(c.crop));
  if (!(c.hand_filter.margin >= 0.0f) || c.hand_filter.margin > 0.1f) return InvalidArgument("hand_filter.margin must be in [0, 0.1] m");
  if (!(c.hand_filter.bone_radius >= 0.0f) || c.hand_filter.bone_radius > 0.1f) return InvalidArgument("hand_filter.bone_radius must be in [0, 0.1] m");
  GW_RETURN_IF_ERROR(ValidateTableConfig(c.table));
  GW_RETURN_IF_ERROR(ValidateSegmenterConfig(c.segmenter));
  if (!(c.segment_leaf_factor >= 1.0f) || c.segment_leaf_factor > 20.0f) return InvalidArgument("segment_leaf_factor must be in [1, 20]");
  if (static_cast<unsigned>(c.segmenter_kind) > 1) return InvalidArgument("segmenter.kind must be euclidean or supervoxel");
  GW_RETURN_IF_ERROR(ValidateSupervoxelConfig(c.supervoxel));
  if (!(c.curvature.radius > 0.0f) || c.curvature.radius > 0.1f) return InvalidArgument("curvature.radius must be in (0, 0.1] m");
  if (!(c.curvature.query_leaf_factor >= 1.0f) || c.curvature.query_leaf_factor > 20.0f) return InvalidArgument("curvature.query_leaf_factor must be in [1, 20]");
  if (c.curvature.min_neighbors < 3 || c.curvature.min_neighbors > 10000) return InvalidArgument("curvature.min_neighbors must be in [3, 10000]");
  GW_RETURN_IF_ERROR(Prefixed("signature", ValidateSignatureConfig(c.signature)));
  GW_RETURN_IF_ERROR(Prefixed("delta", ValidateDeltaConfig(c.delta)));
  GW_RETURN_IF_ERROR(Prefixed("detector", ValidateDetectorConfig(c.detector, c.delta)));
  GW_RETURN_IF_ERROR(Prefixed("fsm", ValidateFsmConfig(c.fsm)));
  GW_RETURN_IF_ERROR(ValidateFingertipContactConfig(c.contact));
  GW_RETURN_IF_ERROR(ValidatePlateBendConfig(c.plate));
  GW_RETURN_IF_ERROR(ValidateDisplacementConfig(c.displacement));
  GW_RETURN_IF_ERROR(Prefixed("evaluation", ValidateGraspEvaluationConfig(c.evaluation)));
  const CapacityConfig& cap = c.capacity;
  if (cap.max_crop_points < 16 || cap.max_crop_points > 4096u * 4096u) return InvalidArgument("capacity.max_crop_points must be in [16, image size]");
  if (cap.max_voxels < 16 || cap.max_voxels > cap.max_crop_points) return InvalidArgument("capacity.max_voxels must be in [16, max_crop_points]");
  if (cap.max_object_points < 16 || cap.max_object_points > cap.max_voxels) return InvalidArgument("capacity.max_object_points must be in [16, max_voxels]");
  if (cap.max_surface_cells < 16 || cap.max_surface_cells > 65536) return InvalidArgument("capacity.max_surface_cells must be in [16, 65536]");
  if (static_cast<unsigned>(c.tracking.z_mode) > 1) return InvalidArgument("tracker.z_mode must be fox or pcl");
  if (c.tracking.max_particles > 20000) return InvalidArgument("tracker.max_particles must be at most 20000");
  if (c.tracking.reference_points > 4096) return InvalidArgument("tracker.reference_points must be at most 4096");
  GW_RETURN_IF_ERROR(ToTrackerConfig(c.tracking).Validate());
  return Status::Ok();
}

TrackerConfig ToTrackerConfig(const TrackingConfig& c) {
  TrackerConfig t;
  t.max_particles = c.max_particles;
  t.min_particles = c.min_particles;
  t.epsilon = c.epsilon;
  t.z_mode = c.z_mode;
  t.reference_points = c.reference_points;
  t.process_noise_position_m = c.process_noise_position_m;
  t.process_noise_rotation_rad = c.process_noise_rotation_rad;
  t.lost_frames = c.lost_frames;
  t.tracking_inlier_fraction = c.tracking_inlier_fraction;
  t.max_noise_scale = c.max_noise_scale;
  t.replace_target = c.replace_target;
  t.refine_iterations = c.refine_iterations;
  return t;
}

}  // namespace gw
