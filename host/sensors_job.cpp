#include "host/sensors_job.h"

#include <cstdio>
#include <string>

#include "openni2/openni2_source.h"
#include "usb/usb_sensors.h"

namespace gw::host {
int ListSensors() {
  int problems = 0;
  auto devices = oni2::ListOpenNi2Devices();
  if (!devices.ok()) {
    std::fprintf(stderr, "graspwatch sensors: %s\n", devices.status().message());
    ++problems;
  } else {
    std::printf("OpenNI2 devices: %zu\n", devices->size());
    for (const oni2::OpenNi2Listing& l : *devices) {
      std::printf("  %s  %s %s  usb %04x:%04x\n", l.device.uri.c_str(), l.device.vendor.c_str(), l.device.name.c_str(),
                  l.device.usb_vendor_id, l.device.usb_product_id);
      for (const std::string& m : l.modes) std::printf("    %s\n", m.c_str());
    }
  }
  auto usb = usb::UsbSensors::Open();
  if (!usb.ok()) {
    std::fprintf(stderr, "graspwatch sensors: %s\n", usb.status().message());
    return 1;
  }
  auto attached = (*usb)->List();
  if (!attached.ok()) {
    std::fprintf(stderr, "graspwatch sensors: %s\n", attached.status().message());
    return 1;
  }
  std::printf("USB sensors: %zu (hotplug %s)\n", attached->size(), (*usb)->HotplugSupported() ? "supported" : "not supported");
  if (attached->empty()) std::printf("  %s\n", usb::NoSensorError().message());
  for (const usb::AttachedSensor& s : *attached) {
    const Status access = (*usb)->CheckAccess(s);
    std::printf("  %s: %s\n", s.Describe().c_str(), access.ok() ? "ok" : access.message());
    problems += !access.ok();
  }
  return problems == 0 ? 0 : 1;
}

}  // namespace gw::host
