#include "host/sensor_recovery.h"

#include <cstdio>
#include <string>
#include <vector>

#include "usb/usb_sensors.h"

namespace gw::host {

std::unique_ptr<oni2::OpenNi2Recovery> MakeSensorRecovery(oni2::OpenNi2Source& sensor, bool quiet) {
  const oni2::OpenNi2DeviceInfo& info = sensor.info();
  if (info.is_file || (info.usb_vendor_id == 0 && info.usb_product_id == 0)) {
    const std::string what = info.is_file ? "a file" : "vendor '" + info.vendor + "'";
    return std::make_unique<oni2::OpenNi2Recovery>(sensor, nullptr, "no-op (no USB device: " + what + ")");
  }
  usb::SensorLocation where = usb::LocationFromUri(info.usb_vendor_id, info.usb_product_id, info.uri);
  char ids[16];
  std::snprintf(ids, sizeof ids, "%04x:%04x", info.usb_vendor_id, info.usb_product_id);
  std::string name = std::string("libusb reset of ") + ids;
  Result<std::unique_ptr<usb::UsbSensors>> opened = usb::UsbSensors::Open();
  if (!opened.ok()) {
    if (!quiet) std::fprintf(stderr, "graspwatch run: warning: USB reset unavailable: %s\n", opened.status().message());
    const Status why = opened.status();
    return std::make_unique<oni2::OpenNi2Recovery>(sensor, [why] { return why; }, name + " (unavailable)");
  }
  std::shared_ptr<usb::UsbSensors> bus(std::move(*opened));
  Result<std::vector<usb::AttachedSensor>> attached = bus->List();
  Result<usb::AttachedSensor> found = attached.ok() ? usb::MatchSensor(*attached, where) : Result<usb::AttachedSensor>(attached.status());
  if (found.ok()) {
    where.bus = found->bus;
    where.port_path = found->port_path;
    name = "libusb reset of " + found->Describe();
  } else if (!quiet) {
    std::fprintf(stderr, "graspwatch run: warning: the sensor's USB device: %s\n", found.status().message());
  }
  auto reset = [bus, where]() -> Status {
    Result<std::vector<usb::AttachedSensor>> now = bus->List();
    if (!now.ok()) return now.status();
    Result<usb::AttachedSensor> s = usb::MatchSensor(*now, where);
    if (!s.ok()) return s.status();
    return bus->Reset(*s);
  };
  return std::make_unique<oni2::OpenNi2Recovery>(sensor, reset, name);
}

}  // namespace gw::host
