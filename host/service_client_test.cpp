// ServiceClient (the tester side of `graspwatch service`) against the module side that
// `graspwatch run` answers with (ServiceChannel: ISO-TP endpoint + ServiceHandler), in process:
// a CanBus whose Send hands request frames to the channel and whose Receive takes the channel's
// response frames, on a simulated clock advanced by the client's idle hook.

#include <doctest/doctest.h>

#include <cstring>
#include <deque>
#include <memory>
#include <string>

#include "service/service_channel.h"
#include "testing/make_service_channel.h"
#include "host/service_client.h"
#include "core/alloc_counter.h"
#include "service/service_handler.h"

namespace gw::host {
namespace {

class ModuleBus final : public can::CanBus {
 public:
  explicit ModuleBus(ServiceChannel& ch) : ch_(ch) {}

  Status Receive(can::BusFrame& out, bool& got) override {
    got = false;
    if (!injected.empty()) {
      out = injected.front();
      injected.pop_front();
      got = true;
      return Status::Ok();
    }
    can::CanFrame f;
    if (ch_.PopTx(f, now)) {
      out = can::BusFrame::FromClassic(f, now);
      got = true;
      ++counters_.rx_frames;
    }
    return Status::Ok();
  }
  Status Send(const can::BusFrame& b) override {
    ++counters_.tx_frames;
    if (refuse_sends) {
      ++counters_.tx_dropped;
      return Unavailable("transmit queue full");
    }
    if (mute || b.id != 0x7A0) return Status::Ok();  // the module hears only its request id
    ch_.OnFrame(b.ToClassic(), now).IgnoreError();  // a rejected frame is counted by the endpoint
    return Status::Ok();
  }
  const can::BusCounters& counters() const override { return counters_; }
  const char* name() const override { return "modulebus"; }

  std::int64_t now = 1'000'000;
  bool mute = false;          // the module hears nothing (not running)
  bool refuse_sends = false;  // our transmit queue is full
  std::deque<can::BusFrame> injected;  // delivered before the module's own frames
  int idle_calls = 0;

 private:
  ServiceChannel& ch_;
  can::BusCounters counters_;
};

std::int64_t Now(void* ctx) { return static_cast<ModuleBus*>(ctx)->now; }
void Idle(void* ctx, std::int64_t) {
  auto* b = static_cast<ModuleBus*>(ctx);
  ++b->idle_calls;
  b->now += 1000;
}

struct Fixture {
  PipelineConfig live;
  std::unique_ptr<ServiceChannel> ch;
  std::unique_ptr<ModuleBus> bus;
  ServiceClient client;
  static inline service::ServiceResponse resp;  // ~5 KB each: not on the stack
  static inline service::ServiceRequest req;

