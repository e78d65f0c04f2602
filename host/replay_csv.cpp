#include "host/replay_csv.h"

#include <cstdio>

namespace gw::host {

std::string ReplayCsvHeader() {
  return "frame,timestamp,H,O,I,O_minus_I,curvature_mean,deformation_level,deformation_threshold,"
         "deformation_pulse,fsm_state,fsm,event,object_points,truth_deformed,truth_contact,truth_in_hand,"
         "fingertip_gap,touching,touched,indentation,histogram_pulse,shape_level,shape_pulse,plate_bend,"
         "raised_channels,pulse_gate,displacement,displacement_floor,covisible_cells,supervoxels,object_supervoxels,"
         "particles,gamma_threshold,target_replaced,tracker_inliers,tracker_lost,pose_x,pose_y,pose_z,pose_qw,pose_qx,"
         "pose_qy,pose_qz,stopped_tips\n";
}

std::string ReplayCsvRow(const host::ReplayFrame& f) {
  const FrameOutput& o = *f.out;
  const FrameMeasurements& m = o.measurements;
  std::string events;
  for (const GraspEvent& e : o.events) {
    if (!events.empty()) events += '+';
    events += EventKindName(e.kind);
  }
  const int td = f.has_truth ? f.truth.deformed : -1;
  const int tc = f.has_truth ? f.truth.contact : -1;
  const int th = f.has_truth ? f.truth.in_hand : -1;
  // The smallest fingertip gap in mm (empty without a hull); the histogram's own pulse.
  char gap[32] = "";
  if (o.fingertip_gap < FingertipContact::kNoGap) {
    std::snprintf(gap, sizeof gap, "%.2f", 1000.0 * static_cast<double>(o.fingertip_gap));
  }
  const bool histogram = o.detector.calibrated && o.detector.level > o.detector.threshold;
  char raised[64];
  FormatChannels(o.decision.raised, raised, sizeof raised);
  // The tracker's columns: empty where it did not run this frame (off, or setting its target).
  char tracker[256] = ",,,,,,,,,,,";
  if (o.tracker_on) {
    const TrackerOutput& t = o.tracker;
    std::snprintf(tracker, sizeof tracker, "%u,%.2f,%d,%.3f,%d,%.5f,%.5f,%.5f,%.6f,%.6f,%.6f,%.6f", t.particles,
                  t.gamma_threshold, t.target_replaced ? 1 : 0, t.inlier_fraction, t.lost ? 1 : 0, t.pose.t.x(),
                  t.pose.t.y(), t.pose.t.z(), t.pose.q.w(), t.pose.q.x(), t.pose.q.y(), t.pose.q.z());
  }
  char line[1024];
  std::snprintf(line, sizeof line,
                "%zu,%.6f,%.6e,%.6e,%.6e,%.6e,%.6f,%.4f,%.4f,%d,%d,%s,%s,%u,%d,%d,%d,%s,%d,%d,%.2f,%d,%.2f,%d,%.2f,%s,%s,%.2f,%.2f,%u,%u,%u,%s,%u\n",
                f.frame,
                f.timestamp, m.hand_volume, m.object_volume, m.intersection_volume,
                m.object_volume - m.intersection_volume, static_cast<double>(o.curvature_mean),
                static_cast<double>(o.detector.level), static_cast<double>(o.detector.threshold),
                o.decision.pulse ? 1 : 0, static_cast<int>(m.fsm), FsmStateName(m.fsm), events.c_str(),
                o.counts.object, td, tc, th, gap, o.touching ? 1 : 0, o.touched ? 1 : 0,
                1000.0 * static_cast<double>(o.indentation), histogram ? 1 : 0,
                static_cast<double>(o.detector.shape_level), o.detector.shape_pulse ? 1 : 0,
                1000.0 * static_cast<double>(o.plate_bend), raised, DecisionGateName(o.decision.gate),
                1000.0 * static_cast<double>(o.displacement), 1000.0 * static_cast<double>(o.displacement_floor),
                o.covisible_cells, o.supervoxels, o.object_supervoxels, tracker, o.stopped_tips);
  return line;
}

}  // namespace gw::host
