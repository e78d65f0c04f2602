#include "service/config_fields.h"

#include <cstddef>
#include <cstring>
#include <iterator>
#include <type_traits>
#include <utility>

#include "service.pb.h"  // generated from protocol/service.proto: the ConfigField numbers

namespace gw::service {
namespace {

template <typename T>
constexpr FieldKind KindOf() {
  if constexpr (std::is_same_v<T, float>) return FieldKind::kFloat;
  else if constexpr (std::is_same_v<T, bool>) return FieldKind::kBool;
  else if constexpr (std::is_same_v<T, int>) return FieldKind::kInt;
  else if constexpr (std::is_same_v<T, std::uint16_t>) return FieldKind::kU16;
  else if constexpr (std::is_same_v<T, std::uint32_t>) return FieldKind::kU32;
  else if constexpr (std::is_enum_v<T>) {
    static_assert(sizeof(T) == 1, "enum fields are one byte");
    return FieldKind::kEnum;
  }
  else {
    static_assert(std::is_same_v<T, std::size_t>, "a PipelineConfig field of an unsupported type");
    return FieldKind::kSize;
  }
}

// The configuration's one field table: the service field number (the generated
// gw_service_ConfigField_<NAME> of protocol/service.proto, so a field the .proto lacks does not
// compile), the YAML key (drivers/config reads and writes the file from this table, and
// `graspwatch config` prints its docs), the kind (deduced from the member, so the table cannot
// misdescribe a field's type) and where the value lives.
#define GW_FIELD(name, path, member, doc)                                                         \
  ConfigFieldInfo {                                                                               \
    gw_service_ConfigField_##name, path,                                                          \
        KindOf<std::remove_cvref_t<decltype(std::declval<PipelineConfig&>().member)>>(),          \
        [](PipelineConfig& c) -> void* { return &c.member; }, nullptr, doc                        \
  }
// A one-byte enum pipeline field; `names` (an array) gives its values' names.
#define GW_ENUM_FIELD(name, path, member, names_array, doc)                                       \
  ConfigFieldInfo {                                                                               \
    gw_service_ConfigField_##name, path,                                                          \
        KindOf<std::remove_cvref_t<decltype(std::declval<PipelineConfig&>().member)>>(),          \
        [](PipelineConfig& c) -> void* { return &c.member; }, nullptr, doc, names_array,          \
        static_cast<std::uint8_t>(std::size(names_array))                                         \
  }
// A run setting (protocol/run_settings.h), not a pipeline field.
#define GW_SETTING(name, path, member, doc)                                                       \
  ConfigFieldInfo {                                                                               \
    gw_service_ConfigField_##name, path,                                                          \
        KindOf<std::remove_cvref_t<decltype(std::declval<RunSettings&>().member)>>(), nullptr,    \
        [](RunSettings& r) -> void* { return &r.member; }, doc                                    \
  }

constexpr ConfigFieldInfo kFields[] = {
    GW_FIELD(CAMERA_WIDTH, "camera.width", intrinsics.width,
              "image width, px"),
    GW_FIELD(CAMERA_HEIGHT, "camera.height", intrinsics.height,
              "image height, px"),
    GW_FIELD(CAMERA_FX, "camera.fx", intrinsics.fx,
              "focal length x, px"),
    GW_FIELD(CAMERA_FY, "camera.fy", intrinsics.fy,
              "focal length y, px"),
    GW_FIELD(CAMERA_CX, "camera.cx", intrinsics.cx,
              "principal point x, px"),
    GW_FIELD(CAMERA_CY, "camera.cy", intrinsics.cy,
              "principal point y, px"),
    GW_FIELD(CAMERA_DEPTH_SCALE, "camera.depth_scale", depth_scale,
              "raw depth units per metre"),
    GW_FIELD(WORKSPACE_RADIUS_FACTOR, "workspace.radius_factor", workspace.radius_factor,
              "crop radius / min fingertip-palm distance"),
    GW_FIELD(WORKSPACE_LEAF_FRACTION, "workspace.leaf_fraction", workspace.leaf_fraction,
              "voxel leaf / min fingertip-palm distance"),
    GW_FIELD(WORKSPACE_MIN_LEAF, "workspace.min_leaf", workspace.min_leaf,
              "m, floor on the voxel leaf"),
    GW_FIELD(CROP_BORDER_PX, "crop.border_px", crop.border_px,
              "px dropped at the image border"),
    GW_FIELD(CROP_VEIL_ABS, "crop.veil_abs", crop.veil_abs,
              "m, neighbour depth jump marking a veil"),
    GW_FIELD(CROP_VEIL_REL, "crop.veil_rel", crop.veil_rel,
              "x z, relative veil threshold"),
    GW_FIELD(CROP_MIN_Z, "crop.min_z", crop.min_z,
              "m, nearest valid reading"),
    GW_FIELD(CROP_MAX_Z, "crop.max_z", crop.max_z,
              "m, farthest valid reading"),
    GW_FIELD(HAND_FILTER_MARGIN, "hand_filter.margin", hand_filter.margin,
              "m beyond the hand's collision surface: the hand's points"),
    GW_FIELD(HAND_FILTER_BONE_RADIUS, "hand_filter.bone_radius", hand_filter.bone_radius,
              "m, bone capsules for a URDF without collision geometry"),
    GW_FIELD(TABLE_ITERATIONS, "table.iterations", table.ransac.iterations,
              "RANSAC iterations"),
    GW_FIELD(TABLE_THRESHOLD, "table.threshold", table.ransac.threshold,
              "m, RANSAC inlier distance"),
    GW_FIELD(TABLE_SEED, "table.seed", table.ransac.seed,
              "RANSAC seed (deterministic)"),
    GW_FIELD(TABLE_MIN_INLIERS, "table.min_inliers", table.ransac.min_inliers,
              "fewest inliers for a plane"),
    GW_FIELD(TABLE_CONFIDENCE, "table.confidence", table.ransac.confidence,
              "adaptive RANSAC stop probability (0 = all iterations)"),
    GW_FIELD(TABLE_MAX_SCORE_POINTS, "table.max_score_points", table.ransac.max_score_points,
              "RANSAC scores hypotheses on this many points (0 = all)"),
    GW_FIELD(TABLE_MIN_FRACTION, "table.min_fraction", table.min_fraction,
              "fraction of the crop a table must hold"),
    GW_FIELD(TABLE_REUSE_FRAMES, "table.reuse_frames", table.reuse_frames,
              "frames the fitted table is reused (cut in the crop); 0 = fit each frame"),
    GW_FIELD(TABLE_KEEP_ABOVE, "table.keep_above", table.keep_above,
              "m, extra band above the table removed"),
    GW_FIELD(SEGMENTER_TOLERANCE, "segmenter.tolerance", segmenter.tolerance,
              "m, linking distance (floor)"),
    GW_FIELD(SEGMENTER_LEAF_FACTOR, "segmenter.leaf_factor", segment_leaf_factor,
              "linking distance >= this x voxel leaf"),
    GW_FIELD(SEGMENTER_MIN_POINTS, "segmenter.min_points", segmenter.min_points,
              "fewest points of an object"),
    GW_FIELD(SEGMENTER_MIN_CLUSTER, "segmenter.min_cluster", segmenter.min_cluster,
              "smallest cluster merged into the object"),
    GW_FIELD(SEGMENTER_TOUCH_DISTANCE, "segmenter.touch_distance", segmenter.touch_distance,
              "m, a cluster this close to a hand link touches it"),
    GW_FIELD(SEGMENTER_MAX_SEED_DISTANCE, "segmenter.max_seed_distance", segmenter.max_seed_distance,
              "m, seed point to hand centroid"),
    GW_FIELD(CURVATURE_RADIUS, "curvature.radius", curvature.radius,
              "m, PCA neighbourhood radius r"),
    GW_FIELD(CURVATURE_QUERY_LEAF_FACTOR, "curvature.query_leaf_factor", curvature.query_leaf_factor,
              "curvature at a voxel grid of this x leaf over P^O (1 = every point)"),
    GW_FIELD(CURVATURE_MIN_NEIGHBORS, "curvature.min_neighbors", curvature.min_neighbors,
              "fewest neighbours for a curvature"),
    GW_FIELD(SIGNATURE_BINS, "signature.bins", signature.bins,
              "histogram bins"),
    GW_FIELD(SIGNATURE_C_MIN, "signature.c_min", signature.c_min,
              "curvature of the first bin's lower edge"),
    GW_FIELD(SIGNATURE_C_MAX, "signature.c_max", signature.c_max,
              "curvature of the last bin's upper edge"),
    GW_FIELD(SIGNATURE_POLYNOMIAL, "signature.polynomial", signature.polynomial,
              "fit a polynomial (paper) instead of raw bins"),
    GW_FIELD(SIGNATURE_POLY_DEGREE, "signature.poly_degree", signature.poly_degree,
              "polynomial degree"),
    GW_FIELD(SIGNATURE_CUMULATIVE, "signature.cumulative", signature.cumulative,
              "use the cumulative histogram"),
    GW_FIELD(DELTA_DELTA, "delta.delta", delta.delta,
              "delta-modulation step"),
    GW_FIELD(DELTA_ALPHA, "delta.alpha", delta.alpha,
              "delta-modulation sampling interval"),
    GW_FIELD(DELTA_GRID_OFFSET, "delta.grid_offset", delta.grid_offset,
              "staircase grid phase in [0,1)"),
    GW_FIELD(DETECTOR_REFERENCE_FRAMES, "detector.reference_frames", detector.reference_frames,
              "frames averaged into the reference at t0"),
    GW_FIELD(DETECTOR_SIGMA_K, "detector.sigma_k", detector.sigma_k,
              "noise threshold = mean + k sigma"),
    GW_FIELD(DETECTOR_MIN_THRESHOLD, "detector.min_threshold", detector.min_threshold,
              "floor of the bit-difference threshold"),
    GW_FIELD(DETECTOR_SMOOTHING, "detector.smoothing", detector.smoothing,
              "odd temporal median window, frames"),
    GW_FIELD(DETECTOR_PHASES, "detector.phases", detector.phases,
              "delta-modulation level grids pooled"),
    GW_FIELD(DETECTOR_REFERENCE_UNTIL_CONTACT, "detector.reference_until_contact", reference_until_contact,
              "reference follows the signature until fingertip contact (t0)"),
    GW_FIELD(DETECTOR_SHAPE, "detector.shape", detector.shape,
              "whole-object shape channel (thickness of P^O along its normal axis) next to the histogram"),
    GW_FIELD(DETECTOR_SHAPE_SIGMA_K, "detector.shape_sigma_k", detector.shape_sigma_k,
              "shape pulse when the thickness is this many calibrated sigma from t0"),
    GW_FIELD(FSM_HOLD_FRAMES, "fsm.hold_frames", fsm.hold_frames,
              "consecutive pulses from on-hold to deformed"),
    GW_FIELD(FSM_REQUIRES_CONTACT, "fsm.requires_contact", deformation_requires_contact,
              "deformation pulses count only after fingertip contact"),
    GW_FIELD(FSM_ENDS_AT_CONTACT_LOSS, "fsm.ends_at_contact_loss", deformation_ends_at_contact_loss,
              "no deformation pulses after the grasp lost contact"),
    GW_FIELD(FSM_RELEASE_FRAMES, "fsm.release_frames", fsm.release_frames,
              "frames without pulse to release (0 = latch)"),
    GW_FIELD(CONTACT_TOUCH_GAP, "contact.touch_gap", contact.touch_gap,
              "m, fingertip sphere to object hull gap that counts as touching"),
    GW_FIELD(CONTACT_FALLBACK_RADIUS, "contact.fallback_radius", contact.fallback_radius,
              "m, fingertip radius if the URDF has no tip sphere"),
    GW_FIELD(CONTACT_TOUCH_FRAMES, "contact.touch_frames", contact.touch_frames,
              "consecutive touching frames that latch contact"),
    GW_FIELD(CONTACT_INDENT_DEPTH, "contact.indent_depth", contact.indent_depth,
              "m, a fingertip this far past the object's surface remembered before contact is a deformation pulse (0 = off)"),
    GW_FIELD(PLATE_BEND, "plate.bend", plate.threshold,
              "m, a plate-like object bent this far at its ends since contact is a deformation pulse; replaces the shape channel for plates (0 = off)"),
    GW_FIELD(DEFORMATION_THRESHOLD_MM, "deformation.threshold_mm", displacement.threshold_mm,
              "mm, the seen surface (rigid motion out) or a fingertip moved this far past where the surface was before contact is a deformation pulse"),
    GW_FIELD(DEFORMATION_SIGNATURE_PULSES, "deformation.signature_pulses", signature_pulses,
              "the appearance channels (histogram signature, shape, plate bend) pulse the FSM too (false: reported only)"),
    GW_FIELD(DISPLACEMENT_CELL, "displacement.cell", displacement.cell,
              "m, cell edge of the displacement channel's surface (0.002..0.02)"),
    GW_FIELD(DISPLACEMENT_HAND_MARGIN, "displacement.hand_margin", displacement.hand_margin,
              "m beyond the hand's links where the surface is not compared (hidden or cut by a finger)"),
    GW_FIELD(EVALUATION_CONTACT_ON, "evaluation.contact_on", evaluation.contact_on,
              "I/O above this: in contact"),
    GW_FIELD(EVALUATION_CONTACT_OFF, "evaluation.contact_off", evaluation.contact_off,
              "I/O below this after contact: lost"),
    GW_FIELD(EVALUATION_LOST_FRAMES, "evaluation.lost_frames", evaluation.lost_frames,
              "frames below contact_off to report loss"),
    GW_FIELD(EVALUATION_FALL_DISTANCE, "evaluation.fall_distance", evaluation.fall_distance,
              "m, object-hand distance for a fall"),
    GW_FIELD(EVALUATION_FALL_MISSING_FRAMES, "evaluation.fall_missing_frames", evaluation.fall_missing_frames,
              "frames without object after loss -> fell"),
    GW_FIELD(EVALUATION_TRACKING_LOST_FRAMES, "evaluation.tracking_lost_frames", evaluation.tracking_lost_frames,
              "frames without object"),
    GW_FIELD(EVALUATION_REARM_FRAMES, "evaluation.rearm_frames", evaluation.rearm_frames,
              "frames with the hand opened and off the object that end a grasp and re-arm its events (0 = never)"),
    GW_FIELD(EVALUATION_RELEASE_DISTANCE, "evaluation.release_distance", evaluation.release_distance,
              "m a fingertip stopped by the object moves on in 3 frames that tells it lost the object (0 = off)"),
    GW_FIELD(CAPACITY_MAX_CROP_POINTS, "capacity.max_crop_points", capacity.max_crop_points,
              "points in the workspace sphere"),
    GW_FIELD(CAPACITY_MAX_VOXELS, "capacity.max_voxels", capacity.max_voxels,
              "voxels of the scene"),
    GW_FIELD(CAPACITY_MAX_OBJECT_POINTS, "capacity.max_object_points", capacity.max_object_points,
              "points of the object"),
    GW_FIELD(CAPACITY_MAX_SURFACE_CELLS, "capacity.max_surface_cells", capacity.max_surface_cells,
              "cells of the displacement channel's surface"),
    GW_SETTING(SENSOR_STALL_MS, "sensor.stall_ms", sensor.stall_ms,
              "ms without a depth frame: heartbeat sensor-stalled bit; an OpenNI2 sensor's streams stopped, USB device reset, streams reopened (20..10000)"),
    GW_ENUM_FIELD(SEGMENTER_KIND, "segmenter.kind", segmenter_kind, kSegmenterKindNames,
              "object segmentation: euclidean (clusters + hand-link touch merge) or supervoxel (VCCS, merge connected)"),
    GW_FIELD(SEGMENTER_SEED_RESOLUTION, "segmenter.seed_resolution", supervoxel.seed_resolution,
              "m, supervoxel seed grid R_seed (at least the voxel leaf)"),
    GW_FIELD(SEGMENTER_COLOUR_WEIGHT, "segmenter.colour_weight", supervoxel.colour_weight,
              "supervoxel distance weight of the colour term"),
    GW_FIELD(SEGMENTER_SPATIAL_WEIGHT, "segmenter.spatial_weight", supervoxel.spatial_weight,
              "supervoxel distance weight of the spatial term"),
    GW_FIELD(SEGMENTER_NORMAL_WEIGHT, "segmenter.normal_weight", supervoxel.normal_weight,
              "supervoxel distance weight of the normal term"),
    GW_FIELD(SEGMENTER_MIN_SEED_SUPPORT, "segmenter.min_seed_support", supervoxel.min_seed_support,
              "a seed needs this fraction of a flat disc's voxels within R_seed/2"),
    GW_FIELD(SEGMENTER_MAX_ITERATIONS, "segmenter.max_iterations", supervoxel.max_iterations,
              "supervoxel expansion rounds at most"),
    GW_FIELD(SEGMENTER_OWNER_KEEP, "segmenter.owner_keep", supervoxel.owner_keep,
              "a voxel's last owner scores this x its distance (hysteresis, (0, 1])"),
    GW_FIELD(SEGMENTER_BRIDGE_HAND, "segmenter.bridge_hand", supervoxel.bridge_hand,
              "supervoxels touching one hand component are connected"),
    GW_FIELD(TRACKER_ENABLED, "tracker.enabled", tracking.enabled,
              "run the KLD particle filter on P^O (gamma, Gamma, pose; tracking-lost when its likelihood collapses)"),
    GW_FIELD(TRACKER_MAX_PARTICLES, "tracker.max_particles", tracking.max_particles,
              "particle pool size, the cap on gamma(t)"),
    GW_FIELD(TRACKER_MIN_PARTICLES, "tracker.min_particles", tracking.min_particles,
              "fewest particles drawn per frame"),
    GW_FIELD(TRACKER_EPSILON, "tracker.epsilon", tracking.epsilon,
              "KLD error bound (Fox's epsilon), (0, 1)"),
    GW_ENUM_FIELD(TRACKER_Z_MODE, "tracker.z_mode", tracking.z_mode, kKldZModeNames,
              "KLD z: fox (upper normal quantile, the paper) or pcl (the normal CDF, as PCL 1.13)"),
    GW_FIELD(TRACKER_REFERENCE_POINTS, "tracker.reference_points", tracking.reference_points,
              "points of P^O kept as the tracked reference"),
    GW_FIELD(TRACKER_PROCESS_NOISE_POSITION_M, "tracker.process_noise_position_m", tracking.process_noise_position_m,
              "m per frame, motion model noise per axis"),
    GW_FIELD(TRACKER_PROCESS_NOISE_ROTATION_RAD, "tracker.process_noise_rotation_rad", tracking.process_noise_rotation_rad,
              "rad per frame, motion model noise per axis"),
    GW_FIELD(TRACKER_LOST_FRAMES, "tracker.lost_frames", tracking.lost_frames,
              "frames in a row without inliers that lose the track"),
    GW_FIELD(TRACKER_REPLACE_TARGET, "tracker.replace_target", tracking.replace_target,
              "the paper's rule: the target becomes P^O(t-1) when gamma(t) > Gamma(t-1)"),
    GW_FIELD(TRACKER_GAMMA_PULSES, "tracker.gamma_pulses", tracking.gamma_pulses,
              "gamma(t) > Gamma(t-1) pulses the FSM as a deformation channel (false: reported only)"),
    GW_FIELD(TRACKER_TRACKING_INLIER_FRACTION, "tracker.tracking_inlier_fraction", tracking.tracking_inlier_fraction,
              "below this share of reference points explained the motion noise doubles per frame, [0, 1]"),
    GW_FIELD(TRACKER_MAX_NOISE_SCALE, "tracker.max_noise_scale", tracking.max_noise_scale,
              "largest factor on the motion noise while the object is not explained (a slip), [1, 1000]; 1 = fixed"),
    GW_FIELD(TRACKER_REFINE_ITERATIONS, "tracker.refine_iterations", tracking.refine_iterations,
              "Gauss-Newton steps aligning the estimate to the frame's surface, [0, 20]; 0 = the paper's particle mean"),
    GW_SETTING(CALIBRATION_CHECK_HZ, "calibration.check_hz", calibration.check_hz,
              "marker-board drift checks per second in graspwatch run (0 = off, at most 1; needs run --board or the session's board)"),
    GW_SETTING(CALIBRATION_MAX_DRIFT_MM, "calibration.max_drift_mm", calibration.max_drift_mm,
              "mm the board's camera_T_base may depart from the rig before the calibration-drift bit and event (0.5..1000)"),
    GW_SETTING(CALIBRATION_MAX_DRIFT_DEG, "calibration.max_drift_deg", calibration.max_drift_deg,
              "degrees it may turn away from the rig before the calibration-drift bit and event (0.05..90)"),
};
#undef GW_FIELD
#undef GW_SETTING
#undef GW_ENUM_FIELD

constexpr bool Ascending() {
  for (std::size_t i = 1; i < std::size(kFields); ++i) {
    if (kFields[i - 1].id >= kFields[i].id) return false;
  }
  return true;
}
constexpr bool OneTarget() {
  for (const ConfigFieldInfo& f : kFields) {
    if ((f.address == nullptr) == (f.setting == nullptr)) return false;
  }
  return true;
}
static_assert(Ascending(), "kFields must be in ascending, unique id order");
static_assert(OneTarget(), "each field is either a pipeline field or a run setting");
static_assert(std::size(kFields) <= kMaxConfigValues, "GetConfig must fit one response");

}  // namespace

std::span<const ConfigFieldInfo> ConfigFields() { return kFields; }

const ConfigFieldInfo* FindConfigField(std::uint32_t id) {
  for (const ConfigFieldInfo& f : kFields) {
    if (f.id == id) return &f;
  }
  return nullptr;
}

void* FieldAddress(const ConfigFieldInfo& f, PipelineConfig& config, RunSettings& settings) {
  return f.address != nullptr ? f.address(config) : f.setting(settings);
}

FieldValue ReadField(const ConfigFieldInfo& f, const PipelineConfig& config, const RunSettings& settings) {
  // FieldAddress only forms a pointer; reading through it modifies neither.
  const void* p = FieldAddress(f, const_cast<PipelineConfig&>(config), const_cast<RunSettings&>(settings));
  FieldValue v;
  v.field = f.id;
  switch (f.kind) {
    case FieldKind::kFloat: v.kind = ValueKind::kReal; v.real = *static_cast<const float*>(p); break;
    case FieldKind::kBool: v.kind = ValueKind::kFlag; v.flag = *static_cast<const bool*>(p); break;
    case FieldKind::kInt: v.kind = ValueKind::kInteger; v.integer = *static_cast<const int*>(p); break;
    case FieldKind::kU16: v.kind = ValueKind::kInteger; v.integer = *static_cast<const std::uint16_t*>(p); break;
    case FieldKind::kU32: v.kind = ValueKind::kInteger; v.integer = *static_cast<const std::uint32_t*>(p); break;
    case FieldKind::kSize:
      v.kind = ValueKind::kInteger;
      v.integer = static_cast<std::int64_t>(*static_cast<const std::size_t*>(p));
      break;
    case FieldKind::kEnum: v.kind = ValueKind::kInteger; v.integer = *static_cast<const std::uint8_t*>(p); break;
  }
  return v;
}

void CopyField(const ConfigFieldInfo& f, const PipelineConfig& from, const RunSettings& from_settings,
               PipelineConfig& to, RunSettings& to_settings) {
  // FieldAddress only forms a pointer; reading through it modifies neither.
  const void* src = FieldAddress(f, const_cast<PipelineConfig&>(from), const_cast<RunSettings&>(from_settings));
  void* dst = FieldAddress(f, to, to_settings);
  switch (f.kind) {
    case FieldKind::kFloat: *static_cast<float*>(dst) = *static_cast<const float*>(src); break;
    case FieldKind::kBool: *static_cast<bool*>(dst) = *static_cast<const bool*>(src); break;
    case FieldKind::kInt: *static_cast<int*>(dst) = *static_cast<const int*>(src); break;
    case FieldKind::kU16: *static_cast<std::uint16_t*>(dst) = *static_cast<const std::uint16_t*>(src); break;
    case FieldKind::kU32: *static_cast<std::uint32_t*>(dst) = *static_cast<const std::uint32_t*>(src); break;
    case FieldKind::kSize: *static_cast<std::size_t*>(dst) = *static_cast<const std::size_t*>(src); break;
    case FieldKind::kEnum: std::memcpy(dst, src, 1); break;
  }
}

}  // namespace gw::service
