#include "host/service_client.h"

namespace gw::host {

namespace isotp = can::isotp;

Status ServiceClient::Init(can::CanBus& bus, const ServiceClientOptions& options, ClockFn clock, IdleFn idle,
                           void* ctx) {
  if (options.request_id > 0x7FF || options.response_id > 0x7FF || options.request_id == options.response_id) {
    return InvalidArgument("service ids must be distinct 11-bit ids, got request 0x%X response 0x%X",
                           options.request_id, options.response_id);
  }
  if (options.timeout_us <= 0) return InvalidArgument("service timeout must be positive");
  if (clock == nullptr || idle == nullptr) return InvalidArgument("service client needs a clock and an idle hook");
  isotp::SenderConfig sc;
  sc.tx_id = options.request_id;
  sc.n_bs_us = options.timeout_us;
  GW_RETURN_IF_ERROR(sender_.Init(sc));
  isotp::ReceiverConfig rc;
  rc.tx_id = options.request_id;  // our flow control for the response goes out on the request id
  rc.n_cr_us = options.timeout_us;
  GW_RETURN_IF_ERROR(receiver_.Init(rx_buffer_, rc));
  bus_ = &bus;
  options_ = options;
  clock_ = clock;
  idle_ = idle;
  ctx_ = ctx;
  return Status::Ok();
}

// One round: hand the sender's due frames to the bus, then take what the bus has. Sets
// `progressed` when a frame moved either way.
Status ServiceClient::Pump(std::int64_t now, bool& progressed) {
  can::CanFrame f;
  while (sender_.busy()) {
    // A frame refused by a full transmit queue is lost to ISO-TP: the peer's N_Cr (or ours)
    // times the message out. Stop on the first refusal and report it if nothing else arrives.
    if (!sender_.NextFrame(now, f)) break;
    const Status s = bus_->Send(can::BusFrame::FromClassic(f));
    if (!s.ok()) {
      sender_.Abort();
      transport_error_ = Unavailable("%s refused a request frame: %s", bus_->name(), s.message());
      return Status::Ok();
    }
    progressed = true;
  }
  for (;;) {
    can::BusFrame b;
    bool got = false;
    GW_RETURN_IF_ERROR(bus_->Receive(b, got));
    if (!got) return Status::Ok();
    progressed = true;
    if (!b.IsClassicData() || b.extended || b.id != options_.response_id || b.len == 0) {
      ++counters_.foreign_frames;
      continue;
    }
    const can::CanFrame c = b.ToClassic();
    const auto type = static_cast<isotp::FrameType>(c.data[0] >> 4);
    if (type == isotp::FrameType::kFlowControl) {
      const Status s = sender_.OnFlowControl(c, now);
      if (!s.ok()) {
        ++counters_.transport_errors;
        if (!sender_.busy()) transport_error_ = Unavailable("request aborted by ISO-TP: %s", s.message());
      }
      continue;
    }
    isotp::Receiver::Output out;
    const Status s = receiver_.OnFrame(c, now, out);
    if (out.send_flow_control) {
      const Status fs = bus_->Send(can::BusFrame::FromClassic(out.flow_control));
      if (!fs.ok()) transport_error_ = Unavailable("%s refused our flow control: %s", bus_->name(), fs.message());
    }
    if (!s.ok()) {
      ++counters_.transport_errors;
      if (s.code() == StatusCode::kDataLoss || s.code() == StatusCode::kResourceExhausted) {
        transport_error_ = DataLoss("response broken in transit: %s", s.message());
      }
      continue;
    }
    if (out.message_ready) {
      // Points into rx_buffer_, which nothing writes until the receiver's next OnFrame.
      message_ = out.message;
      have_message_ = true;
      return Status::Ok();
    }
  }
}

Status ServiceClient::Call(service::ServiceRequest& request, service::ServiceResponse& response) {
  if (bus_ == nullptr) return FailedPrecondition("service client not initialised");
  ++counters_.calls;
  request.sequence = ++sequence_;
  Result<std::size_t> n = service::EncodeRequest(request, tx_buffer_);
  if (!n.ok()) return n.status();
  sender_.Abort();
  const std::int64_t start = clock_(ctx_);
  GW_RETURN_IF_ERROR(sender_.Start(std::span<const std::uint8_t>(tx_buffer_, *n), start));
  transport_error_ = Status::Ok();
  for (;;) {
    const std::int64_t now = clock_(ctx_);
    have_message_ = false;
    bool progressed = false;
    GW_RETURN_IF_ERROR(Pump(now, progressed));
    if (have_message_) {
      GW_RETURN_IF_ERROR(service::DecodeResponse(message_, response));
      if (response.sequence == request.sequence) return Status::Ok();
      ++counters_.stale_responses;
      continue;
    }
    if (!transport_error_.ok()) return transport_error_;
    if (now - start >= options_.timeout_us) {
      const char* stage = sender_.waiting_for_flow_control() ? "waiting for the module's flow control"
                          : sender_.busy()                   ? "sending the request"
                          : receiver_.receiving()            ? "receiving the response"
                                                             : "waiting for a response";
      return DeadlineExceeded("no response on 0x%X within %lld ms (%s)", options_.response_id,
                              static_cast<long long>(options_.timeout_us / 1000), stage);
    }
    sender_.Tick(now);
    receiver_.Tick(now);
    if (!progressed) idle_(ctx_, options_.timeout_us - (now - start));
  }
}

}  // namespace gw::host
