#pragma once
// Test helpers of drivers/openni2: a temp folder and a small synthetic .gwrec session.
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "recording/session.h"

namespace gw::oni2::testing {

class TempDir {
 public:
  explicit TempDir(const char* tag) {
    static int counter = 0;
    path_ = std::filesystem::temp_directory_path() /
            (std::string(tag) + "_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  [[nodiscard]] std::string File(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

// w x h, `frames` frames at 30 fps from t = 100 s, depth raw in 1/5000 m (any value up to
// 32000 = 6.4 m, some zeros), random colour; intrinsics fx = 50, fy = 52.
inline rec::SessionInfo SyntheticInfo(std::uint16_t w, std::uint16_t h, std::size_t frames) {
  rec::SessionInfo info;
  info.intrinsics = {50.0f, 52.0f, 0.5f * w - 0.5f, 0.5f * h - 0.5f, w, h};
  info.depth_scale = 5000.0f;
  info.frames = frames;
  info.has_rgb = true;
  info.urdf = "<robot name=\"h\"><link name=\"base\"/></robot>";
  info.base_link = "base";
  return info;
}

inline rec::SessionFrame SyntheticFrame(const rec::SessionInfo& info, std::size_t i) {
  std::mt19937 rng(static_cast<unsigned>(77 + i));
  const std::size_t n = std::size_t{info.intrinsics.width} * info.intrinsics.height;
  rec::SessionFrame f;
  f.index = i;
  f.timestamp = 100.0 + static_cast<double>(i) / 30.0;
  f.depth.resize(n);
  for (auto& d : f.depth) d = rng() % 7 == 0 ? 0 : static_cast<std::uint16_t>(rng() % 32001);
  f.rgb.resize(3 * n);
  for (auto& c : f.rgb) c = static_cast<std::uint8_t>(rng() % 256);
  return f;
}

inline Status WriteSyntheticSession(const std::string& path, std::uint16_t w, std::uint16_t h, std::size_t frames) {
  auto wr = rec::CreateSession(path);
  if (!wr.ok()) return wr.status();
  const rec::SessionInfo info = SyntheticInfo(w, h, frames);
  GW_RETURN_IF_ERROR((*wr)->Begin(info));
  for (std::size_t i = 0; i < frames; ++i) GW_RETURN_IF_ERROR((*wr)->Append(SyntheticFrame(info, i)));
  return (*wr)->Finish();
}

}  // namespace gw::oni2::testing
