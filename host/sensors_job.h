#pragma once
/// \file
/// graspwatch sensors: the RGB-D sensors this machine can use: OpenNI2's devices (vendor, name,
/// URI, USB VID:PID, video modes) and the supported sensors on the USB buses (libusb), with
/// what is wrong when one cannot be opened.

#include <string>

namespace gw::host {

/// Lists the sensors on stdout. Returns the exit status: 0, or 1 when OpenNI2 or libusb fails or
/// a sensor found cannot be opened (the reason on stdout / stderr).
int ListSensors();

}  // namespace gw::host
