// The sensor table and the errors a user acts on (no USB device needed); listing and hotplug
// registration on whatever buses this machine has (in CI: usually none -> the no-sensor error).
#include "usb/usb_sensors.h"

#include <doctest/doctest.h>
#include <libusb.h>

#include <cstdio>
#include <set>
#include <string>
#include <vector>

TEST_CASE("usb: the supported table") {
  const auto t = gw::usb::SupportedSensors();
  std::set<std::pair<int, int>> ids;
  for (const auto& s : t) ids.insert({s.vendor_id, s.product_id});
  CHECK(ids.size() == t.size());  // no duplicates
  for (auto [v, p] : {std::pair{0x045e, 0x02ae}, {0x1d27, 0x0600}, {0x1d27, 0x0601}, {0x2bc5, 0x0401}, {0x2bc5, 0x0403}}) {
    CAPTURE(v);
    CAPTURE(p);
    const auto* s = gw::usb::FindSupportedSensor(static_cast<std::uint16_t>(v), static_cast<std::uint16_t>(p));
    REQUIRE(s != nullptr);
    CHECK(s->vendor_id == v);
    CHECK(s->product_id == p);
  }
  CHECK(gw::usb::FindSupportedSensor(0x045e, 0x02ad) == nullptr);  // the Kinect's audio, not its camera
}

TEST_CASE("usb: errors name what to do") {
  gw::usb::AttachedSensor s;
  s.model = *gw::usb::FindSupportedSensor(0x1d27, 0x0601);
  s.bus = 3;
  s.address = 7;
  s.port_path = "3-1.2";
  const gw::Status denied = gw::usb::UsbError(LIBUSB_ERROR_ACCESS, "open", s);
  CHECK(denied.code() == gw::StatusCode::kFailedPrecondition);
  CHECK(std::string(denied.message()).find("board/udev/70-graspwatch-sensors.rules") != std::string::npos);
  CHECK(std::string(denied.message()).find("1d27:0601") != std::string::npos);
  const gw::Status busy = gw::usb::UsbError(LIBUSB_ERROR_BUSY, "open", s);
  CHECK(busy.code() == gw::StatusCode::kUnavailable);
  CHECK(std::string(busy.message()).find("device busy") != std::string::npos);
  CHECK(gw::usb::UsbError(LIBUSB_SUCCESS, "open", s).ok());
  CHECK(std::string(gw::usb::UsbError(LIBUSB_ERROR_IO, "open", s).message()).find("LIBUSB_ERROR_IO") != std::string::npos);
  CHECK(std::string(gw::usb::NoSensorError().message()).find("045e:02ae") != std::string::npos);
  CHECK(s.Describe().find("port 3-1.2") != std::string::npos);
}

TEST_CASE("usb: the opened OpenNI2 device's USB location from its URI, and the one attached sensor it is") {
  using gw::usb::LocationFromUri;
  const gw::usb::SensorLocation x = LocationFromUri(0x1d27, 0x0601, "1d27/0601@3/7");
  CHECK(x.vendor_id == 0x1d27);
  CHECK(x.product_id == 0x0601);
  CHECK(x.bus == 3);
  CHECK(x.address == 7);
  CHECK(x.port_path.empty());
  for (const char* uri : {"freenect://0", "graspwatch:///tmp/s.gwrec", "1d27/0601@3", "1d27/0601@3/7/9", "a@b/c",
                          "1d27/0601@300/7", ""}) {
    const gw::usb::SensorLocation u = LocationFromUri(0x1d27, 0x0601, uri);
    CHECK_MESSAGE(u.bus == -1, uri);
    CHECK_MESSAGE(u.address == -1, uri);
  }
  auto sensor = [](std::uint16_t pid, std::uint8_t bus, std::uint8_t address, const char* port) {
    gw::usb::AttachedSensor s;
    s.model = *gw::usb::FindSupportedSensor(0x1d27, pid);
    s.bus = bus;
    s.address = address;
    s.port_path = port;
    return s;
  };
  const std::vector<gw::usb::AttachedSensor> attached = {sensor(0x0601, 3, 7, "3-1"), sensor(0x0601, 3, 9, "3-2"),
                                                         sensor(0x0600, 1, 4, "1-4")};
  // By the URI's bus/address.
  auto m = gw::usb::MatchSensor(attached, x);
  REQUIRE(m.ok());
  CHECK(m->port_path == "3-1");
  // By the port path (after a reset the address changed): the address is not compared.
  gw::usb::SensorLocation after = x;
  after.port_path = "3-2";
  after.address = 7;
  m = gw::usb::MatchSensor(attached, after);
  REQUIRE(m.ok());
  CHECK(m->address == 9);
  // VID:PID alone: one match is fine, two cannot be told apart, none is "not attached".
  m = gw::usb::MatchSensor(attached, LocationFromUri(0x1d27, 0x0600, "freenect://0"));
  REQUIRE(m.ok());
  CHECK(m->port_path == "1-4");
  m = gw::usb::MatchSensor(attached, LocationFromUri(0x1d27, 0x0601, "freenect://0"));
  CHECK(m.status().code() == gw::StatusCode::kFailedPrecondition);
  CHECK(std::string(m.status().message()).find("2 USB devices 1d27:0601") != std::string::npos);
  m = gw::usb::MatchSensor(attached, LocationFromUri(0x2bc5, 0x0401, "2bc5/0401@1/2"));
  CHECK(m.status().code() == gw::StatusCode::kUnavailable);
  CHECK(std::string(m.status().message()).find("no attached USB device 2bc5:0401") != std::string::npos);
  m = gw::usb::MatchSensor({}, x);
  CHECK(m.status().code() == gw::StatusCode::kUnavailable);
}

