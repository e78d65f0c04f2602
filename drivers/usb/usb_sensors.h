#pragma once
/// \file
/// The supported sensors (supported_sensors.h) on the USB buses, through libusb-1.0: which are
/// attached and where (bus, port path, address), whether this process may open them, a USB
/// reset (the watchdog's reset action), hotplug arrival / removal where libusb supports it.
/// Host side (drivers/): allocates while listing; nothing here is on the frame path.
/// Errors are meant to be read by whoever installs the module:
///  - kUnavailable "no supported sensor attached (...)" listing the ids looked for;
///  - kFailedPrecondition "permission denied ... install board/udev/70-graspwatch-sensors.rules";
///  - kUnavailable "device busy: another process holds <sensor> ..." (claim refused);
///  - kUnavailable for any other libusb failure, naming the call and libusb's error name.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "core/status.h"
#include "usb/supported_sensors.h"

namespace gw::usb {

struct AttachedSensor {
  SupportedSensor model{};
  std::uint8_t bus = 0;
  std::uint8_t address = 0;
  std::string port_path;  ///< "1-2.3" (bus-port.port...), as the kernel names it
  /// "Kinect ... 045e:02ae on bus 1 port 1-2.3 (address 5)"
  [[nodiscard]] std::string Describe() const;
};

/// Which USB device an opened OpenNI2 device is: its VID:PID and, when OpenNI2's URI says
/// ("1d27/0601@1/5": vendor/product@bus/address, as the PS1080 driver names devices), its bus
/// and address; after a first match also its port path, which survives re-enumeration.
struct SensorLocation {
  std::uint16_t vendor_id = 0, product_id = 0;
  int bus = -1, address = -1;  ///< -1: unknown
  std::string port_path;       ///< "": unknown
};
/// The location of an OpenNI2 device with USB ids vid:pid and URI `uri` (bus/address parsed
/// when the URI ends in "@<bus>/<address>"). Pure, O(URI length).
[[nodiscard]] SensorLocation LocationFromUri(std::uint16_t vid, std::uint16_t pid, std::string_view uri);
/// The one sensor of `attached` at `where` (VID:PID, plus bus / address / port path where
/// known; the address only while the port path is unknown, since a reset changes it). Errors:
/// kUnavailable "no attached USB device vvvv:pppp ..." (none matches); kFailedPrecondition
/// "n USB devices vvvv:pppp attached ... cannot tell which" (several, nothing to tell them
/// apart). Pure, O(attached).
[[nodiscard]] Result<AttachedSensor> MatchSensor(const std::vector<AttachedSensor>& attached, const SensorLocation& where);

/// The libusb error `error` (LIBUSB_ERROR_*) of `what` on `sensor` as one of the errors above.
[[nodiscard]] Status UsbError(int error, const char* what, const AttachedSensor& sensor);
/// The "no supported sensor attached" error.
[[nodiscard]] Status NoSensorError();

class UsbSensors {
 public:
  /// libusb_init. kUnavailable if libusb cannot start (no usbfs, e.g. in a container).
  [[nodiscard]] static Result<std::unique_ptr<UsbSensors>> Open();
  ~UsbSensors();

  /// Every supported sensor attached now (empty: none; see NoSensorError).
  [[nodiscard]] Result<std::vector<AttachedSensor>> List();
  /// Opens the device and claims interface 0 (released at once): OK, or permission denied /
  /// device busy / gone as above.
  [[nodiscard]] Status CheckAccess(const AttachedSensor& sensor);
  /// libusb_reset_device on the sensor (it may re-enumerate: list again afterwards).
  [[nodiscard]] Status Reset(const AttachedSensor& sensor);

  /// libusb_has_capability(LIBUSB_CAP_HAS_HOTPLUG).
  [[nodiscard]] bool HotplugSupported() const;
  /// Calls `on_event(sensor, arrived)` for supported sensors arriving / leaving, from
  /// HandleEvents. kFailedPrecondition if hotplug is not supported.
  [[nodiscard]] Status WatchHotplug(std::function<void(const AttachedSensor&, bool arrived)> on_event);
  /// Runs libusb's event handling for up to timeout_ms (hotplug callbacks happen here).
  [[nodiscard]] Status HandleEvents(int timeout_ms);

  struct Impl;

 private:
  UsbSensors();
  std::unique_ptr<Impl> impl_;
};

}  // namespace gw::usb
