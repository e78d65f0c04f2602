#include "service/service_handler.h"

#include <doctest/doctest.h>

#include <cmath>

#include <cctype>
#include <limits>
#include <map>
#include <string>
#include <type_traits>
#include <vector>

#include "core/alloc_counter.h"
#include "service.pb.h"  // the generated ConfigField names, to cross-check the table
#include "testing/says.h"

namespace gw::service {
namespace {

using ::gw::testing::Says;

struct PersistSpy {
  int calls = 0;
  bool fail = false;
  PipelineConfig last;
  RunSettings last_settings;
};

Status Persist(const PipelineConfig& cfg, const RunSettings& settings, void* ctx) {
  auto* spy = static_cast<PersistSpy*>(ctx);
  ++spy->calls;
  spy->last = cfg;
  spy->last_settings = settings;
  if (spy->fail) return Unavailable("disk full writing /etc/graspwatch.yaml");
  return Status::Ok();
}

// Every field as text, through the table: equal maps <=> equal configurations (for the fields
// the channel can reach).
std::map<std::uint32_t, std::string> Snapshot(const PipelineConfig& c, const RunSettings& r = RunSettings{}) {
  std::map<std::uint32_t, std::string> m;
  for (const ConfigFieldInfo& f : ConfigFields()) {
    const FieldValue v = ReadField(f, c, r);
    m[f.id] = v.kind == ValueKind::kReal ? std::to_string(v.real) : std::to_string(v.integer) + "/" + std::to_string(v.flag);
  }
  return m;
}

FieldValue Real(std::uint32_t id, float x) { return {id, ValueKind::kReal, x, 0, false}; }
FieldValue Int(std::uint32_t id, std::int64_t x) { return {id, ValueKind::kInteger, 0.0f, x, false}; }
FieldValue Flag(std::uint32_t id, bool x) { return {id, ValueKind::kFlag, 0.0f, 0, x}; }

ServiceRequest Set(std::initializer_list<FieldValue> values) {
  ServiceRequest r;
  r.sequence = 9;
  r.kind = RequestKind::kSetConfig;
  for (const FieldValue& v : values) r.values[r.value_count++] = v;
  return r;
}

struct Fixture {
  PipelineConfig config;
  RunSettings settings;
  PersistSpy spy;
  ServiceHandler handler;
  ServiceResponse resp;
  Fixture() {
    REQUIRE(handler.Init(config, settings, &Persist, &spy).ok());
    handler.set_state(can::ModuleState::kMaintenance);
  }
};

TEST_CASE("the field table matches service.proto's ConfigField names and the YAML key paths") {
  std::size_t enum_values = 0;
  for (std::uint32_t id = 1; id <= _gw_service_ConfigField_MAX; ++id) {
    const std::string name = gw_service_ConfigField_name(static_cast<gw_service_ConfigField>(id));
    if (name == "unknown") continue;
    ++enum_values;
    const ConfigFieldInfo* f = FindConfigField(id);
    REQUIRE_MESSAGE(f != nullptr, name);
    std::string expect = f->path;
    for (char& ch : expect) ch = ch == '.' ? '_' : static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
    CHECK(name == expect);
  }
  CHECK(enum_values == ConfigFields().size());
  CHECK(ConfigFields().size() == 104);
  CHECK(FindConfigField(0) == nullptr);
  CHECK(FindConfigField(9999) == nullptr);
  CHECK(FindConfigField(60)->kind == FieldKind::kFloat);
  CHECK(FindConfigField(70)->kind == FieldKind::kInt);
  CHECK(FindConfigField(1)->kind == FieldKind::kU16);
  CHECK(FindConfigField(42)->kind == FieldKind::kU32);
  // A std::size_t field is described by its type: on 32-bit targets (armhf) std::size_t is
  // std::uint32_t, so the table says kU32 there, with the same range the field can hold.
  CHECK(FindConfigField(130)->kind ==
        (std::is_same_v<std::size_t, std::uint32_t> ? FieldKind::kU32 : FieldKind::kSize));
  CHECK(FindConfigField(73)->kind == FieldKind::kBool);
  // Each field has one home: the pipeline's configuration or the run settings.
  for (const ConfigFieldInfo& f : ConfigFields()) {
    const bool pipeline = f.address != nullptr, setting = f.setting != nullptr;
    CHECK_MESSAGE(pipeline != setting, f.path);
    const std::string path(f.path);
    CHECK_MESSAGE(setting == (path.rfind("sensor.", 0) == 0 || path.rfind("calibration.", 0) == 0), f.path);
  }
  const ConfigFieldInfo* stall = FindConfigField(140);
  REQUIRE(stall != nullptr);
  CHECK(std::string(stall->path) == "sensor.stall_ms");
  CHECK(stall->kind == FieldKind::kInt);
  CHECK((stall->address == nullptr));
  CHECK((stall->setting != nullptr));
  PipelineConfig c;
  RunSettings r;
  r.sensor.stall_ms = 345;
  CHECK(FieldAddress(*stall, c, r) == &r.sensor.stall_ms);
  CHECK(ReadField(*stall, c, r).integer == 345);
}

TEST_CASE("get config returns every field with the live values, in any state") {
  Fixture fx;
  fx.config.curvature.radius = 0.031f;
  fx.config.signature.bins = 40;
  fx.config.signature.polynomial = false;
  fx.config.capacity.max_voxels = 54321;
  fx.handler.set_state(can::ModuleState::kSupervising);
  ServiceRequest req;
  req.sequence = 4;
  req.kind = RequestKind::kGetConfig;
  fx.handler.Handle(req, fx.resp);
  CHECK(fx.resp.reason == Reason::kOk);
  CHECK(fx.resp.sequence == 4);
  CHECK(fx.resp.state == can::ModuleState::kSupervising);
  REQUIRE(fx.resp.value_count == 104);
  std::map<std::uint32_t, FieldValue> got;
  for (std::size_t i = 0; i < fx.resp.value_count; ++i) got[fx.resp.values[i].field] = fx.resp.values[i];
  CHECK(got.size() == 104);
  CHECK(got[140].kind == ValueKind::kInteger);
  CHECK(got[140].integer == 200);  // sensor.stall_ms default
  CHECK(got[60].kind == ValueKind::kReal);
  CHECK(got[60].real == 0.031f);
  CHECK(got[70].integer == 40);
  CHECK(got[73].kind == ValueKind::kFlag);
  CHECK_FALSE(got[73].flag);
  CHECK(got[131].integer == 54321);
  CHECK(got[80].real == fx.config.delta.delta);
  CHECK(got[81].integer == fx.config.delta.alpha);
  CHECK(got[11].real == fx.config.workspace.leaf_fraction);
  CHECK(got[1].integer == fx.config.intrinsics.width);
}

TEST_CASE("a write outside maintenance is NOT_IN_MAINTENANCE and changes nothing") {
  Fixture fx;
  const auto before = Snapshot(fx.config);
  for (can::ModuleState s : {can::ModuleState::kStarting, can::ModuleState::kIdle, can::ModuleState::kSupervising,
                             can::ModuleState::kFault}) {
    fx.handler.set_state(s);
    fx.handler.Handle(Set({Real(60, 0.03f)}), fx.resp);
    CHECK(fx.resp.reason == Reason::kNotInMaintenance);
    CHECK(fx.resp.sequence == 9);
    CHECK(Says(fx.resp.message, "maintenance"));
  }
  CHECK(Snapshot(fx.config) == before);
  CHECK(fx.spy.calls == 0);
  CHECK(fx.handler.config_generation() == 0);
  CHECK(fx.handler.counters().writes_rejected == 4);
}

TEST_CASE("accepted writes: all fields applied, persisted first, echoed") {
  Fixture fx;
  fx.handler.Handle(Set({Real(60, 0.03f), Int(70, 48), Flag(73, false), Real(80, 0.002f), Int(81, 2), Int(131, 50000)}),
                    fx.resp);
  REQUIRE_MESSAGE(fx.resp.reason == Reason::kOk, fx.resp.message);
  CHECK(fx.config.curvature.radius == 0.03f);
  CHECK(fx.config.signature.bins == 48);
  CHECK_FALSE(fx.config.signature.polynomial);
  CHECK(fx.config.delta.delta == 0.002f);
  CHECK(fx.config.delta.alpha == 2);
  CHECK(fx.config.capacity.max_voxels == 50000u);
  CHECK(fx.spy.calls == 1);
  CHECK(Snapshot(fx.spy.last) == Snapshot(fx.config));
  CHECK(fx.handler.config_generation() == 1);
  REQUIRE(fx.resp.value_count == 6);
  CHECK(fx.resp.values[0].field == 60);
  CHECK(fx.resp.values[0].real == 0.03f);
  CHECK(fx.resp.values[1].integer == 48);
}

TEST_CASE("out of range: OUT_OF_RANGE naming the field, nothing applied") {
  Fixture fx;
  const auto before = Snapshot(fx.config);
  // ValidatePipelineConfig's range (0, 0.1] m.
  fx.handler.Handle(Set({Int(70, 40), Real(60, 0.5f)}), fx.resp);
  CHECK(fx.resp.reason == Reason::kOutOfRange);
  CHECK(Says(fx.resp.message, "curvature.radius"));
  CHECK(fx.resp.field == 60);
  // The C++ type's range.
  fx.handler.Handle(Set({Int(70, std::int64_t{1} << 40)}), fx.resp);
  CHECK(fx.resp.reason == Reason::kOutOfRange);
  CHECK(Says(fx.resp.message, "signature.bins"));
  CHECK(fx.resp.field == 70);
  fx.handler.Handle(Set({Int(1, -1)}), fx.resp);
  CHECK(fx.resp.reason == Reason::kOutOfRange);
  CHECK(Says(fx.resp.message, "camera.width"));
  fx.handler.Handle(Set({Real(80, std::numeric_limits<float>::quiet_NaN())}), fx.resp);
  CHECK(fx.resp.reason == Reason::kOutOfRange);
  CHECK(Says(fx.resp.message, "delta.delta"));
  // A cross-field rule: max_object_points <= max_voxels.
  fx.handler.Handle(Set({Int(131, 100)}), fx.resp);
  CHECK(fx.resp.reason == Reason::kOutOfRange);
  CHECK(Says(fx.resp.message, "capacity"));
  CHECK(Snapshot(fx.config) == before);
  CHECK(fx.spy.calls == 0);
}

TEST_CASE("segmenter.kind (an enum field): its index over the channel, out of range past the names") {
  Fixture fx;
  const ConfigFieldInfo* kind = FindConfigField(141);
  REQUIRE(kind != nullptr);
  CHECK(std::string(kind->path) == "segmenter.kind");
  CHECK(kind->kind == FieldKind::kEnum);
  CHECK(kind->name_count == 2);
  const auto before = Snapshot(fx.config, fx.settings);
  for (std::int64_t bad : {std::int64_t{2}, std::int64_t{-1}, std::int64_t{256}}) {
    fx.handler.Handle(Set({Int(141, bad)}), fx.resp);
    CHECK(fx.resp.reason == Reason::kOutOfRange);
    CHECK(fx.resp.field == 141);
    CHECK(Says(fx.resp.message, "segmenter.kind"));
  }
  fx.handler.Handle(Set({Real(141, 1.0f)}), fx.resp);
  CHECK(fx.resp.reason == Reason::kMalformed);
  CHECK(Snapshot(fx.config, fx.settings) == before);
  fx.handler.Handle(Set({Int(141, 1), Int(147, 3)}), fx.resp);
  REQUIRE_MESSAGE(fx.resp.reason == Reason::kOk, fx.resp.message);
  CHECK(fx.config.segmenter_kind == SegmenterKind::kSupervoxel);
  CHECK(fx.config.supervoxel.max_iterations == 3);
  CHECK(ReadField(*kind, fx.config, fx.settings).integer == 1);
  fx.handler.Handle(Set({Int(147, 0)}), fx.resp);  // the config's own range, naming the field
  CHECK(fx.resp.reason == Reason::kOutOfRange);
  CHECK(Says(fx.resp.message, "max_iterations"));
}

TEST_CASE("calibration.* (run settings of the drift check): defaults, ranges, written all or nothing") {
  Fixture fx;
  CHECK(fx.settings.calibration.check_hz == 0.0f);  // off by default
  CHECK(fx.settings.calibration.max_drift_mm == 5.0f);
  CHECK(fx.settings.calibration.max_drift_deg == 1.0f);
  const auto before = Snapshot(fx.config, fx.settings);
  struct Bad { std::uint32_t field; float value; const char* key; };
  for (const Bad& b : {Bad{170, -0.1f, "calibration.check_hz"}, Bad{170, 1.01f, "calibration.check_hz"},
                       Bad{170, NAN, "calibration.check_hz"}, Bad{171, 0.0f, "calibration.max_drift_mm"},
                       Bad{171, 2000.0f, "calibration.max_drift_mm"}, Bad{172, 0.0f, "calibration.max_drift_deg"},
                       Bad{172, 91.0f, "calibration.max_drift_deg"}}) {
    fx.handler.Handle(Set({Real(b.field, b.value)}), fx.resp);
    CHECK(fx.resp.reason == Reason::kOutOfRange);
    CHECK(fx.resp.field == b.field);
    CHECK(Says(fx.resp.message, b.key));
  }
  CHECK(Snapshot(fx.config, fx.settings) == before);
  fx.handler.Handle(Set({Real(170, 1.0f), Real(171, 10.0f), Real(172, 2.0f)}), fx.resp);
  REQUIRE_MESSAGE(fx.resp.reason == Reason::kOk, fx.resp.message);
  CHECK(fx.settings.calibration.check_hz == 1.0f);
  CHECK(fx.settings.calibration.max_drift_mm == 10.0f);
  CHECK(fx.settings.calibration.max_drift_deg == 2.0f);
  CHECK(fx.spy.last_settings.calibration.check_hz == 1.0f);
}

TEST_CASE("sensor.stall_ms (a run setting): range 20..10000 ms, persisted with the pipeline, all or nothing") {
  Fixture fx;
  REQUIRE(fx.settings.sensor.stall_ms == 200);
  const auto before = Snapshot(fx.config, fx.settings);
  // Out of range at both ends: OUT_OF_RANGE naming the field; nothing changes, nothing persisted.
  for (std::int64_t ms : {std::int64_t{19}, std::int64_t{0}, std::int64_t{-5}, std::int64_t{10001},
                          std::int64_t{1} << 40}) {
    fx.handler.Handle(Set({Int(140, ms)}), fx.resp);
    CHECK(fx.resp.reason == Reason::kOutOfRange);
    CHECK(fx.resp.field == 140);
    CHECK(Says(fx.resp.message, "sensor.stall_ms"));
  }
  // A valid pipeline value written with a bad setting: neither is applied.
  fx.handler.Handle(Set({Real(60, 0.03f), Int(140, 5)}), fx.resp);
  CHECK(fx.resp.reason == Reason::kOutOfRange);
  CHECK(fx.resp.field == 140);
  fx.handler.Handle(Set({Real(140, 300.0f)}), fx.resp);
  CHECK(fx.resp.reason == Reason::kMalformed);
  CHECK(Snapshot(fx.config, fx.settings) == before);
  CHECK(fx.spy.calls == 0);
  CHECK(fx.handler.config_generation() == 0);
  // The ends of the range are accepted; the hook sees the candidate settings first.
  for (std::int64_t ms : {std::int64_t{20}, std::int64_t{10000}, std::int64_t{350}}) {
    fx.handler.Handle(Set({Int(140, ms)}), fx.resp);
    REQUIRE_MESSAGE(fx.resp.reason == Reason::kOk, fx.resp.message);
    CHECK(fx.settings.sensor.stall_ms == ms);
    CHECK(fx.spy.last_settings.sensor.stall_ms == ms);
    REQUIRE(fx.resp.value_count == 1);
    CHECK(fx.resp.values[0].field == 140);
    CHECK(fx.resp.values[0].integer == ms);
  }
  CHECK(fx.handler.settings().sensor.stall_ms == 350);
  CHECK(fx.handler.config_generation() == 3);
  // With a pipeline field in the same write: both applied, one persist call with both.
  fx.handler.Handle(Set({Real(60, 0.03f), Int(140, 100)}), fx.resp);
  REQUIRE(fx.resp.reason == Reason::kOk);
  CHECK(fx.config.curvature.radius == 0.03f);
  CHECK(fx.settings.sensor.stall_ms == 100);
  CHECK(fx.spy.calls == 4);
  CHECK(fx.spy.last.curvature.radius == 0.03f);
  CHECK(fx.spy.last_settings.sensor.stall_ms == 100);
  // A failed persist leaves the live settings as they were.
  fx.spy.fail = true;
  fx.handler.Handle(Set({Int(140, 700)}), fx.resp);
  CHECK(fx.resp.reason == Reason::kPersistFailed);
  CHECK(fx.settings.sensor.stall_ms == 100);
  // GetConfig reports the live value.
  ServiceRequest get;
  get.kind = RequestKind::kGetConfig;
  fx.handler.Handle(get, fx.resp);
  bool seen = false;
  for (std::size_t i = 0; i < fx.resp.value_count; ++i) {
    if (fx.resp.values[i].field == 140) seen = fx.resp.values[i].integer == 100;
  }
  CHECK(seen);
}

TEST_CASE("unknown fields, wrong types, duplicates and empty writes are rejected") {
  Fixture fx;
  const auto before = Snapshot(fx.config);
  fx.handler.Handle(Set({Real(60, 0.03f), Real(9999, 1.0f)}), fx.resp);
  CHECK(fx.resp.reason == Reason::kUnknownField);
  CHECK(fx.resp.field == 9999);
  CHECK(Says(fx.resp.message, "9999"));
  fx.handler.Handle(Set({Int(60, 1)}), fx.resp);
  CHECK(fx.resp.reason == Reason::kMalformed);
  CHECK(Says(fx.resp.message, "curvature.radius"));
  fx.handler.Handle(Set({Real(73, 1.0f)}), fx.resp);
  CHECK(fx.resp.reason == Reason::kMalformed);
  fx.handler.Handle(Set({Flag(70, true)}), fx.resp);
  CHECK(fx.resp.reason == Reason::kMalformed);
  fx.handler.Handle(Set({FieldValue{60, ValueKind::kNone, 0.0f, 0, false}}), fx.resp);
  CHECK(fx.resp.reason == Reason::kMalformed);
  fx.handler.Handle(Set({Real(60, 0.03f), Real(60, 0.04f)}), fx.resp);
  CHECK(fx.resp.reason == Reason::kMalformed);
  CHECK(Says(fx.resp.message, "twice"));
  fx.handler.Handle(Set({}), fx.resp);
  CHECK(fx.resp.reason == Reason::kMalformed);
  CHECK(Snapshot(fx.config) == before);
  CHECK(fx.spy.calls == 0);
}

TEST_CASE("persist failure: PERSIST_FAILED with the store's reason, config unchanged") {
  Fixture fx;
  fx.spy.fail = true;
  const auto before = Snapshot(fx.config);
  fx.handler.Handle(Set({Real(60, 0.03f)}), fx.resp);
  CHECK(fx.resp.reason == Reason::kPersistFailed);
  CHECK(Says(fx.resp.message, "disk full"));
  CHECK(fx.spy.calls == 1);
  CHECK(fx.spy.last.curvature.radius == 0.03f);  // the candidate was offered
  CHECK(Snapshot(fx.config) == before);
  CHECK(fx.handler.config_generation() == 0);
  CHECK(fx.resp.value_count == 0);
  ServiceHandler h;
  CHECK(h.Init(fx.config, fx.settings, nullptr, nullptr).code() == StatusCode::kInvalidArgument);
}

TEST_CASE("diagnostics: stage timings by name, signature and counters, truncation reported") {
  Fixture fx;
  Diagnostics d;
  for (std::size_t i = 0; i < kStageCount; ++i) d.stage_ns[i] = 1000 * (i + 1);
  std::vector<float> sig(32);
  for (std::size_t i = 0; i < sig.size(); ++i) sig[i] = 1.0f / 32.0f + static_cast<float>(i) * 1e-4f;
  const DiagnosticCounter counters[] = {{"frames", 1234}, {"a_name_longer_than_the_wire_allows", 7}};
  d.signature = sig;
  d.counters = counters;
  fx.handler.set_diagnostics(&d);
  fx.handler.set_state(can::ModuleState::kSupervising);
  ServiceRequest req;
  req.kind = RequestKind::kGetDiagnostics;
  fx.handler.Handle(req, fx.resp);
  CHECK(fx.resp.reason == Reason::kOk);
  REQUIRE(fx.resp.has_diagnostics);
  const DiagnosticsData& out = fx.resp.diagnostics;
  REQUIRE(out.stage_count == kStageCount);
  CHECK(std::string(out.stages[0].name) == "kinematics");
  for (std::size_t i = 0; i < kStageCount; ++i) {
    CHECK(std::string(out.stages[i].name) == StageName(static_cast<Stage>(i)));
    CHECK(out.stages[i].ns == 1000 * (i + 1));
  }
  REQUIRE(out.signature_count == 32);
  CHECK(out.signature[31] == sig[31]);
  REQUIRE(out.counter_count == 2);
  CHECK(std::string(out.counters[0].name) == "frames");
  CHECK(out.counters[0].value == 1234);
  CHECK(std::string(out.counters[1].name) == std::string("a_name_longer_than_the_wire_allows").substr(0, kMaxCounterName - 1));
  CHECK(fx.resp.message[0] == '\0');
  std::vector<float> huge(kMaxSignature + 5, 0.0f);
  d.signature = huge;
  fx.handler.Handle(req, fx.resp);
  CHECK(fx.resp.diagnostics.signature_count == kMaxSignature);
  CHECK(Says(fx.resp.message, "truncated"));
  // No provider: stage names with zeros, nothing else.
  fx.handler.set_diagnostics(nullptr);
  fx.handler.Handle(req, fx.resp);
  CHECK(fx.resp.diagnostics.stage_count == kStageCount);
  CHECK(fx.resp.diagnostics.signature_count == 0);
}

ServiceRequest Maintenance(bool enable) {
  ServiceRequest r;
  r.sequence = 11;
  r.kind = RequestKind::kSetMaintenance;
  r.maintenance = enable;
  return r;
}

TEST_CASE("set maintenance: entered only from IDLE (NOT_IDLE otherwise), left back to IDLE") {
  Fixture fx;
  for (can::ModuleState s : {can::ModuleState::kStarting, can::ModuleState::kSupervising, can::ModuleState::kFault}) {
    fx.handler.set_state(s);
    fx.handler.Handle(Maintenance(true), fx.resp);
    CHECK(fx.resp.reason == Reason::kNotIdle);
    CHECK(fx.resp.sequence == 11);
    CHECK(fx.resp.state == s);
    CHECK(Says(fx.resp.message, "IDLE"));
    CHECK_FALSE(fx.handler.maintenance());
    CHECK(fx.handler.state() == s);
  }
  fx.handler.set_state(can::ModuleState::kSupervising);
  fx.handler.Handle(Maintenance(true), fx.resp);
  CHECK(Says(fx.resp.message, "supervised"));
  CHECK(fx.handler.counters().maintenance_refused == 4);
  // A write while supervising stays refused.
  fx.handler.Handle(Set({Real(91, 5.5f)}), fx.resp);
  CHECK(fx.resp.reason == Reason::kNotInMaintenance);
  // From IDLE: accepted, the response and the handler say MAINTENANCE; writes now accepted.
  fx.handler.set_state(can::ModuleState::kIdle);
  fx.handler.Handle(Maintenance(true), fx.resp);
  CHECK(fx.resp.reason == Reason::kOk);
  CHECK(fx.resp.state == can::ModuleState::kMaintenance);
  CHECK(fx.handler.maintenance());
  CHECK(fx.handler.state() == can::ModuleState::kMaintenance);
  fx.handler.Handle(Maintenance(true), fx.resp);  // again: OK, no change
  CHECK(fx.resp.reason == Reason::kOk);
  CHECK(fx.handler.counters().maintenance_entered == 1);
  fx.handler.Handle(Set({Real(91, 5.5f)}), fx.resp);
  CHECK(fx.resp.reason == Reason::kOk);
  CHECK(fx.config.detector.sigma_k == 5.5f);
  // Leaving: IDLE, writes refused again; leaving twice is OK and changes nothing.
  fx.handler.Handle(Maintenance(false), fx.resp);
  CHECK(fx.resp.reason == Reason::kOk);
  CHECK(fx.resp.state == can::ModuleState::kIdle);
  CHECK_FALSE(fx.handler.maintenance());
  fx.handler.Handle(Set({Real(91, 6.5f)}), fx.resp);
  CHECK(fx.resp.reason == Reason::kNotInMaintenance);
  fx.handler.set_state(can::ModuleState::kSupervising);
  fx.handler.Handle(Maintenance(false), fx.resp);
  CHECK(fx.resp.reason == Reason::kOk);
  CHECK(fx.resp.state == can::ModuleState::kSupervising);
  CHECK(fx.config.detector.sigma_k == 5.5f);
}

Status RefuseBigVoxels(const PipelineConfig& c, void* ctx) {
  ++*static_cast<int*>(ctx);
  if (c.capacity.max_voxels > 60000) return ResourceExhausted("capacity.max_voxels: %zu beyond the arena", c.capacity.max_voxels);
  return Status::Ok();
}

TEST_CASE("the owner's check rejects a valid write as OUT_OF_RANGE before persisting; the write note") {
  Fixture fx;
  int checks = 0;
  fx.handler.set_check(&RefuseBigVoxels, &checks);
  const auto before = Snapshot(fx.config);
  fx.handler.Handle(Set({Real(60, 0.03f), Int(131, 70000)}), fx.resp);
  CHECK(fx.resp.reason == Reason::kOutOfRange);
  CHECK(fx.resp.field == 131);
  CHECK(Says(fx.resp.message, "beyond the arena"));
  CHECK(checks == 1);
  CHECK(fx.spy.calls == 0);
  CHECK(Snapshot(fx.config) == before);
  // Invalid values never reach the check.
  fx.handler.Handle(Set({Real(60, -1.0f)}), fx.resp);
  CHECK(fx.resp.reason == Reason::kOutOfRange);
  CHECK(checks == 1);
  fx.handler.set_write_note("applied, not persisted");
  fx.handler.Handle(Set({Int(131, 50000)}), fx.resp);
  CHECK(fx.resp.reason == Reason::kOk);
  CHECK(checks == 2);
  CHECK(Says(fx.resp.message, "not persisted"));
  CHECK(fx.config.capacity.max_voxels == 50000u);
}

TEST_CASE("serving requests is allocation-free") {
  Fixture fx;
  static ServiceResponse resp;
  ServiceRequest get;
  get.kind = RequestKind::kGetConfig;
  const ServiceRequest set = Set({Real(60, 0.03f), Int(70, 40)});
  Eigen::internal::set_is_malloc_allowed(false);
  gw::alloc::Scope scope;
  for (int i = 0; i < 5; ++i) {
    fx.handler.Handle(get, resp);
    fx.handler.Handle(set, resp);
  }
  const std::uint64_t allocations = scope.allocations();
  Eigen::internal::set_is_malloc_allowed(true);
  CHECK(allocations == 0);
  CHECK(resp.reason == Reason::kOk);
  CHECK(fx.handler.counters().writes_accepted == 5);
}

}  // namespace
}  // namespace gw::service
