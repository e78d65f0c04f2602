#include "service/service_endpoint.h"

#include <doctest/doctest.h>

#include <cstring>
#include <string>
#include <vector>

#include "core/alloc_counter.h"

namespace gw::service {
namespace {

using can::CanFrame;
namespace isotp = can::isotp;

Status PersistOk(const PipelineConfig&, const RunSettings&, void*) { return Status::Ok(); }

// The tester's side of the channel, built from the same ISO-TP machines: requests on 0x7A0,
// responses (and our FCs) read from 0x7A8. Buffers are sized once, so exchanges allocate nothing.
struct Bench {
  PipelineConfig config;
  RunSettings settings;
  ServiceHandler handler;
  std::vector<std::byte> memory;
  ServiceEndpoint endpoint;
  isotp::Sender tester_tx;
  isotp::Receiver tester_rx;
  std::vector<std::uint8_t> tester_buffer = std::vector<std::uint8_t>(isotp::kMaxPayload);
  std::vector<std::uint8_t> request_bytes = std::vector<std::uint8_t>(kMaxRequestBytes);
  std::vector<std::uint8_t> response_bytes = std::vector<std::uint8_t>(kMaxResponseBytes);
  std::size_t response_size = 0;
  std::int64_t now = 0;
  std::size_t frames_out = 0;

  explicit Bench(const ServiceEndpointConfig& cfg = {}) {
    REQUIRE(handler.Init(config, settings, &PersistOk, nullptr).ok());
    Arena sizing;
    ServiceEndpoint probe;
    REQUIRE(probe.Init(sizing, handler, cfg).ok());
    memory.resize(sizing.used() + Arena::kSlack);
    Arena arena(memory);
    REQUIRE(endpoint.Init(arena, handler, cfg).ok());
    isotp::SenderConfig sc;
    sc.tx_id = cfg.request_id;
    REQUIRE(tester_tx.Init(sc).ok());
    isotp::ReceiverConfig rc;
    rc.tx_id = cfg.request_id;
    rc.block_size = 3;
    rc.st_min = 0xF2;  // 200 us
    REQUIRE(tester_rx.Init(tester_buffer, rc).ok());
  }

  // Moves frames both ways until the tester holds a response (true) or nothing moves (false).
  bool Pump() {
    for (int guard = 0; guard < 20000; ++guard) {
      bool moved = false;
      CanFrame f;
      if (tester_tx.NextFrame(now, f)) {
        moved = true;
        if (!endpoint.OnFrame(f, now).ok()) return false;
      }
      while (endpoint.PopTx(f, now)) {
        moved = true;
        ++frames_out;
        if (f.id != 0x7A8 || f.len != 8) return false;
        if (isotp::PciType(f) == 3) {
          if (!tester_tx.OnFlowControl(f, now).ok()) return false;
          continue;
        }
        isotp::Receiver::Output out;
        if (!tester_rx.OnFrame(f, now, out).ok()) return false;
        if (out.send_flow_control && !endpoint.OnFrame(out.flow_control, now).ok()) return false;
        if (out.message_ready) {
          std::memcpy(response_bytes.data(), out.message.data(), out.message.size());
          response_size = out.message.size();
          return true;
        }
      }
      now += 100;
      if (!moved && !tester_tx.busy() && !endpoint.sending() && guard > 100) return false;
    }
    return false;
  }

  bool SendRaw(std::span<const std::uint8_t> bytes) { return tester_tx.Start(bytes, now).ok(); }

