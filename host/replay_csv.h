#pragma once
/// \file
/// The replay CSV (graspwatch replay --csv; the input of graspwatch report). One row per frame:
///   frame,timestamp,H,O,I,O_minus_I,curvature_mean,deformation_level,deformation_threshold,
///   deformation_pulse,fsm_state,fsm,event,object_points,truth_deformed,truth_contact,truth_in_hand,
///   fingertip_gap,touching,touched,indentation,histogram_pulse,shape_level,shape_pulse,
///   plate_bend,raised_channels,pulse_gate,displacement,displacement_floor,covisible_cells,
///   supervoxels,object_supervoxels,particles,gamma_threshold,target_replaced,tracker_inliers,
///   tracker_lost,pose_x,pose_y,pose_z,pose_qw,pose_qx,pose_qy,pose_qz,stopped_tips
/// Volumes in m³; fsm_state 0 undeformed, 1 on-hold, 2 deformed (fsm: its name); event: the
/// frame's event names joined by '+', empty if none; truth columns 0/1, or -1 without truth;
/// fingertip_gap: the smallest fingertip–O gap in mm (empty without a hull); touching,
/// touched: a fingertip touches O this frame / has touched it (the latch, t0); indentation in mm;
/// histogram_pulse: the curvature histogram's own pulse; shape_level in calibrated σ and
/// shape_pulse: the shape channel (deformation_detector.h); plate_bend in mm. deformation_pulse is
/// the pulse the FSM received (grasp/deformation_decision.h); raised_channels the channels
/// that pulsed ("histogram+indentation", "none"), pulse_gate the gate that held them back
/// ("none", "no-contact", "contact-lost"); displacement and displacement_floor in mm: the seen
/// surface's displacement since t0 (rigid motion out) and its noise floor calibrated before
/// contact (grasp/surface_displacement.h), covisible_cells the cells it compared; supervoxels
/// and object_supervoxels: with segmenter.kind supervoxel, the frame's supervoxels and those
/// merged into P^O (0 with the Euclidean backend); with tracker.enabled, the particle filter's
/// γ(t) (particles), Γ(t) (gamma_threshold), whether the target was replaced, the inlier
/// fraction of its estimate, the frame it lost the track, and the tracked pose of the reference
/// (camera frame, m; unit quaternion), all empty on frames it did not run; stopped_tips: the
/// fingertips stopped against the object (grasp/finger_stall.h).

#include <string>

#include "host/session_replay.h"

namespace gw::host {

std::string ReplayCsvHeader();
std::string ReplayCsvRow(const host::ReplayFrame& f);

}  // namespace gw::host
