#pragma once
/// \file
/// The frame watchdog's actions on an opened OpenNI2 sensor, with the USB reset wired in.

#include <memory>

#include "openni2/openni2_frame_source.h"
#include "openni2/openni2_source.h"

namespace gw::host {

/// The watchdog's actions on `sensor` (which must outlive them). The reset: libusb's, on the
/// USB device that matches the opened one (VID:PID and bus/address from OpenNI2's URI, then the
/// port path, which a re-enumeration keeps), looked up again at every reset. A file, or a
/// device without USB ids (the graspwatch plugin's sessions), gets a counted no-op; libusb
/// unavailable gets a reset that fails with libusb's error. Warnings go to stderr unless
/// `quiet`. Allocates at start-up only.
std::unique_ptr<oni2::OpenNi2Recovery> MakeSensorRecovery(oni2::OpenNi2Source& sensor, bool quiet);

}  // namespace gw::host