  bool Exchange(const ServiceRequest& req, ServiceResponse& resp) {
    const Result<std::size_t> n = EncodeRequest(req, request_bytes);
    if (!n.ok() || !SendRaw(std::span<const std::uint8_t>(request_bytes.data(), *n))) return false;
    if (!Pump()) return false;
    return DecodeResponse(std::span<const std::uint8_t>(response_bytes.data(), response_size), resp).ok();
  }
};

TEST_CASE("get config over the bus: multi-frame response with the tester's BS and STmin") {
  Bench b;
  static ServiceResponse resp;
  ServiceRequest req;
  req.sequence = 21;
  req.kind = RequestKind::kGetConfig;
  REQUIRE(b.Exchange(req, resp));
  CHECK(resp.sequence == 21);
  CHECK(resp.reason == Reason::kOk);
  CHECK(resp.value_count == ConfigFields().size());
  CHECK(b.response_size > 7);  // segmented
  CHECK(b.endpoint.counters().requests == 1);
  CHECK(b.endpoint.counters().responses == 1);
  CHECK(b.endpoint.sender_counters().messages == 1);
  CHECK(b.endpoint.sender_counters().timeouts == 0);
  CHECK(b.tester_rx.counters().messages == 1);
}

TEST_CASE("set config over the bus: only in maintenance, then applied") {
  Bench b;
  static ServiceResponse resp;
  ServiceRequest req;
  req.sequence = 3;
  req.kind = RequestKind::kSetConfig;
  req.value_count = 2;
  req.values[0] = {80, ValueKind::kReal, 0.003f, 0, false};
  req.values[1] = {81, ValueKind::kInteger, 0.0f, 2, false};
  b.handler.set_state(can::ModuleState::kSupervising);
  REQUIRE(b.Exchange(req, resp));
  CHECK(resp.reason == Reason::kNotInMaintenance);
  CHECK(resp.state == can::ModuleState::kSupervising);
  CHECK(b.config.delta.delta != 0.003f);
  b.handler.set_state(can::ModuleState::kMaintenance);
  REQUIRE(b.Exchange(req, resp));
  CHECK(resp.reason == Reason::kOk);
  CHECK(b.config.delta.delta == 0.003f);
  CHECK(b.config.delta.alpha == 2);
}

TEST_CASE("an undecodable request is answered MALFORMED; foreign ids are ignored") {
  Bench b;
  static ServiceResponse resp;
  const std::uint8_t junk[] = {0x1A, 0x05, 0x0A, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF};
  REQUIRE(b.SendRaw(junk));
  REQUIRE(b.Pump());
  REQUIRE(DecodeResponse(std::span<const std::uint8_t>(b.response_bytes.data(), b.response_size), resp).ok());
  CHECK(resp.reason == Reason::kMalformed);
  CHECK(std::string(resp.message).find("undecodable") != std::string::npos);
  CHECK(b.endpoint.counters().malformed == 1);
  CanFrame other;
  other.id = 0x041;
  other.len = 8;
  CHECK(b.endpoint.OnFrame(other, b.now).ok());
  other.id = 0x7A0;
  other.extended = true;
  CHECK(b.endpoint.OnFrame(other, b.now).ok());
  CHECK(b.endpoint.counters().foreign == 2);
  CanFrame f;
  CHECK_FALSE(b.endpoint.PopTx(f, b.now));
}

TEST_CASE("a request arriving while a response is in flight is answered BUSY afterwards") {
  Bench b;
  // Request 1 (get config) as a single frame; do not acknowledge the response's FF yet.
  ServiceRequest get;
  get.sequence = 1;
  get.kind = RequestKind::kGetConfig;
  std::uint8_t bytes[16];
  const Result<std::size_t> n = EncodeRequest(get, bytes);
  REQUIRE(n.ok());
  REQUIRE(*n <= 7);
  CanFrame sf;
  sf.id = 0x7A0;
  sf.len = 8;
  std::memset(sf.data, 0xCC, 8);
  sf.data[0] = static_cast<std::uint8_t>(*n);
  std::memcpy(sf.data + 1, bytes, *n);
  REQUIRE(b.endpoint.OnFrame(sf, 0).ok());
  CanFrame ff;
  REQUIRE(b.endpoint.PopTx(ff, 0));
  CHECK(isotp::PciType(ff) == 1);
  CHECK_FALSE(b.endpoint.PopTx(ff, 0));  // waiting for the tester's FC
  // Request 2 and 3 while the sender waits.
  get.sequence = 2;
  REQUIRE(EncodeRequest(get, bytes).ok());
  std::memcpy(sf.data + 1, bytes, *n);
  REQUIRE(b.endpoint.OnFrame(sf, 10).ok());
  REQUIRE(b.endpoint.OnFrame(sf, 20).ok());
  CHECK(b.endpoint.counters().busy == 1);
  CHECK(b.endpoint.counters().busy_dropped == 1);
  // Hand the FF to the tester's receiver and let everything run.
  isotp::Receiver::Output out;
  REQUIRE(b.tester_rx.OnFrame(ff, 30, out).ok());
  REQUIRE(out.send_flow_control);
  REQUIRE(b.endpoint.OnFrame(out.flow_control, 30).ok());
  b.now = 30;
  REQUIRE(b.Pump());
  static ServiceResponse resp;
  REQUIRE(DecodeResponse(std::span<const std::uint8_t>(b.response_bytes.data(), b.response_size), resp).ok());
  CHECK(resp.sequence == 1);
  CHECK(resp.reason == Reason::kOk);
  REQUIRE(b.Pump());
  REQUIRE(DecodeResponse(std::span<const std::uint8_t>(b.response_bytes.data(), b.response_size), resp).ok());
  CHECK(resp.sequence == 2);
  CHECK(resp.reason == Reason::kBusy);
}

TEST_CASE("the tester never sending FC: N_Bs timeout, then the endpoint serves again") {
  Bench b;
  ServiceRequest get;
  get.kind = RequestKind::kGetConfig;
  std::uint8_t bytes[16];
  const Result<std::size_t> n = EncodeRequest(get, bytes);
  REQUIRE(n.ok());
  CanFrame sf;
  sf.id = 0x7A0;
  sf.len = 8;
  sf.data[0] = static_cast<std::uint8_t>(*n);
  std::memcpy(sf.data + 1, bytes, *n);
  REQUIRE(b.endpoint.OnFrame(sf, 0).ok());
  CanFrame f;
  REQUIRE(b.endpoint.PopTx(f, 0));
  b.endpoint.Tick(1000000);
  CHECK_FALSE(b.endpoint.sending());
  CHECK(b.endpoint.sender_counters().timeouts == 1);
  b.now = 2000000;
  static ServiceResponse resp;
  REQUIRE(b.Exchange(get, resp));
  CHECK(resp.reason == Reason::kOk);
}

TEST_CASE("init checks ids; sizing pass touches nothing") {
  PipelineConfig cfg;
  RunSettings settings;
  ServiceHandler h;
  REQUIRE(h.Init(cfg, settings, &PersistOk, nullptr).ok());
  Arena sizing;
  ServiceEndpoint e;
  ServiceEndpointConfig c;
  c.response_id = c.request_id;
  CHECK(e.Init(sizing, h, c).code() == StatusCode::kInvalidArgument);
  c = {};
  c.request_id = 0x800;
  CHECK(e.Init(sizing, h, c).code() == StatusCode::kInvalidArgument);
  REQUIRE(e.Init(sizing, h).ok());
  CHECK(sizing.used() >= 2 * isotp::kMaxPayload + sizeof(ServiceRequest) + sizeof(ServiceResponse));
  std::vector<std::byte> small(1000);
  Arena arena(small);
  CHECK(e.Init(arena, h).code() == StatusCode::kResourceExhausted);
}

TEST_CASE("steady state: OnFrame / PopTx exchanges are allocation-free") {
  Bench b;
  static ServiceResponse resp;
  ServiceRequest get;
  get.kind = RequestKind::kGetConfig;
  ServiceRequest diag;
  diag.kind = RequestKind::kGetDiagnostics;
  REQUIRE(b.Exchange(get, resp));  // warm-up
  Eigen::internal::set_is_malloc_allowed(false);
  gw::alloc::Scope scope;
  bool ok = true;
  for (int i = 0; i < 4; ++i) {
    get.sequence = static_cast<std::uint32_t>(i);
    ok = ok && b.Exchange(get, resp) && b.Exchange(diag, resp);
  }
  const std::uint64_t allocations = scope.allocations();
  Eigen::internal::set_is_malloc_allowed(true);
  CHECK(ok);
  CHECK(allocations == 0);
  CHECK(b.endpoint.counters().responses == 9);
}

}  // namespace
}  // namespace gw::service
