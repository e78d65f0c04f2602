#pragma once
/// \file
/// The RGB-D sensors graspwatch supports, by USB vendor:product id: the one table (issue #6).
/// The udev rule board/udev/70-graspwatch-sensors.rules grants access to the same ids.
/// Pure: constant data, O(table) lookups, no memory.

#include <cstdint>
#include <span>

namespace gw::usb {

struct SupportedSensor {
  std::uint16_t vendor_id;
  std::uint16_t product_id;
  const char* name;
};

/// Kinect for Xbox 360 camera 045e:02ae, Xtion 1d27:0600 / 0601, Astra 2bc5:0401 / 0403.
[[nodiscard]] std::span<const SupportedSensor> SupportedSensors();
/// The table entry for vid:pid, or nullptr.
[[nodiscard]] const SupportedSensor* FindSupportedSensor(std::uint16_t vendor_id, std::uint16_t product_id);

/// The udev rule to install when a sensor is attached but not accessible.
inline constexpr const char* kUdevRule = "board/udev/70-graspwatch-sensors.rules";

}  // namespace gw::usb
