#include "service/service_endpoint.h"

namespace gw::service {

Status ServiceEndpoint::Init(Arena& arena, ServiceHandler& handler, const ServiceEndpointConfig& config) {
  if (config.request_id > can::kMaxStandardId || config.response_id > can::kMaxStandardId) {
    return InvalidArgument("service endpoint: ids 0x%X / 0x%X must be 11-bit", config.request_id, config.response_id);
  }
  if (config.request_id == config.response_id) {
    return InvalidArgument("service endpoint: request and response share id 0x%03X", config.request_id);
  }
  GW_RETURN_IF_ERROR(arena.Allocate(can::isotp::kMaxPayload, rx_buffer_));
  GW_RETURN_IF_ERROR(arena.Allocate(kMaxResponseBytes, tx_buffer_));
  GW_RETURN_IF_ERROR(arena.Allocate(1, request_));
  GW_RETURN_IF_ERROR(arena.Allocate(1, response_));
  config_ = config;
  handler_ = &handler;
  if (arena.sizing()) return Status::Ok();
  can::isotp::ReceiverConfig rc;
  rc.tx_id = config.response_id;
  rc.block_size = config.block_size;
  rc.st_min = config.st_min;
  rc.n_cr_us = config.n_cr_us;
  GW_RETURN_IF_ERROR(rx_.Init(rx_buffer_, rc));
  can::isotp::SenderConfig sc;
  sc.tx_id = config.response_id;
  sc.n_bs_us = config.n_bs_us;
  GW_RETURN_IF_ERROR(tx_.Init(sc));
  counters_ = {};
  fc_pending_ = false;
  busy_pending_ = false;
  return Status::Ok();
}

Status ServiceEndpoint::OnFrame(const can::CanFrame& f, std::int64_t now_us) {
  if (f.extended || f.id != config_.request_id) {
    ++counters_.foreign;
    return Status::Ok();
  }
  if (f.len >= 1 && can::isotp::PciType(f) == static_cast<std::uint8_t>(can::isotp::FrameType::kFlowControl)) {
    const Status s = tx_.OnFlowControl(f, now_us);
    if (!s.ok()) ++counters_.transport_errors;
    return s;
  }
  can::isotp::Receiver::Output out;
  const Status s = rx_.OnFrame(f, now_us, out);
  if (out.send_flow_control) {
    // At most one FC is outstanding: the tester sends nothing until it has it.
    fc_ = out.flow_control;
    fc_pending_ = true;
  }
  if (!s.ok()) {
    ++counters_.transport_errors;
    return s;
  }
  if (out.message_ready) Serve(out.message, now_us);
  return Status::Ok();
}

void ServiceEndpoint::Serve(std::span<const std::uint8_t> message, std::int64_t now_us) {
  ++counters_.requests;
  ServiceRequest& req = request_[0];
  ServiceResponse& resp = response_[0];
  const Status decoded = DecodeRequest(message, req);
  if (tx_.busy() || busy_pending_) {
    if (busy_pending_) {
      ++counters_.busy_dropped;
      return;
    }
    ++counters_.busy;
    busy_pending_ = true;
    busy_sequence_ = decoded.ok() ? req.sequence : 0;
    return;
  }
  if (!decoded.ok()) {
    ++counters_.malformed;
    handler_->FillRejection(0, Reason::kMalformed, decoded.message(), resp);
  } else {
    handler_->Handle(req, resp);
  }
  Send(now_us);
}

void ServiceEndpoint::Send(std::int64_t now_us) {
  const Result<std::size_t> n = EncodeResponse(response_[0], tx_buffer_);
  if (!n.ok()) {
    ++counters_.encode_errors;
    return;
  }
  if (!tx_.Start(tx_buffer_.first(*n), now_us).ok()) {
    ++counters_.encode_errors;  // cannot happen: callers check busy() and n <= 4095
    return;
  }
  ++counters_.responses;
}

void ServiceEndpoint::Tick(std::int64_t now_us) {
  rx_.Tick(now_us);
  tx_.Tick(now_us);
}

bool ServiceEndpoint::PopTx(can::CanFrame& out, std::int64_t now_us) {
  if (fc_pending_) {
    out = fc_;
    fc_pending_ = false;
    return true;
  }
  if (!tx_.busy() && busy_pending_) {
    busy_pending_ = false;
    handler_->FillRejection(busy_sequence_, Reason::kBusy, "a previous response was still being sent; request dropped",
                            response_[0]);
    Send(now_us);
  }
  return tx_.NextFrame(now_us, out);
}

}  // namespace gw::service