  explicit Fixture(std::int64_t timeout_us = 200'000) {
    Result<std::unique_ptr<ServiceChannel>> c = testing::MakeServiceChannel(live);
    REQUIRE(c.ok());
    ch = std::move(*c);
    bus = std::make_unique<ModuleBus>(*ch);
    ServiceClientOptions o;
    o.timeout_us = timeout_us;
    REQUIRE(client.Init(*bus, o, &Now, &Idle, bus.get()).ok());
    req = {};
    resp = {};
  }
  Status Call(service::RequestKind kind) {
    req.kind = kind;
    return client.Call(req, resp);
  }
};

const service::FieldValue* Find(const service::ServiceResponse& r, std::uint32_t field) {
  for (std::size_t i = 0; i < r.value_count; ++i) {
    if (r.values[i].field == field) return &r.values[i];
  }
  return nullptr;
}

}  // namespace

TEST_CASE("service client: GetConfig returns every field with the module's values (multi-frame, flow control)") {
  Fixture fx;
  fx.live.curvature.radius = 0.0175f;
  REQUIRE(fx.Call(service::RequestKind::kGetConfig).ok());
  CHECK(fx.resp.reason == service::Reason::kOk);
  CHECK(fx.resp.sequence == fx.req.sequence);
  CHECK(fx.resp.value_count == service::ConfigFields().size());
  const service::FieldValue* r = Find(fx.resp, 60);  // curvature.radius
  REQUIRE(r != nullptr);
  CHECK(r->kind == service::ValueKind::kReal);
  CHECK(r->real == 0.0175f);
  // A response of ~70 fields is many frames: the client sent flow control for it.
  CHECK(fx.ch->endpoint().counters().responses == 1);
  CHECK(fx.bus->counters().tx_frames >= 2);  // the request (SF) + our FC for the response
}

TEST_CASE("service client: writes refused outside maintenance, accepted in it, maintenance left") {
  Fixture fx;
  fx.req.value_count = 1;
  fx.req.values[0] = {91, service::ValueKind::kReal, 6.5f, 0, false};  // detector.sigma_k
  REQUIRE(fx.Call(service::RequestKind::kSetConfig).ok());
  CHECK(fx.resp.reason == service::Reason::kNotInMaintenance);
  CHECK(fx.live.detector.sigma_k != 6.5f);

  fx.ch->SetState(can::ModuleState::kIdle);
  fx.req.maintenance = true;
  REQUIRE(fx.Call(service::RequestKind::kSetMaintenance).ok());
  CHECK(fx.resp.reason == service::Reason::kOk);
  CHECK(fx.ch->maintenance());

  fx.req.value_count = 1;
  fx.req.values[0] = {91, service::ValueKind::kReal, 6.5f, 0, false};
  REQUIRE(fx.Call(service::RequestKind::kSetConfig).ok());
  CHECK(fx.resp.reason == service::Reason::kOk);
  CHECK(fx.live.detector.sigma_k == 6.5f);

  fx.req.values[0] = {91, service::ValueKind::kReal, -1.0f, 0, false};  // out of range
  REQUIRE(fx.Call(service::RequestKind::kSetConfig).ok());
  CHECK(fx.resp.reason == service::Reason::kOutOfRange);
  CHECK(fx.resp.field == 91);
  CHECK(fx.live.detector.sigma_k == 6.5f);

  fx.req.maintenance = false;
  REQUIRE(fx.Call(service::RequestKind::kSetMaintenance).ok());
  CHECK(fx.resp.reason == service::Reason::kOk);
  CHECK_FALSE(fx.ch->maintenance());
}

TEST_CASE("service client: diagnostics carry the stage timings, signature and counters") {
  Fixture fx;
  REQUIRE(fx.Call(service::RequestKind::kGetDiagnostics).ok());
  CHECK(fx.resp.reason == service::Reason::kOk);
  REQUIRE(fx.resp.has_diagnostics);
  CHECK(fx.resp.diagnostics.stage_count == kStageCount);
  CHECK(fx.resp.diagnostics.counter_count > 0);
}

TEST_CASE("service client: no module -> DeadlineExceeded after the timeout, saying where it stopped") {
  Fixture fx(300'000);
  fx.bus->mute = true;
  const std::int64_t t0 = fx.bus->now;
  const Status s = fx.Call(service::RequestKind::kGetConfig);
  CHECK(s.code() == StatusCode::kDeadlineExceeded);
  CHECK(std::string(s.message()).find("waiting for a response") != std::string::npos);
  CHECK(fx.bus->now - t0 >= 300'000);
  CHECK(fx.bus->now - t0 <= 302'000);
  // The same client works once the module answers again.
  fx.bus->mute = false;
  REQUIRE(fx.Call(service::RequestKind::kGetConfig).ok());
  CHECK(fx.resp.reason == service::Reason::kOk);
}

TEST_CASE("service client: a long request whose flow control never comes -> DeadlineExceeded (flow control)") {
  Fixture fx(100'000);
  fx.bus->mute = true;
  fx.req.value_count = service::kMaxSetValues;  // > 7 bytes: a first frame, then FC awaited
  for (std::size_t i = 0; i < service::kMaxSetValues; ++i) {
    fx.req.values[i] = {91, service::ValueKind::kReal, 5.0f, 0, false};
  }
  const Status s = fx.Call(service::RequestKind::kSetConfig);
  CHECK(s.code() == StatusCode::kDeadlineExceeded);
  CHECK(std::string(s.message()).find("flow control") != std::string::npos);
}

TEST_CASE("service client: a full transmit queue -> Unavailable naming the bus") {
  Fixture fx;
  fx.bus->refuse_sends = true;
  const Status s = fx.Call(service::RequestKind::kGetConfig);
  CHECK(s.code() == StatusCode::kUnavailable);
  CHECK(std::string(s.message()).find("modulebus") != std::string::npos);
}

TEST_CASE("service client: stale responses and foreign frames are skipped and counted") {
  Fixture fx;
  // A stale single-frame response (another sequence number) and a frame of another id arrive
  // before the module's answer.
  static service::ServiceResponse stale;
  stale = {};
  stale.sequence = 999;
  stale.reason = service::Reason::kBusy;
  std::uint8_t bytes[64];
  Result<std::size_t> n = service::EncodeResponse(stale, bytes);
  REQUIRE(n.ok());
  REQUIRE(*n <= 7);
  can::CanFrame sf;
  sf.id = 0x7A8;
  sf.len = static_cast<std::uint8_t>(*n + 1);
  sf.data[0] = static_cast<std::uint8_t>(*n);  // single frame, length n
  std::memcpy(sf.data + 1, bytes, *n);
  fx.bus->injected.push_back(can::BusFrame::FromClassic(sf));
  can::CanFrame other;
  other.id = 0x123;
  other.len = 2;
  fx.bus->injected.push_back(can::BusFrame::FromClassic(other));
  REQUIRE(fx.Call(service::RequestKind::kGetConfig).ok());
  CHECK(fx.resp.reason == service::Reason::kOk);
  CHECK(fx.resp.sequence == fx.req.sequence);
  CHECK(fx.client.counters().stale_responses == 1);
  CHECK(fx.client.counters().foreign_frames == 1);
}

TEST_CASE("service client: Init errors") {
  PipelineConfig live;
  Result<std::unique_ptr<ServiceChannel>> c = testing::MakeServiceChannel(live);
  REQUIRE(c.ok());
  ModuleBus bus(**c);
  ServiceClient client;
  ServiceClientOptions o;
  o.response_id = o.request_id;
  CHECK(client.Init(bus, o, &Now, &Idle, &bus).code() == StatusCode::kInvalidArgument);
  o = {};
  o.request_id = 0x800;
  CHECK(client.Init(bus, o, &Now, &Idle, &bus).code() == StatusCode::kInvalidArgument);
  o = {};
  o.timeout_us = 0;
  CHECK(client.Init(bus, o, &Now, &Idle, &bus).code() == StatusCode::kInvalidArgument);
  o = {};
  CHECK(client.Init(bus, o, nullptr, &Idle, &bus).code() == StatusCode::kInvalidArgument);
  static service::ServiceRequest req;
  static service::ServiceResponse resp;
  CHECK(client.Call(req, resp).code() == StatusCode::kFailedPrecondition);
}

TEST_CASE("service client: a call allocates nothing") {
  Fixture fx;
  REQUIRE(fx.Call(service::RequestKind::kGetConfig).ok());  // warm-up
  alloc::Scope scope;
  REQUIRE(fx.Call(service::RequestKind::kGetConfig).ok());
  REQUIRE(fx.Call(service::RequestKind::kGetDiagnostics).ok());
  CHECK(scope.allocations() == 0);
}

}  // namespace gw::host
