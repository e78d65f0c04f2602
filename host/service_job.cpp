#include "host/service_job.h"

#include <poll.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "can/socketcan_bus.h"
#include "host/service_client.h"
#include "service/service_handler.h"
#include "protocol/status_frame.h"

namespace gw::host {
namespace {


const service::ConfigFieldInfo* FieldByPath(std::string_view path) {
  for (const service::ConfigFieldInfo& f : service::ConfigFields()) {
    if (path == f.path) return &f;
  }
  return nullptr;
}

const char* KindName(service::FieldKind k) {
  switch (k) {
    case service::FieldKind::kFloat: return "real";
    case service::FieldKind::kBool: return "flag";
    default: return "integer";
  }
}

// KEY=VALUE -> a FieldValue of the field's kind. False with a message for the user.
bool ParseAssignment(const std::string& text, service::FieldValue& out, std::string& error) {
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size()) {
    error = "expected KEY=VALUE, got '" + text + "'";
    return false;
  }
  const std::string key = text.substr(0, eq), value = text.substr(eq + 1);
  const service::ConfigFieldInfo* info = FieldByPath(key);
  if (info == nullptr) {
    error = "unknown field '" + key + "' (graspwatch service fields lists them)";
    return false;
  }
  out = {};
  out.field = info->id;
  char* end = nullptr;
  switch (info->kind) {
    case service::FieldKind::kFloat: {
      const float v = std::strtof(value.c_str(), &end);
      if (end == value.c_str() || *end != '\0' || !std::isfinite(v)) {
        error = key + ": '" + value + "' is not a finite number";
        return false;
      }
      out.kind = service::ValueKind::kReal;
      out.real = v;
      return true;
    }
    case service::FieldKind::kBool:
      out.kind = service::ValueKind::kFlag;
      if (value == "true" || value == "on" || value == "1") {
        out.flag = true;
      } else if (value == "false" || value == "off" || value == "0") {
        out.flag = false;
      } else {
        error = key + ": '" + value + "' is not true/false";
        return false;
      }
      return true;
    default: {
      errno = 0;
      const long long v = std::strtoll(value.c_str(), &end, 0);
      if (end == value.c_str() || *end != '\0' || errno == ERANGE) {
        error = key + ": '" + value + "' is not an integer";
        return false;
      }
      out.kind = service::ValueKind::kInteger;
      out.integer = v;
      return true;
    }
  }
}

void PrintValue(const service::FieldValue& v) {
  const service::ConfigFieldInfo* info = service::FindConfigField(v.field);
  const char* name = info != nullptr ? info->path : "?";
  switch (v.kind) {
    case service::ValueKind::kReal: std::printf("%s = %.9g\n", name, static_cast<double>(v.real)); break;
    case service::ValueKind::kInteger: std::printf("%s = %lld\n", name, static_cast<long long>(v.integer)); break;
    case service::ValueKind::kFlag: std::printf("%s = %s\n", name, v.flag ? "true" : "false"); break;
    case service::ValueKind::kNone: std::printf("%s = (none)\n", name); break;
  }
}

void PrintResponse(const service::ServiceResponse& r, bool diagnostics) {
  std::printf("reply: %s, module %s", service::ReasonName(r.reason), can::ModuleStateName(r.state));
  if (r.field != 0) {
    const service::ConfigFieldInfo* info = service::FindConfigField(r.field);
    std::printf(", field %s", info != nullptr ? info->path : "?");
  }
  if (r.message[0] != '\0') std::printf(": %s", r.message);
  std::printf("\n");
  for (std::size_t i = 0; i < r.value_count; ++i) PrintValue(r.values[i]);
  if (diagnostics && r.has_diagnostics) {
    const service::DiagnosticsData& d = r.diagnostics;
    for (std::size_t i = 0; i < d.stage_count; ++i) {
      std::printf("stage %-12s %9.3f ms\n", d.stages[i].name, static_cast<double>(d.stages[i].ns) * 1e-6);
    }
    std::printf("signature (%zu bins):", d.signature_count);
    for (std::size_t i = 0; i < d.signature_count; ++i) std::printf(" %.4g", static_cast<double>(d.signature[i]));
    std::printf("\n");
    for (std::size_t i = 0; i < d.counter_count; ++i) {
      std::printf("counter %-22s %llu\n", d.counters[i].name, static_cast<unsigned long long>(d.counters[i].value));
    }
  }
}

struct LiveContext {
  can::SocketCanBus* bus;
};

std::int64_t SteadyMicros(void*) {
  return std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

void WaitForBus(void* ctx, std::int64_t max_wait_us) {
  auto* live = static_cast<LiveContext*>(ctx);
  pollfd p{live->bus->PollFd(), POLLIN, 0};
  // Short waits: ISO-TP may have a consecutive frame due after STmin without any input.
  const int ms = static_cast<int>(std::clamp<std::int64_t>(max_wait_us / 1000, 0, 5));
  (void)::poll(&p, 1, ms);
}

}  // namespace

int ServiceJob(const ServiceJobOptions& o) {
  if (o.action == "fields") {
    for (const service::ConfigFieldInfo& f : service::ConfigFields()) {
      std::printf("%-34s %-8s (field %u)\n", f.path, KindName(f.kind), f.id);
    }
    return 0;
  }
  static service::ServiceRequest request;  // ~0.5 KB and ~5 KB: not on the stack
  static service::ServiceResponse response;
  request = {};
  if (o.action == "get-config") {
    request.kind = service::RequestKind::kGetConfig;
  } else if (o.action == "diagnostics") {
    request.kind = service::RequestKind::kGetDiagnostics;
  } else if (o.action == "maintenance") {
    if (o.args.size() != 1 || (o.args[0] != "on" && o.args[0] != "off")) {
      std::fprintf(stderr, "graspwatch service maintenance: expected on or off\n");
      return 2;
    }
    request.kind = service::RequestKind::kSetMaintenance;
    request.maintenance = o.args[0] == "on";
  } else if (o.action == "set") {
    if (o.args.empty() || o.args.size() > service::kMaxSetValues) {
      std::fprintf(stderr, "graspwatch service set: 1..%zu KEY=VALUE pairs, got %zu\n", service::kMaxSetValues,
                   o.args.size());
      return 2;
    }
    request.kind = service::RequestKind::kSetConfig;
    for (const std::string& a : o.args) {
      std::string error;
      if (!ParseAssignment(a, request.values[request.value_count], error)) {
        std::fprintf(stderr, "graspwatch service set: %s\n", error.c_str());
        return 2;
      }
      ++request.value_count;
    }
  } else {
    std::fprintf(stderr, "graspwatch service: unknown action '%s' (get-config, set, diagnostics, maintenance, fields)\n",
                 o.action.c_str());
    return 2;
  }
  if (o.iface.empty()) {
    std::fprintf(stderr, "graspwatch service %s: --can IFACE is required\n", o.action.c_str());
    return 2;
  }
  can::SocketCanBus bus;
  can::SocketCanOptions so;
  so.interface = o.iface;
  so.error_frames = false;
  so.filter_id = static_cast<int>(o.response_id);
  if (Status s = bus.Open(so); !s.ok()) {
    std::fprintf(stderr, "graspwatch service: %s\n", s.message());
    return 2;
  }
  LiveContext live{&bus};
  ServiceClient client;
  ServiceClientOptions co;
  co.request_id = o.request_id;
  co.response_id = o.response_id;
  co.timeout_us = static_cast<std::int64_t>(o.timeout_ms) * 1000;
  if (Status s = client.Init(bus, co, &SteadyMicros, &WaitForBus, &live); !s.ok()) {
    std::fprintf(stderr, "graspwatch service: %s\n", s.message());
    return 2;
  }
  if (Status s = client.Call(request, response); !s.ok()) {
    std::fprintf(stderr, "graspwatch service %s on %s: %s\n", o.action.c_str(), o.iface.c_str(), s.message());
    return 2;
  }
  PrintResponse(response, request.kind == service::RequestKind::kGetDiagnostics);
  return response.reason == service::Reason::kOk ? 0 : 1;
}

}  // namespace gw::host
