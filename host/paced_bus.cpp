#include "host/paced_bus.h"

namespace gw::host {

Status PacedBus::Receive(can::BusFrame& out, bool& got) {
  got = false;
  if (!have_) {
    GW_RETURN_IF_ERROR(inner_.Receive(next_, have_));
    if (!have_) return Status::Ok();
    next_.t_us = to_loop_(next_.t_us);
  }
  if (next_.t_us > clock_.NowUs()) return Status::Ok();
  out = next_;
  have_ = false;
  got = true;
  return Status::Ok();
}

std::int64_t PacedBus::NextDueUs() {
  if (!have_) {
    if (!inner_.Receive(next_, have_).ok() || !have_) return kNeverUs;
    next_.t_us = to_loop_(next_.t_us);
  }
  return next_.t_us;
}

}  // namespace gw::host
