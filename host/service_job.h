#pragma once
/// \file
/// graspwatch service: a tester for the service channel of a running module (graspwatch run) —
/// read and write its configuration, enter / leave maintenance, read its diagnostics — over
/// SocketCAN, through ServiceClient (ISO-TP + nanopb).
///
/// Exit status: 0 the module answered OK; 1 it answered with a reason (NOT_IN_MAINTENANCE,
/// OUT_OF_RANGE, ...), printed; 2 usage, bus or transport error (no answer, timeout); what
/// CLI11 itself rejects (an id out of range) exits with CLI11's status, as every subcommand.

#include <cstdint>
#include <string>
#include <vector>

namespace gw::host {

struct ServiceJobOptions {
  std::string iface;
  std::uint32_t request_id = 0x7A0;
  std::uint32_t response_id = 0x7A8;
  int timeout_ms = 1000;
  std::string action;             // get-config | set | diagnostics | maintenance | fields
  std::vector<std::string> args;  // set: KEY=VALUE...; maintenance: on|off
};

/// Runs the command; its output on stdout, errors on stderr ("graspwatch service: ..."). Returns the
/// process exit status (0 success).
int ServiceJob(const ServiceJobOptions& o);

}  // namespace gw::host
