#pragma once
/// \file
/// ServiceEndpoint: the service channel on the bus. Frames on the service_request id (tester ->
/// graspwatch, protocol/can_id_plan.h) go through an ISO-TP Receiver (protocol/isotp.h); each
/// complete message is decoded (service/service_codec.h), served by the ServiceHandler, encoded
/// and sent back by an ISO-TP Sender on the service_response id. Flow-control frames from the
/// tester (on the request id) drive the Sender.
///
/// One request is served at a time, synchronously inside OnFrame. A request that completes
/// while the previous response is still being sent is answered with Reason kBusy once that
/// response is out (one pending BUSY reply; further ones are counted in `busy_dropped`). An
/// undecodable request is answered with kMalformed and the decoder's message.
///
/// Errors: OnFrame returns the ISO-TP or decode error of the frame (also counted); the endpoint
/// stays usable after any error. Frames on other ids are ignored (Ok, counted in `foreign`).
/// Memory: two ISO-TP buffers (kMaxPayload each) and the request/response structs, carved from
/// the start-up arena by Init (~14 KB). Complexity: O(1) per frame except the frame completing a
/// request (O(request + response size)). Allocation-free after Init.

#include <cstdint>
#include <span>

#include "core/arena.h"
#include "core/status.h"
#include "protocol/can_frame.h"
#include "protocol/isotp.h"
#include "service/service_codec.h"
#include "service/service_handler.h"

namespace gw::service {

struct ServiceEndpointConfig {
  std::uint32_t request_id = 0x7A0;   ///< CanIdPlan::service_request
  std::uint32_t response_id = 0x7A8;  ///< CanIdPlan::service_response
  std::uint8_t block_size = 0;        ///< BS advertised to the tester
  std::uint8_t st_min = 0;            ///< STmin advertised to the tester
  std::int64_t n_cr_us = can::isotp::kDefaultTimeoutUs;
  std::int64_t n_bs_us = can::isotp::kDefaultTimeoutUs;
};

struct ServiceCounters {
  std::uint32_t requests = 0;      ///< complete ISO-TP messages received
  std::uint32_t responses = 0;     ///< responses handed to the ISO-TP sender
  std::uint32_t malformed = 0;     ///< undecodable requests (answered kMalformed)
  std::uint32_t busy = 0;          ///< requests answered kBusy
  std::uint32_t busy_dropped = 0;  ///< requests dropped: a BUSY reply was already pending
  std::uint32_t transport_errors = 0;  ///< frames the ISO-TP receiver or sender rejected
  std::uint32_t encode_errors = 0;     ///< responses that could not be encoded (a bug)
  std::uint32_t foreign = 0;           ///< frames on other ids (ignored)
};

class ServiceEndpoint {
 public:
  /// Carves the buffers from `arena` (sizing and real passes alike; in the sizing pass nothing
  /// else happens). `handler` must outlive the endpoint. Errors: kInvalidArgument for ids that
  /// are not 11-bit or equal, bad timeouts; kResourceExhausted from the arena.
  [[nodiscard]] Status Init(Arena& arena, ServiceHandler& handler, const ServiceEndpointConfig& config = {});

  /// Feeds one received frame at time `now_us`.
  [[nodiscard]] Status OnFrame(const can::CanFrame& f, std::int64_t now_us);
  /// Runs the ISO-TP timeouts (N_Cr, N_Bs).
  void Tick(std::int64_t now_us);
  /// The next frame to transmit, if one is due now (flow control first, then response frames
  /// as the tester's flow control and STmin allow).
  bool PopTx(can::CanFrame& out, std::int64_t now_us);

  [[nodiscard]] const ServiceCounters& counters() const { return counters_; }
  [[nodiscard]] const can::isotp::ReceiverCounters& receiver_counters() const { return rx_.counters(); }
  [[nodiscard]] const can::isotp::SenderCounters& sender_counters() const { return tx_.counters(); }
  /// True while a response is being sent or waits to be.
  [[nodiscard]] bool sending() const { return tx_.busy() || busy_pending_; }

 private:
  void Serve(std::span<const std::uint8_t> message, std::int64_t now_us);
  void Send(std::int64_t now_us);

  ServiceEndpointConfig config_;
  ServiceHandler* handler_ = nullptr;
  can::isotp::Receiver rx_;
  can::isotp::Sender tx_;
  std::span<std::uint8_t> rx_buffer_;
  std::span<std::uint8_t> tx_buffer_;
  std::span<ServiceRequest> request_;    // one element
  std::span<ServiceResponse> response_;  // one element
  ServiceCounters counters_;
  bool fc_pending_ = false;
  can::CanFrame fc_;
  bool busy_pending_ = false;
  std::uint32_t busy_sequence_ = 0;
};

}  // namespace gw::service
