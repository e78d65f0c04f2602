#include "usb/usb_sensors.h"

#include <libusb.h>

#include <cstdio>

namespace gw::usb {

struct UsbSensors::Impl {
  libusb_context* ctx = nullptr;
  libusb_hotplug_callback_handle hotplug = 0;
  bool hotplug_registered = false;
  std::function<void(const AttachedSensor&, bool)> on_event;
};

namespace {

AttachedSensor Describe(libusb_device* dev, const SupportedSensor& model) {
  AttachedSensor s;
  s.model = model;
  s.bus = libusb_get_bus_number(dev);
  s.address = libusb_get_device_address(dev);
  std::uint8_t ports[8];
  const int n = libusb_get_port_numbers(dev, ports, 8);
  s.port_path = std::to_string(s.bus);
  for (int i = 0; i < n; ++i) s.port_path += (i == 0 ? "-" : ".") + std::to_string(ports[i]);
  return s;
}

const SupportedSensor* Supported(libusb_device* dev) {
  libusb_device_descriptor d{};
  if (libusb_get_device_descriptor(dev, &d) != LIBUSB_SUCCESS) return nullptr;
  return FindSupportedSensor(d.idVendor, d.idProduct);
}

int LIBUSB_CALL OnHotplug(libusb_context*, libusb_device* dev, libusb_hotplug_event event, void* user) {
  auto* impl = static_cast<UsbSensors::Impl*>(user);
  if (const SupportedSensor* m = Supported(dev); m != nullptr && impl->on_event) {
    impl->on_event(Describe(dev, *m), event == LIBUSB_HOTPLUG_EVENT_DEVICE_ARRIVED);
  }
  return 0;  // stay registered
}

// Finds the attached device for `s` (same bus and address); nullptr if it is gone.
libusb_device* FindDevice(libusb_context* ctx, const AttachedSensor& s, libusb_device*** list_out) {
  libusb_device** list = nullptr;
  const ssize_t n = libusb_get_device_list(ctx, &list);
  *list_out = list;
  for (ssize_t i = 0; i < n; ++i) {
    if (libusb_get_bus_number(list[i]) == s.bus && libusb_get_device_address(list[i]) == s.address) return list[i];
  }
  return nullptr;
}

}  // namespace

std::string AttachedSensor::Describe() const {
  char buf[160];
  std::snprintf(buf, sizeof buf, "%s %04x:%04x on bus %u port %s (address %u)", model.name ? model.name : "?",
                model.vendor_id, model.product_id, bus, port_path.c_str(), address);
  return buf;
}

SensorLocation LocationFromUri(std::uint16_t vid, std::uint16_t pid, std::string_view uri) {
  SensorLocation where;
  where.vendor_id = vid;
  where.product_id = pid;
  const std::size_t at = uri.rfind('@');
  if (at == std::string_view::npos) return where;
  const std::string tail(uri.substr(at + 1));
  unsigned bus = 0, address = 0;
  char extra = 0;
  if (std::sscanf(tail.c_str(), "%u/%u%c", &bus, &address, &extra) == 2 && bus <= 255 && address <= 255) {
    where.bus = static_cast<int>(bus);
    where.address = static_cast<int>(address);
  }
  return where;
}

Result<AttachedSensor> MatchSensor(const std::vector<AttachedSensor>& attached, const SensorLocation& where) {
  const AttachedSensor* found = nullptr;
  int n = 0;
  for (const AttachedSensor& s : attached) {
    if (s.model.vendor_id != where.vendor_id || s.model.product_id != where.product_id) continue;
    if (where.bus >= 0 && s.bus != where.bus) continue;
    if (!where.port_path.empty()) {
      if (s.port_path != where.port_path) continue;
    } else if (where.address >= 0 && s.address != where.address) {
      continue;
    }
    found = &s;
    ++n;
  }
  if (n == 0) {
    return Unavailable("no attached USB device %04x:%04x%s (the sensor OpenNI2 opened: unplugged, or no USB access here)",
                       where.vendor_id, where.product_id, where.port_path.empty() ? "" : (" at " + where.port_path).c_str());
  }
  if (n > 1) {
    return FailedPrecondition("%d USB devices %04x:%04x attached and OpenNI2's URI names no bus/address: cannot tell which "
                              "to reset",
                              n, where.vendor_id, where.product_id);
  }
  return *found;
}

Status NoSensorError() {
  return Unavailable("no supported sensor attached (Kinect 045e:02ae, Xtion 1d27:0600/0601, Astra 2bc5:0401/0403)");
}

Status UsbError(int error, const char* what, const AttachedSensor& s) {
  char dev[24];
  std::snprintf(dev, sizeof dev, "%04x:%04x bus %u", s.model.vendor_id, s.model.product_id, s.bus);
  switch (error) {
    case LIBUSB_SUCCESS: return Status::Ok();
    case LIBUSB_ERROR_ACCESS:
      return FailedPrecondition("permission denied on %s: install %s in /etc/udev/rules.d, replug", dev, kUdevRule);
    case LIBUSB_ERROR_BUSY:
      return Unavailable("device busy: another process holds %s (another graspwatch, NiViewer...)", dev);
    case LIBUSB_ERROR_NO_DEVICE: return Unavailable("%s: %s is gone (unplugged or re-enumerating)", what, dev);
    default: return Unavailable("%s on %s: %s", what, dev, libusb_error_name(error));
  }
}

UsbSensors::UsbSensors() : impl_(std::make_unique<Impl>()) {}

UsbSensors::~UsbSensors() {
  if (impl_->hotplug_registered) libusb_hotplug_deregister_callback(impl_->ctx, impl_->hotplug);
  if (impl_->ctx != nullptr) libusb_exit(impl_->ctx);
}

Result<std::unique_ptr<UsbSensors>> UsbSensors::Open() {
  std::unique_ptr<UsbSensors> u(new UsbSensors());
  const int rc = libusb_init(&u->impl_->ctx);
  if (rc != LIBUSB_SUCCESS) {
    u->impl_->ctx = nullptr;
    return Unavailable("libusb_init: %s (no USB access here?)", libusb_error_name(rc));
  }
  return u;
}

Result<std::vector<AttachedSensor>> UsbSensors::List() {
  libusb_device** list = nullptr;
  const ssize_t n = libusb_get_device_list(impl_->ctx, &list);
  if (n < 0) return Unavailable("libusb_get_device_list: %s", libusb_error_name(static_cast<int>(n)));
  std::vector<AttachedSensor> out;
  for (ssize_t i = 0; i < n; ++i) {
    if (const SupportedSensor* m = Supported(list[i])) out.push_back(Describe(list[i], *m));
  }
  libusb_free_device_list(list, 1);
  return out;
}

Status UsbSensors::CheckAccess(const AttachedSensor& sensor) {
  libusb_device** list = nullptr;
  libusb_device* dev = FindDevice(impl_->ctx, sensor, &list);
  Status st;
  if (dev == nullptr) {
    st = UsbError(LIBUSB_ERROR_NO_DEVICE, "open", sensor);
  } else {
    libusb_device_handle* h = nullptr;
    int rc = libusb_open(dev, &h);
    if (rc == LIBUSB_SUCCESS) {
      rc = libusb_claim_interface(h, 0);
      if (rc == LIBUSB_SUCCESS) libusb_release_interface(h, 0);
      libusb_close(h);
    }
    st = UsbError(rc, "open", sensor);
  }
  if (list != nullptr) libusb_free_device_list(list, 1);
  return st;
}

Status UsbSensors::Reset(const AttachedSensor& sensor) {
  libusb_device** list = nullptr;
  libusb_device* dev = FindDevice(impl_->ctx, sensor, &list);
  Status st;
  if (dev == nullptr) {
    st = UsbError(LIBUSB_ERROR_NO_DEVICE, "reset", sensor);
  } else {
    libusb_device_handle* h = nullptr;
    int rc = libusb_open(dev, &h);
    if (rc == LIBUSB_SUCCESS) {
      rc = libusb_reset_device(h);
      // NOT_FOUND: the reset made it re-enumerate, which is what a reset is for.
      if (rc == LIBUSB_ERROR_NOT_FOUND) rc = LIBUSB_SUCCESS;
      libusb_close(h);
    }
    st = UsbError(rc, "libusb_reset_device", sensor);
  }
  if (list != nullptr) libusb_free_device_list(list, 1);
  return st;
}

bool UsbSensors::HotplugSupported() const { return libusb_has_capability(LIBUSB_CAP_HAS_HOTPLUG) != 0; }

Status UsbSensors::WatchHotplug(std::function<void(const AttachedSensor&, bool)> on_event) {
  if (!HotplugSupported()) return FailedPrecondition("libusb: no hotplug support on this platform");
  if (impl_->hotplug_registered) libusb_hotplug_deregister_callback(impl_->ctx, impl_->hotplug);
  impl_->hotplug_registered = false;
  impl_->on_event = std::move(on_event);
  const int rc = libusb_hotplug_register_callback(
      impl_->ctx,
      static_cast<libusb_hotplug_event>(LIBUSB_HOTPLUG_EVENT_DEVICE_ARRIVED | LIBUSB_HOTPLUG_EVENT_DEVICE_LEFT),
      LIBUSB_HOTPLUG_NO_FLAGS, LIBUSB_HOTPLUG_MATCH_ANY, LIBUSB_HOTPLUG_MATCH_ANY, LIBUSB_HOTPLUG_MATCH_ANY, OnHotplug,
      impl_.get(), &impl_->hotplug);
  if (rc != LIBUSB_SUCCESS) return Unavailable("libusb_hotplug_register_callback: %s", libusb_error_name(rc));
  impl_->hotplug_registered = true;
  return Status::Ok();
}

Status UsbSensors::HandleEvents(int timeout_ms) {
  timeval tv{timeout_ms / 1000, (timeout_ms % 1000) * 1000};
  const int rc = libusb_handle_events_timeout_completed(impl_->ctx, &tv, nullptr);
  if (rc != LIBUSB_SUCCESS && rc != LIBUSB_ERROR_INTERRUPTED) {
    return Unavailable("libusb_handle_events: %s", libusb_error_name(rc));
  }
  return Status::Ok();
}

}  // namespace gw::usb
