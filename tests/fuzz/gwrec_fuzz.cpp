// Fuzz target: the .gwrec reader (drivers/recording/gwrec_session.cpp): the checksum trailer, the
// FlatBuffers Verifier and the semantic checks. Any input opens or fails with a message; an
// opened session must view and read every frame, with spans inside the input and of the
// verified sizes. Each input is tried as it is (the trailer's checks) and, when it has no
// trailer, again with a valid one appended, so mutations reach the checks behind the CRC.
#include <cstdint>
#include <cstring>
#include <vector>

#include "recording/gwrec_checksum.h"
#include "recording/gwrec_session.h"

namespace {

// Opens `buf` and checks what an opened session promises.
void OpenAndCheck(const std::uint8_t* buf, std::size_t size) {
  auto r = gw::rec::OpenGwrecBuffer({buf, size});
  if (!r.ok()) {
    if (r.status().message()[0] == '\0') __builtin_trap();  // an error must say why
    return;
  }
  gw::rec::SessionReader& reader = **r;
  const gw::rec::SessionInfo& info = reader.info();
  const std::size_t pixels = std::size_t{info.intrinsics.width} * info.intrinsics.height;
  const auto inside = [&](const void* p, std::size_t bytes) {
    const auto* b = static_cast<const std::uint8_t*>(p);
    return bytes == 0 || (b >= buf && b + bytes <= buf + size);
  };
  gw::rec::FrameView view;
  gw::rec::SessionFrame frame;
  for (std::size_t i = 0; i < info.frames; ++i) {
    if (!reader.View(i, view).ok() || !reader.Read(i, frame).ok()) __builtin_trap();
    if (view.depth.size() != pixels || frame.depth.size() != pixels) __builtin_trap();
    if (!view.rgb.empty() && view.rgb.size() != 3 * pixels) __builtin_trap();
    if (view.joints.size() != info.joint_names.size()) __builtin_trap();
    if (!inside(view.depth.data(), view.depth.size_bytes()) ||
        !inside(view.rgb.data(), view.rgb.size_bytes()) ||
        !inside(view.joints.data(), view.joints.size_bytes()))
      __builtin_trap();
    if (std::memcmp(view.depth.data(), frame.depth.data(), view.depth.size_bytes()) != 0)
      __builtin_trap();
  }
  if (reader.View(info.frames, view).ok()) __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // The reader wants an 8-byte aligned buffer (it reads doubles and the depth in place); the
  // fuzzer's is not. operator new aligns to 16, and the exact size keeps ASan's redzone right
  // after the last byte.
  const std::vector<std::uint8_t> copy(data, data + size);
  OpenAndCheck(copy.data(), size);
  if (gw::rec::FindGwrecTrailer(copy) == gw::rec::GwrecTrailerKind::kAbsent) {
    std::vector<std::uint8_t> sealed(copy);
    std::vector<std::uint8_t> trailer(gw::rec::GwrecTrailerBytes(size, 4096));
    if (!gw::rec::WriteGwrecTrailer(copy, 4096, trailer).ok()) __builtin_trap();
    sealed.insert(sealed.end(), trailer.begin(), trailer.end());
    OpenAndCheck(sealed.data(), sealed.size());
  }
  return 0;
}
