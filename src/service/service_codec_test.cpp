#include "service/service_codec.h"

#include <doctest/doctest.h>

#include <cstring>
#include <string>
#include <vector>

namespace gw::service {
namespace {

std::vector<std::uint8_t> Bytes(std::initializer_list<int> b) {
  std::vector<std::uint8_t> v;
  for (int x : b) v.push_back(static_cast<std::uint8_t>(x));
  return v;
}

TEST_CASE("hand-encoded protobuf requests decode as the schema says") {
  ServiceRequest r;
  // sequence = 5 (field 1, varint), get_config = {} (field 2, length 0).
  REQUIRE(DecodeRequest(Bytes({0x08, 0x05, 0x12, 0x00}), r).ok());
  CHECK(r.sequence == 5);
  CHECK(r.kind == RequestKind::kGetConfig);
  REQUIRE(DecodeRequest(Bytes({0x22, 0x00}), r).ok());
  CHECK(r.kind == RequestKind::kGetDiagnostics);
  CHECK(r.sequence == 0);
  // set_config (field 3) { values (field 1) { field: 60, real: 0.03f } } — 0.03f = 0x3CF5C28F.
  REQUIRE(DecodeRequest(Bytes({0x1A, 0x09, 0x0A, 0x07, 0x08, 0x3C, 0x15, 0x8F, 0xC2, 0xF5, 0x3C}), r).ok());
  CHECK(r.kind == RequestKind::kSetConfig);
  REQUIRE(r.value_count == 1);
  CHECK(r.values[0].field == 60);
  CHECK(r.values[0].kind == ValueKind::kReal);
  CHECK(r.values[0].real == 0.03f);
  // integer -3 (sint64, field 3, zigzag 5), flag true (field 4).
  REQUIRE(DecodeRequest(Bytes({0x1A, 0x0A, 0x0A, 0x04, 0x08, 0x46, 0x18, 0x05, 0x0A, 0x02, 0x08, 0x49}), r).ok());
  REQUIRE(r.value_count == 2);
  CHECK(r.values[0].field == 70);
  CHECK(r.values[0].kind == ValueKind::kInteger);
  CHECK(r.values[0].integer == -3);
  CHECK(r.values[1].field == 73);
  CHECK(r.values[1].kind == ValueKind::kNone);  // no value: the handler calls it malformed
  // sequence 7, set_maintenance (field 5) { enable: true }; then { enable: false }.
  REQUIRE(DecodeRequest(Bytes({0x08, 0x07, 0x2A, 0x02, 0x08, 0x01}), r).ok());
  CHECK(r.kind == RequestKind::kSetMaintenance);
  CHECK(r.sequence == 7);
  CHECK(r.maintenance);
  REQUIRE(DecodeRequest(Bytes({0x2A, 0x02, 0x08, 0x00}), r).ok());
  CHECK(r.kind == RequestKind::kSetMaintenance);
  CHECK_FALSE(r.maintenance);
  // enable is required.
  CHECK(DecodeRequest(Bytes({0x2A, 0x00}), r).code() == StatusCode::kDataLoss);
  // And the encoder writes exactly these bytes.
  ServiceRequest m;
  m.sequence = 7;
  m.kind = RequestKind::kSetMaintenance;
  m.maintenance = true;
  std::uint8_t buf[16];
  const Result<std::size_t> n = EncodeRequest(m, buf);
  REQUIRE(n.ok());
  CHECK(std::vector<std::uint8_t>(buf, buf + *n) == std::vector<std::uint8_t>({0x08, 0x07, 0x2A, 0x02, 0x08, 0x01}));
}

TEST_CASE("undecodable requests are kDataLoss or kInvalidArgument with a reason") {
  ServiceRequest r;
  Status s = DecodeRequest(Bytes({0x08}), r);  // truncated varint
  CHECK(s.code() == StatusCode::kDataLoss);
  CHECK(std::string(s.message()).find("request") != std::string::npos);
  CHECK(DecodeRequest(Bytes({0x1A, 0x05, 0x0A}), r).code() == StatusCode::kDataLoss);  // length beyond the end
  CHECK(DecodeRequest(Bytes({0x1A, 0x02, 0x0A, 0x00}), r).code() == StatusCode::kDataLoss);  // FieldValue without field
  CHECK(DecodeRequest(Bytes({0x08, 0x01}), r).code() == StatusCode::kInvalidArgument);  // no operation
  CHECK(DecodeRequest({}, r).code() == StatusCode::kInvalidArgument);
  // 17 values: one beyond max_count.
  std::vector<std::uint8_t> set = {0x1A, 0};
  for (int i = 0; i < 17; ++i) {
    for (int b : {0x0A, 0x04, 0x08, 0x01, 0x20, 0x01}) set.push_back(static_cast<std::uint8_t>(b));
  }
  set[1] = static_cast<std::uint8_t>(set.size() - 2);
  CHECK(DecodeRequest(set, r).code() == StatusCode::kDataLoss);
  set.resize(2 + 16 * 6);
  set[1] = static_cast<std::uint8_t>(set.size() - 2);
  REQUIRE(DecodeRequest(set, r).ok());
  CHECK(r.value_count == 16);
}

TEST_CASE("request round trip") {
  ServiceRequest in;
  in.sequence = 0xABCDEF;
  in.kind = RequestKind::kSetConfig;
  in.value_count = 3;
  in.values[0] = {60, ValueKind::kReal, -1.5e-3f, 0, false};
  in.values[1] = {130, ValueKind::kInteger, 0.0f, -(std::int64_t{1} << 40), false};
  in.values[2] = {73, ValueKind::kFlag, 0.0f, 0, true};
  std::uint8_t buf[kMaxRequestBytes];
  const Result<std::size_t> n = EncodeRequest(in, buf);
  REQUIRE(n.ok());
  ServiceRequest out;
  REQUIRE(DecodeRequest(std::span<const std::uint8_t>(buf, *n), out).ok());
  CHECK(out.sequence == in.sequence);
  CHECK(out.kind == RequestKind::kSetConfig);
  REQUIRE(out.value_count == 3);
  for (std::size_t i = 0; i < 3; ++i) {
    CHECK(out.values[i].field == in.values[i].field);
    CHECK(out.values[i].kind == in.values[i].kind);
  }
  CHECK(out.values[0].real == in.values[0].real);
  CHECK(out.values[1].integer == in.values[1].integer);
  CHECK(out.values[2].flag);
  in.value_count = kMaxSetValues + 1;
  CHECK(EncodeRequest(in, buf).status().code() == StatusCode::kInvalidArgument);
  in.value_count = 3;
  CHECK(EncodeRequest(in, std::span<std::uint8_t>(buf, 4)).status().code() == StatusCode::kResourceExhausted);
}

TEST_CASE("response round trip at the bounds fits one ISO-TP message") {
  static ServiceResponse in;
  in = ServiceResponse{};
  in.sequence = 77;
  in.reason = Reason::kOutOfRange;
  in.state = can::ModuleState::kMaintenance;
  in.field = 60;
  std::memset(in.message, 'm', kMaxMessage - 1);
  in.value_count = kMaxConfigValues;
  for (std::size_t i = 0; i < kMaxConfigValues; ++i) {
    in.values[i].field = static_cast<std::uint32_t>(1000000 + i);
    in.values[i].kind = ValueKind::kInteger;
    in.values[i].integer = -(std::int64_t{1} << 62) + static_cast<std::int64_t>(i);
  }
  in.has_diagnostics = true;
  DiagnosticsData& d = in.diagnostics;
  d.stage_count = kMaxStages;
  for (std::size_t i = 0; i < kMaxStages; ++i) {
    std::memset(d.stages[i].name, 's', kMaxStageName - 1);
    d.stages[i].ns = ~std::uint64_t{0} - i;
  }
  d.signature_count = kMaxSignature;
  for (std::size_t i = 0; i < kMaxSignature; ++i) d.signature[i] = 0.5f + static_cast<float>(i);
  d.counter_count = kMaxCounters;
  for (std::size_t i = 0; i < kMaxCounters; ++i) {
    std::memset(d.counters[i].name, 'c', kMaxCounterName - 1);
    d.counters[i].value = ~std::uint64_t{0};
  }
  static std::uint8_t buf[kMaxResponseBytes];
  const Result<std::size_t> n = EncodeResponse(in, buf);
  REQUIRE(n.ok());
  CHECK(*n <= 4095);
  static ServiceResponse out;
  REQUIRE(DecodeResponse(std::span<const std::uint8_t>(buf, *n), out).ok());
  CHECK(out.sequence == 77);
  CHECK(out.reason == Reason::kOutOfRange);
  CHECK(out.state == can::ModuleState::kMaintenance);
  CHECK(out.field == 60);
  CHECK(std::string(out.message) == std::string(kMaxMessage - 1, 'm'));
  REQUIRE(out.value_count == kMaxConfigValues);
  CHECK(out.values[71].integer == in.values[71].integer);
  REQUIRE(out.has_diagnostics);
  CHECK(out.diagnostics.stage_count == kMaxStages);
  CHECK(out.diagnostics.stages[3].ns == in.diagnostics.stages[3].ns);
  CHECK(std::string(out.diagnostics.stages[3].name) == std::string(kMaxStageName - 1, 's'));
  CHECK(out.diagnostics.signature_count == kMaxSignature);
  CHECK(out.diagnostics.signature[127] == 127.5f);
  CHECK(out.diagnostics.counter_count == kMaxCounters);
  CHECK(std::string(out.diagnostics.counters[0].name) == std::string(kMaxCounterName - 1, 'c'));
  // Over a bound: refused, not truncated.
  in.diagnostics.counter_count = kMaxCounters + 1;
  CHECK(EncodeResponse(in, buf).status().code() == StatusCode::kInvalidArgument);
}

TEST_CASE("a response with an unknown reason or state is rejected") {
  // reason (field 2) = 9, state (field 5) = 3.
  ServiceResponse out;
  CHECK(DecodeResponse(Bytes({0x10, 0x09, 0x28, 0x03}), out).code() == StatusCode::kDataLoss);
  CHECK(DecodeResponse(Bytes({0x10, 0x01, 0x28, 0x07}), out).code() == StatusCode::kDataLoss);
  REQUIRE(DecodeResponse(Bytes({0x10, 0x01, 0x28, 0x03}), out).ok());
  CHECK(out.reason == Reason::kNotInMaintenance);
  CHECK(std::string(ReasonName(out.reason)) == "NOT_IN_MAINTENANCE");
  // NOT_IDLE (7) is the last known reason.
  REQUIRE(DecodeResponse(Bytes({0x10, 0x07, 0x28, 0x02}), out).ok());
  CHECK(out.reason == Reason::kNotIdle);
  CHECK(std::string(ReasonName(out.reason)) == "NOT_IDLE");
  CHECK(DecodeResponse(Bytes({0x10, 0x08, 0x28, 0x01}), out).code() == StatusCode::kDataLoss);
}

}  // namespace
}  // namespace gw::service
