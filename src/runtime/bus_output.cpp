#include "runtime/bus_output.h"

#include <algorithm>

namespace gw {

static_assert(static_cast<int>(FsmState::kUndeformed) == static_cast<int>(can::WireFsmState::kUndeformed));
static_assert(static_cast<int>(FsmState::kOnHold) == static_cast<int>(can::WireFsmState::kOnHold));
static_assert(static_cast<int>(FsmState::kDeformed) == static_cast<int>(can::WireFsmState::kDeformed));
static_assert(static_cast<int>(EventKind::kDeformed) == static_cast<int>(can::WireEventKind::kDeformed));
static_assert(static_cast<int>(EventKind::kContactLost) == static_cast<int>(can::WireEventKind::kContactLost));
static_assert(static_cast<int>(EventKind::kObjectFell) == static_cast<int>(can::WireEventKind::kObjectFell));
static_assert(static_cast<int>(EventKind::kTrackingLost) == static_cast<int>(can::WireEventKind::kTrackingLost));

can::WireFsmState ToWire(FsmState state) { return static_cast<can::WireFsmState>(state); }

can::WireEventKind ToWire(EventKind kind) { return static_cast<can::WireEventKind>(kind); }

can::WireEvent ToWire(const GraspEvent& event) {
  can::WireEvent w;
  w.kind = ToWire(event.kind);
  w.frame = event.frame;
  w.deformation_level = event.deformation_level;
  w.intersection_level = event.intersection_level;
  return w;
}

GraspEvent FromWire(const can::WireEvent& event) {
  GraspEvent e;
  e.kind = static_cast<EventKind>(event.kind);
  e.frame = event.frame;
  e.deformation_level = event.deformation_level;
  e.intersection_level = event.intersection_level;
  return e;
}

can::MeasurementMessage ToWire(const FrameMeasurements& m) {
  can::MeasurementMessage msg;
  msg.fsm = ToWire(m.fsm);
  msg.deformation_level = std::clamp(m.deformation_level, 0.0f, 1.0f);
  msg.object_found = m.object_found;
  msg.hand_volume = m.hand_volume;
  msg.object_volume = m.object_found ? m.object_volume : 0.0;
  msg.intersection_volume = m.object_found ? m.intersection_volume : 0.0;
  return msg;
}

}  // namespace gw
