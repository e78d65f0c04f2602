#pragma once
/// \file
/// ServiceClient: the tester's side of the service channel (what `graspwatch service` runs):
/// one request at a time to a module over a CanBus — the request as an ISO-TP message on the
/// request id, the module's flow control and its response on the response id (ids from the
/// CanIdPlan: 0x7A0 / 0x7A8 by default), protobuf through service/service_codec.
///
/// Call() blocks until the response with the request's sequence number has arrived, or the
/// timeout: it drives the ISO-TP sender and receiver itself and, when nothing is pending, calls
/// the caller's idle hook (the CLI polls the bus's fd; a test ticks the module in-process).
/// Responses with another sequence number (a stale answer to an earlier, timed-out request)
/// and frames of other ids are counted and skipped.
///
/// Errors (Call): the request's encoding errors (kInvalidArgument), kDeadlineExceeded when no
/// complete response came within the timeout (the message says how far it got: sending, waiting
/// for flow control, waiting for the response, receiving it), kUnavailable when the bus refuses
/// frames until the timeout, kDataLoss for an undecodable response or an ISO-TP transport
/// error (wrong sequence, overflow); kUnavailable also when ISO-TP aborts the request (the
/// module's flow control said overflow, too many waits). The bus's receive errors are returned
/// as they are.
/// Memory: two ISO-TP buffers of 4095 B inside the object; no allocation per call.

#include <cstdint>
#include <span>

#include "core/status.h"
#include "protocol/can_bus.h"
#include "protocol/isotp.h"
#include "service/service_codec.h"

namespace gw::host {

struct ServiceClientOptions {
  std::uint32_t request_id = 0x7A0;   ///< the module's CanIdPlan::service_request
  std::uint32_t response_id = 0x7A8;  ///< the module's CanIdPlan::service_response
  std::int64_t timeout_us = 1'000'000;  ///< per Call, from the first frame sent
};

struct ServiceClientCounters {
  std::uint32_t calls = 0;
  std::uint32_t stale_responses = 0;  ///< responses to another sequence number (skipped)
  std::uint32_t foreign_frames = 0;   ///< frames of other ids (skipped)
  std::uint32_t transport_errors = 0; ///< ISO-TP frames rejected by our receiver or sender
};

class ServiceClient {
 public:
  /// Microseconds on a monotonic clock.
  using ClockFn = std::int64_t (*)(void* ctx);
  /// Called when there is nothing to send or receive right now (may wait for the bus up to
  /// `max_wait_us`).
  using IdleFn = void (*)(void* ctx, std::int64_t max_wait_us);

  /// `bus` and `ctx` must outlive the client. Errors: kInvalidArgument (ids equal or beyond
  /// 11 bits, timeout not positive).
  [[nodiscard]] Status Init(can::CanBus& bus, const ServiceClientOptions& options, ClockFn clock,
                            IdleFn idle, void* ctx);

  /// Sends `request` with the next sequence number (the request's own is overwritten) and waits
  /// for its response. Errors: see the file comment.
  [[nodiscard]] Status Call(service::ServiceRequest& request, service::ServiceResponse& response);

  [[nodiscard]] const ServiceClientCounters& counters() const { return counters_; }

 private:
  Status Pump(std::int64_t now, bool& progressed);

  can::CanBus* bus_ = nullptr;
  ServiceClientOptions options_;
  ClockFn clock_ = nullptr;
  IdleFn idle_ = nullptr;
  void* ctx_ = nullptr;
  std::uint32_t sequence_ = 0;
  can::isotp::Sender sender_;
  can::isotp::Receiver receiver_;
  std::uint8_t tx_buffer_[service::kMaxRequestBytes] = {};
  std::uint8_t rx_buffer_[service::kMaxResponseBytes] = {};
  // Per call:
  bool have_message_ = false;
  std::span<const std::uint8_t> message_;
  Status transport_error_;
  ServiceClientCounters counters_;
};

}  // namespace gw::host
