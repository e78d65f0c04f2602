// Fuzz target: the board.yaml decoder (drivers/markerboard/board_yaml.h, yaml-cpp). Any input
// gives a valid board (ValidateBoard) or an error naming the file; a decoded board formats to
// YAML that decodes to the same board, bit for bit, and formats to the same text.
#include <cstdint>
#include <string>
#include <string_view>

#include "markerboard/board_yaml.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const auto r = gw::board::ParseBoardYaml(text);
  if (!r.ok()) {
    if (std::string_view(r.status().message()).substr(0, 10) != "board.yaml") __builtin_trap();
    return 0;
  }
  if (!gw::calib::ValidateBoard(*r).ok()) __builtin_trap();
  const std::string formatted = gw::board::FormatBoardYaml(*r);
  const auto back = gw::board::ParseBoardYaml(formatted);
  if (!back.ok()) __builtin_trap();
  if (back->family != r->family || back->tag_size != r->tag_size || back->tag_count != r->tag_count ||
      back->board_T_base.matrix() != r->board_T_base.matrix()) {
    __builtin_trap();
  }
  for (std::size_t i = 0; i < r->tag_count; ++i) {
    if (back->tags[i].id != r->tags[i].id ||
        back->tags[i].board_T_tag.matrix() != r->tags[i].board_T_tag.matrix()) {
      __builtin_trap();
    }
  }
  if (gw::board::FormatBoardYaml(*back) != formatted) __builtin_trap();
  return 0;
}
