#include "protocol/isotp.h"

#include <algorithm>
#include <cstring>

namespace gw::can::isotp {
namespace {

CanFrame Padded(std::uint32_t id) {
  CanFrame f;
  f.id = id;
  f.len = kFrameLen;
  std::memset(f.data, kPadding, sizeof(f.data));
  return f;
}

}  // namespace

CanFrame MakeFlowControl(std::uint32_t id, FlowStatus status, std::uint8_t block_size, std::uint8_t st_min) {
  CanFrame f = Padded(id);
  f.data[0] = static_cast<std::uint8_t>(0x30u | static_cast<std::uint8_t>(status));
  f.data[1] = block_size;
  f.data[2] = st_min;
  return f;
}

// ---------------------------------------------------------------------------------------------
// Receiver

Status Receiver::Init(std::span<std::uint8_t> buffer, const ReceiverConfig& config) {
  if (buffer.empty()) return InvalidArgument("ISO-TP receiver: empty buffer");
  if (config.n_cr_us <= 0) return InvalidArgument("ISO-TP receiver: N_Cr must be > 0, got %lld", static_cast<long long>(config.n_cr_us));
  if (config.tx_id > kMaxStandardId) return InvalidArgument("ISO-TP receiver: flow-control id 0x%X is not 11-bit", config.tx_id);
  buffer_ = buffer.first(std::min(buffer.size(), kMaxPayload));
  config_ = config;
  counters_ = {};
  receiving_ = false;
  return Status::Ok();
}

void Receiver::Tick(std::int64_t now_us) {
  if (receiving_ && now_us >= deadline_us_) {
    ++counters_.timeouts;
    Abort();
  }
}

Status Receiver::OnFrame(const CanFrame& f, std::int64_t now_us, Output& out) {
  out = Output{};
  // A CF after N_Cr belongs to a message we have given up on; say so instead of "unexpected".
  const bool timed_out = receiving_ && now_us >= deadline_us_;
  Tick(now_us);
  if (f.len == 0 || f.len > kFrameLen) {
    ++counters_.malformed;
    return InvalidArgument("ISO-TP: frame length %u not in 1..8", unsigned{f.len});
  }
  const std::uint8_t type = PciType(f);
  switch (type) {
    case static_cast<std::uint8_t>(FrameType::kSingle): {
      const std::size_t dl = f.data[0] & 0x0Fu;
      if (dl == 0 || dl > kSingleFrameMax || dl + 1 > f.len) {
        ++counters_.malformed;
        return InvalidArgument("ISO-TP: single frame length %zu invalid for a %u-byte frame", dl, unsigned{f.len});
      }
      if (dl > buffer_.size()) {
        ++counters_.overflow;
        return ResourceExhausted("ISO-TP: single frame of %zu bytes, buffer holds %zu", dl, buffer_.size());
      }
      if (receiving_) {
        ++counters_.interrupted;
        Abort();
      }
      std::memcpy(buffer_.data(), f.data + 1, dl);
      ++counters_.messages;
      out.message_ready = true;
      out.message = std::span<const std::uint8_t>(buffer_.data(), dl);
      return Status::Ok();
    }
    case static_cast<std::uint8_t>(FrameType::kFirst): {
      if (f.len < kFrameLen) {
        ++counters_.malformed;
        return InvalidArgument("ISO-TP: first frame of %u bytes (must be 8)", unsigned{f.len});
      }
      std::size_t dl = (std::size_t{f.data[0] & 0x0Fu} << 8) | f.data[1];
      bool escape = false;
      if (dl == 0) {  // ISO 15765-2:2016 escape: 32-bit length in bytes 2..5, data from byte 6
        escape = true;
        dl = (std::size_t{f.data[2]} << 24) | (std::size_t{f.data[3]} << 16) | (std::size_t{f.data[4]} << 8) | f.data[5];
      }
      // FF_DLmin is 8 with either length format (ISO 15765-2:2016, 9.6.3): a shorter message
      // is a single frame's.
      if (dl <= kSingleFrameMax) {
        ++counters_.malformed;
        return InvalidArgument("ISO-TP: %sfirst frame length %zu fits a single frame", escape ? "escape " : "", dl);
      }
      if (receiving_) {
        ++counters_.interrupted;
        Abort();
      }
      if (dl > buffer_.size()) {
        ++counters_.overflow;
        out.send_flow_control = true;
        out.flow_control = MakeFlowControl(config_.tx_id, FlowStatus::kOverflow, 0, 0);
        return ResourceExhausted("ISO-TP: message of %zu bytes exceeds the %zu-byte limit", dl, buffer_.size());
      }
      // The data follow the PCI: 2 bytes of it in a classic first frame, 6 with the escape.
      const std::size_t pci = escape ? 6 : 2;
      std::memcpy(buffer_.data(), f.data + pci, kFrameLen - pci);
      receiving_ = true;
      expected_ = dl;
      received_ = kFrameLen - pci;
      next_sn_ = 1;
      block_count_ = 0;
      deadline_us_ = now_us + config_.n_cr_us;
      out.send_flow_control = true;
      out.flow_control = MakeFlowControl(config_.tx_id, FlowStatus::kContinue, config_.block_size, config_.st_min);
      return Status::Ok();
    }
    case static_cast<std::uint8_t>(FrameType::kConsecutive): {
      if (!receiving_) {
        if (timed_out) return DeadlineExceeded("ISO-TP: consecutive frame after the N_Cr timeout; message dropped");
        ++counters_.unexpected;
        return FailedPrecondition("ISO-TP: consecutive frame without a first frame");
      }
      const std::uint8_t sn = f.data[0] & 0x0Fu;
      const std::size_t n = std::min(expected_ - received_, std::size_t{7});
      if (std::size_t{f.len} < n + 1) {
        ++counters_.malformed;
        return InvalidArgument("ISO-TP: consecutive frame of %u bytes, %zu data bytes due", unsigned{f.len}, n);
      }
      if (sn != next_sn_) {
        ++counters_.wrong_sequence;
        Abort();
        return DataLoss("ISO-TP: sequence number %u, expected %u; message dropped", unsigned{sn}, unsigned{next_sn_});
      }
      std::memcpy(buffer_.data() + received_, f.data + 1, n);
      received_ += n;
      next_sn_ = static_cast<std::uint8_t>((next_sn_ + 1u) & 0x0Fu);
      deadline_us_ = now_us + config_.n_cr_us;
      if (received_ == expected_) {
        receiving_ = false;
        ++counters_.messages;
        out.message_ready = true;
        out.message = std::span<const std::uint8_t>(buffer_.data(), expected_);
        return Status::Ok();
      }
      if (config_.block_size != 0 && ++block_count_ == config_.block_size) {
        block_count_ = 0;
        out.send_flow_control = true;
        out.flow_control = MakeFlowControl(config_.tx_id, FlowStatus::kContinue, config_.block_size, config_.st_min);
      }
      return Status::Ok();
    }
    case static_cast<std::uint8_t>(FrameType::kFlowControl):
      ++counters_.unexpected;
      return InvalidArgument("ISO-TP: flow-control frame given to the receiver");
    default:
      ++counters_.unexpected;
      return InvalidArgument("ISO-TP: unknown frame type %u", unsigned{type});
  }
}

// ---------------------------------------------------------------------------------------------
// Sender

Status Sender::Init(const SenderConfig& config) {
  if (config.n_bs_us <= 0) return InvalidArgument("ISO-TP sender: N_Bs must be > 0, got %lld", static_cast<long long>(config.n_bs_us));
  if (config.tx_id > kMaxStandardId) return InvalidArgument("ISO-TP sender: id 0x%X is not 11-bit", config.tx_id);
  config_ = config;
  counters_ = {};
  state_ = State::kIdle;
  return Status::Ok();
}

Status Sender::Start(std::span<const std::uint8_t> payload, std::int64_t now_us) {
  if (busy()) return FailedPrecondition("ISO-TP sender: busy with a %zu-byte message", payload_.size());
  if (payload.empty()) return InvalidArgument("ISO-TP sender: empty payload");
  if (payload.size() > kMaxPayload) return InvalidArgument("ISO-TP sender: %zu bytes exceed %zu", payload.size(), kMaxPayload);
  payload_ = payload;
  sent_ = 0;
  waits_ = 0;
  next_cf_us_ = now_us;
  state_ = payload.size() <= kSingleFrameMax ? State::kSingle : State::kFirst;
  return Status::Ok();
}

void Sender::Abort() {
  if (busy()) ++counters_.aborted;
  state_ = State::kIdle;
}

void Sender::Tick(std::int64_t now_us) {
  if (state_ == State::kWaitFc && now_us >= deadline_us_) {
    ++counters_.timeouts;
    state_ = State::kIdle;
  }
}

Status Sender::OnFlowControl(const CanFrame& f, std::int64_t now_us) {
  if (f.len < 3 || f.len > kFrameLen) {
    ++counters_.malformed;
    return InvalidArgument("ISO-TP sender: flow-control frame of %u bytes (needs 3..8)", unsigned{f.len});
  }
  if (PciType(f) != static_cast<std::uint8_t>(FrameType::kFlowControl)) {
    ++counters_.malformed;
    return InvalidArgument("ISO-TP sender: frame type %u is not flow control", unsigned{PciType(f)});
  }
  if (state_ == State::kWaitFc && now_us >= deadline_us_) {
    ++counters_.timeouts;
    state_ = State::kIdle;
    return DeadlineExceeded("ISO-TP sender: flow control after the N_Bs timeout; message dropped");
  }
  if (state_ != State::kWaitFc) {
    ++counters_.unexpected;
    return FailedPrecondition("ISO-TP sender: flow-control frame while not waiting for one");
  }
  const std::uint8_t fs = f.data[0] & 0x0Fu;
  switch (fs) {
    case static_cast<std::uint8_t>(FlowStatus::kContinue):
      block_size_ = f.data[1];
      block_left_ = block_size_;
      st_min_us_ = StMinToUs(f.data[2]);
      waits_ = 0;
      next_cf_us_ = now_us;  // STmin separates consecutive frames; the first may go at once
      state_ = State::kConsecutive;
      return Status::Ok();
    case static_cast<std::uint8_t>(FlowStatus::kWait):
      ++counters_.wait_frames;
      if (++waits_ > config_.max_wait_frames) {
        ++counters_.aborted;
        state_ = State::kIdle;
        return Unavailable("ISO-TP sender: more than %u wait frames in a row; message dropped", unsigned{config_.max_wait_frames});
      }
      deadline_us_ = now_us + config_.n_bs_us;
      return Status::Ok();
    case static_cast<std::uint8_t>(FlowStatus::kOverflow):
      ++counters_.overflow;
      state_ = State::kIdle;
      return ResourceExhausted("ISO-TP sender: the receiver cannot take %zu bytes (overflow)", payload_.size());
    default:
      ++counters_.aborted;
      state_ = State::kIdle;
      return InvalidArgument("ISO-TP sender: invalid flow status %u; message dropped", unsigned{fs});
  }
}

bool Sender::NextFrame(std::int64_t now_us, CanFrame& out) {
  switch (state_) {
    case State::kIdle:
    case State::kWaitFc:
      return false;
    case State::kSingle: {
      out = Padded(config_.tx_id);
      out.data[0] = static_cast<std::uint8_t>(payload_.size());
      std::memcpy(out.data + 1, payload_.data(), payload_.size());
      state_ = State::kIdle;
      ++counters_.messages;
      return true;
    }
    case State::kFirst: {
      out = Padded(config_.tx_id);
      out.data[0] = static_cast<std::uint8_t>(0x10u | (payload_.size() >> 8));
      out.data[1] = static_cast<std::uint8_t>(payload_.size() & 0xFFu);
      std::memcpy(out.data + 2, payload_.data(), 6);
      sent_ = 6;
      sn_ = 1;
      state_ = State::kWaitFc;
      deadline_us_ = now_us + config_.n_bs_us;
      return true;
    }
    case State::kConsecutive: {
      if (now_us < next_cf_us_) return false;
      const std::size_t n = std::min(payload_.size() - sent_, std::size_t{7});
      out = Padded(config_.tx_id);
      out.data[0] = static_cast<std::uint8_t>(0x20u | sn_);
      std::memcpy(out.data + 1, payload_.data() + sent_, n);
      sent_ += n;
      sn_ = static_cast<std::uint8_t>((sn_ + 1u) & 0x0Fu);
      next_cf_us_ = now_us + st_min_us_;
      if (sent_ == payload_.size()) {
        state_ = State::kIdle;
        ++counters_.messages;
      } else if (block_size_ != 0 && --block_left_ == 0) {
        state_ = State::kWaitFc;
        deadline_us_ = now_us + config_.n_bs_us;
      }
      return true;
    }
  }
  return false;
}

}  // namespace gw::can::isotp
