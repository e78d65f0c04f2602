#include "protocol/e2e.h"

#include <span>

#include "protocol/crc8.h"

namespace gw::can {

std::uint8_t E2eCrc(std::uint16_t data_id, const CanFrame& frame) {
  const std::uint8_t id_bytes[2] = {static_cast<std::uint8_t>(data_id & 0xFFu),
                                    static_cast<std::uint8_t>(data_id >> 8)};
  std::uint8_t c = Crc8Begin(kCrc8E2eP01);
  c = Crc8Update(c, id_bytes, kCrc8E2eP01);
  c = Crc8Update(c, std::span<const std::uint8_t>(frame.data + 1, 7), kCrc8E2eP01);
  return Crc8Finish(c, kCrc8E2eP01);
}

void E2eProtect(std::uint16_t data_id, std::uint8_t counter, CanFrame& frame) {
  frame.data[1] = static_cast<std::uint8_t>((frame.data[1] & 0xF0u) | (counter % kE2eCounterModulo));
  frame.data[0] = E2eCrc(data_id, frame);
}

Status E2eReceiver::Check(std::uint16_t data_id, const CanFrame& frame, E2eInfo& info) {
  const std::uint8_t expected = E2eCrc(data_id, frame);
  if (frame.data[0] != expected) {
    ++counters_.crc_errors;
    return DataLoss("E2E data id 0x%04X: CRC 0x%02X, expected 0x%02X", unsigned{data_id},
                    unsigned{frame.data[0]}, unsigned{expected});
  }
  const std::uint8_t counter = static_cast<std::uint8_t>(frame.data[1] & 0x0Fu);
  if (counter > kE2eCounterMax) {
    ++counters_.invalid_counter;
    return InvalidArgument("E2E data id 0x%04X: counter %u, Profile 1 counts 0..14", unsigned{data_id},
                           unsigned{counter});
  }
  std::uint8_t lost = 0;
  if (synced_) {
    const unsigned delta = (counter + kE2eCounterModulo - last_) % kE2eCounterModulo;
    if (delta == 0) {
      ++counters_.repeated;
      return DataLoss("E2E data id 0x%04X: counter %u repeated", unsigned{data_id}, unsigned{counter});
    }
    lost = static_cast<std::uint8_t>(delta - 1);
  }
  if (lost > 0) {
    ++counters_.counter_jumps;
    counters_.lost_frames += lost;
  }
  ++counters_.accepted;
  last_ = counter;
  synced_ = true;
  info.counter = counter;
  info.lost_before = lost;
  return Status::Ok();
}

}  // namespace gw::can
