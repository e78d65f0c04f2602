// graspwatch sensors: the RGB-D sensors this machine can use: OpenNI2's devices (vendor, name,
// URI, USB VID:PID, video modes) and the supported sensors on the USB buses (libusb), with
// what is wrong when one cannot be opened.
#include <cstdio>
#include <string>

#include "cli/commands.h"
#include "openni2/openni2_source.h"
#include "usb/usb_sensors.h"

namespace gw::cli {
namespace {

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

}  // namespace

void AddSensorsCommand(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("sensors", "List the RGB-D sensors: OpenNI2 devices and supported USB sensors");
  cmd->callback([&exit_code] { exit_code = ListSensors(); });
}

}  // namespace gw::cli
