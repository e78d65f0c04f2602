#include "usb/supported_sensors.h"

#include <array>

namespace gw::usb {
namespace {

constexpr std::array<SupportedSensor, 5> kSensors = {{
    {0x045e, 0x02ae, "Microsoft Kinect for Xbox 360 (camera)"},
    {0x1d27, 0x0600, "ASUS Xtion PRO"},
    {0x1d27, 0x0601, "ASUS Xtion PRO LIVE / Xtion 2"},
    {0x2bc5, 0x0401, "Orbbec Astra"},
    {0x2bc5, 0x0403, "Orbbec Astra S / Pro"},
}};

}  // namespace

std::span<const SupportedSensor> SupportedSensors() { return kSensors; }

const SupportedSensor* FindSupportedSensor(std::uint16_t vendor_id, std::uint16_t product_id) {
  for (const SupportedSensor& s : kSensors) {
    if (s.vendor_id == vendor_id && s.product_id == product_id) return &s;
  }
  return nullptr;
}

}  // namespace gw::usb
