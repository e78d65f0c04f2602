#include "runtime/bus_output.h"

#include <doctest/doctest.h>

#include <cmath>
#include <string>
#include <vector>

#include "core/alloc_counter.h"

namespace gw {
namespace {

FrameMeasurements Measurements(FsmState fsm, float level, bool found) {
  FrameMeasurements m;
  m.fsm = fsm;
  m.deformation_level = level;
  m.object_found = found;
  m.hand_volume = 250e-6;
  m.object_volume = 100e-6;
  m.intersection_volume = 40e-6;
  return m;
}

GraspEvent Event(EventKind kind, std::uint32_t frame, float d, float io) {
  GraspEvent e;
  e.kind = kind;
  e.frame = frame;
  e.deformation_level = d;
  e.intersection_level = io;
  return e;
}

struct Sent {
  can::CanFrame frame;
  BusFrameKind kind;
};

TEST_CASE("the pipeline's names are the wire's names") {
  for (FsmState s : {FsmState::kUndeformed, FsmState::kOnHold, FsmState::kDeformed}) {
    CHECK(std::string(can::WireFsmStateName(ToWire(s))) == FsmStateName(s));
  }
  for (EventKind k : {EventKind::kDeformed, EventKind::kContactLost, EventKind::kObjectFell, EventKind::kTrackingLost}) {
    CHECK(std::string(can::WireEventKindName(ToWire(k))) == EventKindName(k));
  }
}

TEST_CASE("a frame's output: the measurement, then its events in order, each decodable") {
  can::CanIdPlan plan;
  BusOutput out(plan);
  can::E2eReceiver mrx;
  can::E2eReceiver erx;
  std::vector<Sent> sent;
  auto sink = [&](const can::CanFrame& f, BusFrameKind k) { sent.push_back({f, k}); };
  for (std::uint32_t frame = 0; frame < 20; ++frame) {  // past the 4-bit counter's wrap
    sent.clear();
    const GraspEvent events[] = {Event(EventKind::kContactLost, frame, 0.25f, 0.01f),
                                 Event(EventKind::kObjectFell, frame, 0.5f, 0.0f)};
    const std::span<const GraspEvent> these(events, frame % 2 == 0 ? 2 : 0);
    const BusOutputResult r = out.Encode(Measurements(FsmState::kOnHold, 1.7f, frame % 3 != 0), these, sink);
    REQUIRE(r.errors == 0);
    REQUIRE(r.first_error.ok());
    REQUIRE(r.frames == 1 + these.size());
    REQUIRE(sent.size() == r.frames);
    CHECK(sent[0].kind == BusFrameKind::kMeasurement);
    CHECK(sent[0].frame.id == plan.measurement);
    can::MeasurementMessage m;
    REQUIRE(can::DecodeMeasurement(sent[0].frame, plan.measurement, mrx, m).ok());
    CHECK(m.fsm == can::WireFsmState::kOnHold);
    CHECK(m.deformation_level == doctest::Approx(1.0));  // clamped
    CHECK(m.e2e.counter == frame % 15);  // E2E Profile 1 counts 0..14
    CHECK(m.object_found == (frame % 3 != 0));
    CHECK(m.hand_volume == doctest::Approx(250e-6).epsilon(1e-3));
    CHECK(m.object_volume == doctest::Approx(frame % 3 != 0 ? 100e-6 : 0.0).epsilon(1e-3));
    for (std::size_t i = 0; i < these.size(); ++i) {
      CHECK(sent[1 + i].kind == BusFrameKind::kEvent);
      can::EventMessage e;
      REQUIRE(can::DecodeEvent(sent[1 + i].frame, plan.event, erx, e).ok());
      CHECK(e.event.kind == ToWire(these[i].kind));
      CHECK(FromWire(e.event).kind == these[i].kind);
      CHECK(e.event.frame == frame);
      CHECK(e.event.deformation_level == doctest::Approx(these[i].deformation_level).epsilon(1e-3));
      CHECK(e.e2e.lost_before == 0);  // the event counter runs on its own sequence
    }
  }
}

TEST_CASE("a refused frame is counted, spends its counter, and the rest are still encoded") {
  can::CanIdPlan plan;
  BusOutput out(plan);
  std::vector<Sent> sent;
  auto sink = [&](const can::CanFrame& f, BusFrameKind k) { sent.push_back({f, k}); };
  const GraspEvent events[] = {Event(EventKind::kDeformed, 7, 0.1f, 0.2f), Event(EventKind::kDeformed, 7, NAN, 0.2f),
                               Event(EventKind::kContactLost, 7, 0.1f, 0.0f)};
  const BusOutputResult r = out.Encode(Measurements(FsmState::kDeformed, NAN, true), events, sink);
  CHECK(r.errors == 2);
  CHECK(r.frames == 2);
  CHECK(r.first_error.code() == StatusCode::kInvalidArgument);
  CHECK(std::string(r.first_error.message()).find("GW_MEASUREMENT") != std::string::npos);
  REQUIRE(sent.size() == 2);
  can::E2eReceiver erx;
  can::EventMessage e;
  REQUIRE(can::DecodeEvent(sent[0].frame, plan.event, erx, e).ok());
  CHECK(e.e2e.counter == 0);
  REQUIRE(can::DecodeEvent(sent[1].frame, plan.event, erx, e).ok());
  CHECK(e.e2e.counter == 2);  // the refused event spent counter 1: the receiver sees a loss
  CHECK(e.e2e.lost_before == 1);
}

TEST_CASE("encoding allocates nothing") {
  can::CanIdPlan plan;
  BusOutput out(plan);
  std::uint32_t n = 0;
  auto sink = [&](const can::CanFrame&, BusFrameKind) { ++n; };
  const GraspEvent events[] = {Event(EventKind::kDeformed, 1, 0.3f, 0.2f)};
  const FrameMeasurements m = Measurements(FsmState::kDeformed, 0.3f, true);
  alloc::Scope scope;
  for (int i = 0; i < 100; ++i) (void)out.Encode(m, events, sink);
  CHECK(scope.allocations() == 0);
  CHECK(n == 200);
}

}  // namespace
}  // namespace gw
