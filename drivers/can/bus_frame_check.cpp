#include "can/bus_frame_check.h"

namespace gw::can {

Status CheckBusFrame(const BusFrame& f, bool fd_allowed) {
  if (f.error) {
    if (f.fd || f.rtr) return InvalidArgument("error frame must be a classic data frame");
    if (f.id > kMaxExtendedId) return InvalidArgument("error class 0x%X > 0x1FFFFFFF", static_cast<unsigned>(f.id));
  } else if (f.extended ? f.id > kMaxExtendedId : f.id > kMaxStandardId) {
    return InvalidArgument("%s id 0x%X > 0x%X", f.extended ? "extended" : "standard", static_cast<unsigned>(f.id),
                           static_cast<unsigned>(f.extended ? kMaxExtendedId : kMaxStandardId));
  }
  if (f.fd) {
    if (!fd_allowed) return InvalidArgument("CAN FD frame on a classic CAN bus");
    if (f.rtr) return InvalidArgument("CAN FD has no remote frames");
    if (!IsFdLength(f.len)) return InvalidArgument("CAN FD: %u bytes is not a valid FD length", f.len);
  } else {
    if (f.brs || f.esi) return InvalidArgument("BRS/ESI set on a classic frame");
    if (f.len > kMaxClassicLen) return InvalidArgument("classic frame: %u bytes > 8", f.len);
  }
  return Status::Ok();
}

}  // namespace gw::can