TEST_CASE("usb: list and hotplug on this machine") {
  auto u = gw::usb::UsbSensors::Open();
  if (!u.ok()) {
    MESSAGE("libusb unavailable here: " << u.status().message());
    CHECK(u.status().code() == gw::StatusCode::kUnavailable);
    return;
  }
  auto list = (*u)->List();
  REQUIRE(list.ok());
  for (const auto& s : *list) {
    CHECK(gw::usb::FindSupportedSensor(s.model.vendor_id, s.model.product_id) != nullptr);
    CHECK(s.port_path.rfind(std::to_string(s.bus), 0) == 0);
  }
  CHECK((*u)->HotplugSupported() == (libusb_has_capability(LIBUSB_CAP_HAS_HOTPLUG) != 0));
  const gw::Status w = (*u)->WatchHotplug([](const gw::usb::AttachedSensor&, bool) {});
  if ((*u)->HotplugSupported()) {
    CHECK_MESSAGE(w.ok(), w.message());
  } else {
    CHECK(w.code() == gw::StatusCode::kFailedPrecondition);
  }
  CHECK((*u)->HandleEvents(0).ok());
  // A device that is not there: reset and access say it is gone.
  gw::usb::AttachedSensor ghost;
  ghost.model = gw::usb::SupportedSensors()[0];
  ghost.bus = 250;
  ghost.address = 250;
  CHECK((*u)->Reset(ghost).code() == gw::StatusCode::kUnavailable);
  CHECK(std::string((*u)->CheckAccess(ghost).message()).find("is gone") != std::string::npos);
}

// The one table and the udev rule the deployment installs must name the same sensors.
TEST_CASE("usb: board/udev/70-graspwatch-sensors.rules grants access to exactly the supported sensors") {
  const std::string path = std::string(GW_SOURCE_DIR) + "/" + gw::usb::kUdevRule;
  FILE* f = std::fopen(path.c_str(), "r");
  REQUIRE_MESSAGE(f != nullptr, path);
  std::string text;
  char buf[512];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) text.append(buf, n);
  std::fclose(f);
  std::size_t rules = 0;
  for (std::size_t at = text.find("ATTR{idVendor}==\""); at != std::string::npos;
       at = text.find("ATTR{idVendor}==\"", at + 1)) {
    const std::size_t line_start = text.rfind('\n', at) + 1;
    if (text[line_start] == '#') continue;
    ++rules;
  }
  for (const gw::usb::SupportedSensor& s : gw::usb::SupportedSensors()) {
    char want[96];
    std::snprintf(want, sizeof want, "ATTR{idVendor}==\"%04x\", ATTR{idProduct}==\"%04x\"", s.vendor_id, s.product_id);
    CHECK_MESSAGE(text.find(want) != std::string::npos, s.name, " missing: ", want);
  }
  CHECK(rules == gw::usb::SupportedSensors().size());
}
