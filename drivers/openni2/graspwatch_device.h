#pragma once
/// \file
/// The graspwatch OpenNI2 driver plugin (libGraspwatchDevice.so.0, graspwatch_device.cpp): a
/// recorded graspwatch session (TUM-style folder or `.gwrec`, drivers/recording/session.h)
/// served as an OpenNI2 device, so that recordings travel the same path as a sensor.
///
/// Finding it: OpenNI2 loads every `*.so.0` of its drivers repository. Debian's libOpenNI2
/// reads only /etc/openni2/OpenNI.ini (key [Drivers] Repository, commented out by default) and
/// otherwise uses `OpenNI2/Drivers` next to the libOpenNI2.so.0 it was loaded from (dladdr;
/// no environment variable in 2.2.0.33). So: on the board the plugin is installed into
/// /usr/lib/<triplet>/OpenNI2/Drivers/; in the build tree, build/<dir>/openni2/ holds a
/// symlink libOpenNI2.so.0 -> the system library and OpenNI2/Drivers/ with the plugin and a
/// symlink to libOniFile.so.0, and the binaries that use OpenNI2 get that folder as RUNPATH.
///
/// Devices: URI `graspwatch://<path>` (path of the folder or .gwrec). Device::open with such a
/// URI opens it on demand (tryDevice); the sessions listed in $GRASPWATCH_SESSIONS (':'
/// separated paths) are also announced at initialisation, so enumerateDevices shows them.
/// Vendor "graspwatch", name "session replay", USB ids 0000:0000.
/// Streams: depth (PIXEL_FORMAT_DEPTH_1_MM, rounded; or PIXEL_FORMAT_DEPTH_100_UM, exact for
/// sessions whose scale divides 10000 units/m, e.g. TUM's 5000, up to 6.55 m; see ToDeviceDepth) and, if the session has colour,
/// RGB888; both at the session's resolution and frame rate (from its timestamps, 30 if one
/// frame). Frames carry the session's timestamps (microseconds, llround(ts * 1e6)) and the
/// session frame number as frameIndex; depth and colour of one session frame are delivered
/// together (frame sync is accepted). Field of view from the intrinsics: 2 atan(w / 2 fx),
/// 2 atan(h / 2 fy). Registration depth->colour is accepted (a session is registered already).
/// Pacing: real time by default; device property kPropertySpeed (float, OpenNI's playback
/// speed: 2.0 twice as fast, 0 as fast as possible). Plays once; kPropertyRepeat (int 0/1).
/// Stalling (for the watchdog tests): device property kPropertyStall (int, 1 = deliver nothing
/// until set back to 0; the session position does not advance meanwhile).

#include <cmath>
#include <cstdint>

namespace gw::oni2 {

inline constexpr const char* kUriScheme = "graspwatch://";
inline constexpr const char* kSessionsEnv = "GRASPWATCH_SESSIONS";
inline constexpr const char* kVendor = "graspwatch";

/// Device properties of the plugin (int / float payloads), in OpenNI2's private range.
inline constexpr int kPropertyStall = 0x1e570001;   ///< int: 1 stall, 0 deliver
inline constexpr int kPropertySpeed = 0x1e570002;   ///< float: playback speed (0 = fastest)
inline constexpr int kPropertyRepeat = 0x1e570003;  ///< int: 1 loop the session
inline constexpr int kPropertyFrames = 0x1e570004;  ///< int (get): frames in the session
inline constexpr int kPropertyDelivered = 0x1e570005;  ///< int (get): frames delivered since open
/// int (set) n > 0: deliver n more frames, then stall (kPropertyStall reads 1 again). For tests
/// that must see every frame whatever the consumer's speed (OpenNI2 keeps only a stream's
/// newest frame, so a free-running device loses frames to a slow reader).
inline constexpr int kPropertyStep = 0x1e570006;

/// Depth units per metre of the two depth pixel formats.
inline constexpr double kUnitsPerMetre1Mm = 1000.0;
inline constexpr double kUnitsPerMetre100Um = 10000.0;

/// A session depth value (`scale` units per metre) in a device unit (`device_units_per_m`):
/// round half away from zero. A depth the 16-bit format cannot hold (> 65534) becomes 0, "no
/// reading", as a sensor reports a point out of its range (100 um: beyond 6.5534 m). Exact
/// when device_units_per_m / scale is an integer (5000 -> 10000: raw * 2).
inline std::uint16_t ToDeviceDepth(std::uint16_t raw, double scale, double device_units_per_m) {
  const double v = std::round(static_cast<double>(raw) * (device_units_per_m / scale));
  return v > 65534.0 ? std::uint16_t{0} : static_cast<std::uint16_t>(v);
}

/// The inverse: a device depth value in session units (exact inverse of the exact case).
inline std::uint16_t FromDeviceDepth(std::uint16_t v, double scale, double device_units_per_m) {
  const double raw = std::round(static_cast<double>(v) * (scale / device_units_per_m));
  return raw > 65535.0 ? std::uint16_t{0} : static_cast<std::uint16_t>(raw);
}

}  // namespace gw::oni2
