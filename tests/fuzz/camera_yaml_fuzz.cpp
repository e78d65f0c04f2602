// Fuzz target: the camera.yaml decoder (ROS camera_info + depth_scale, yaml-cpp). Any input gives
// valid intrinsics or an error naming the file; a decoded camera formats to YAML that decodes to
// the same camera and formats to the same text.
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>

#include "recording/session_text.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const auto r = gw::rec::ParseCameraYaml(text);
  if (!r.ok()) {
    if (std::string_view(r.status().message()).substr(0, 11) != "camera.yaml") __builtin_trap();
    return 0;
  }
  const gw::Intrinsics& k = r->intrinsics;
  if (k.width < 1 || k.width > 8192 || k.height < 1 || k.height > 8192) __builtin_trap();
  if (!(k.fx > 0.0f) || !(k.fy > 0.0f) || !std::isfinite(k.fx) || !std::isfinite(k.fy)) __builtin_trap();
  if (!std::isfinite(k.cx) || !std::isfinite(k.cy)) __builtin_trap();
  if (!(r->depth_scale > 0.0f) || !std::isfinite(r->depth_scale)) __builtin_trap();
  for (const double d : r->distortion) {
    if (!std::isfinite(d)) __builtin_trap();
  }
  const std::string formatted = gw::rec::FormatCameraYaml(*r);
  const auto back = gw::rec::ParseCameraYaml(formatted);
  if (!back.ok()) __builtin_trap();
  const gw::Intrinsics& b = back->intrinsics;
  if (b.width != k.width || b.height != k.height || b.fx != k.fx || b.fy != k.fy || b.cx != k.cx ||
      b.cy != k.cy) {
    __builtin_trap();
  }
  if (back->distortion != r->distortion || back->distortion_model != r->distortion_model ||
      back->camera_name != r->camera_name || back->depth_scale != r->depth_scale) {
    __builtin_trap();
  }
  if (gw::rec::FormatCameraYaml(*back) != formatted) __builtin_trap();
  return 0;
}
