#pragma once
/// \file
/// RecordOni: an OpenNI2 device (any URI OpenNi2Source opens, e.g. a graspwatch:// session or a
/// sensor) recorded to an `.oni` file with openni::Recorder: depth (+ colour), lossless.
/// Used by `graspwatch record --out FILE.oni`. Host side: allocates, blocks until done.
/// Errors: kUnavailable (OpenNI2: open, stream, recorder; OpenNI2's message), kInvalidArgument.

#include <cstdint>
#include <functional>
#include <string>

#include "core/status.h"
#include "openni2/openni2_source.h"

namespace gw::oni2 {

struct RecordOniOptions {
  std::string uri;       ///< "" first device
  std::string out;       ///< FILE.oni
  int frames = 0;        ///< stop after this many depth frames (<= 0: a session's / file's all; a live device: required)
  int width = 640, height = 480, fps = 30;  ///< for live devices; a graspwatch:// session keeps its own
  DepthUnit depth_unit = DepthUnit::kMillimetre;
  bool color = true;
  int timeout_ms = 2000;  ///< no frame for this long: stop with kUnavailable
};

/// Records; `recorded` (if given) receives the depth frames written.
[[nodiscard]] Status RecordOni(const RecordOniOptions& options, int* recorded);

}  // namespace gw::oni2
