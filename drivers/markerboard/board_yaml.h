#pragma once
/// \file
/// board.yaml: the marker board on the hand (paper Eq. 3) as "calibration/marker_board.h"'s
/// MarkerBoard. Example: board/boards/hand_base_4tags.yaml.
///
/// ```yaml
/// family: tag36h11          # or tagStandard41h12
/// tag_size: 0.040           # metres: the outer edge of the black border (AprilTag's tag size)
/// tags:                     # 1..64 tags, ids unique and within the family
///   - id: 0
///     position: [-0.035, -0.035, 0.0]   # the tag's centre in the board frame MA, metres
///     rpy_deg: [0, 0, 0]                # optional: roll, pitch, yaw about fixed x, y, z
///                                       #   (R = Rz(yaw) Ry(pitch) Rx(roll), as URDF); or
///     # rotation: [1,0,0, 0,1,0, 0,0,1] #   a row-major 3x3 rotation; neither: identity
/// MA_T_FA:                  # the hand base (forearm) frame FA in the board frame MA
///   position: [0.0, 0.05, 0.02]
///   rotation: [1,0,0, 0,1,0, 0,0,1]
/// ```
/// Every key is required but the rotations; an unknown key, a key given twice, an unknown
/// family, a duplicate or out-of-range id, a non-positive or non-finite size (or over 10 m), a
/// position coordinate beyond ±10 m, a matrix that is not a rotation (|RᵀR − I| > 1e-3 or
/// det < 0; within that it is orthonormalised) are errors that name the file, the line and the
/// key.
/// Memory: yaml-cpp's tree of the text while parsing; the result is a fixed-size MarkerBoard.

#include <string>
#include <string_view>

#include "calibration/marker_board.h"
#include "core/status.h"

namespace gw::board {

/// Largest board.yaml read from disk.
inline constexpr std::size_t kMaxBoardYamlBytes = 256 * 1024;

/// Parses board.yaml text; `name` names the file in messages ("board.yaml line 7: ...").
/// Errors: kInvalidArgument as above (or for YAML syntax); kResourceExhausted out of memory.
/// Complexity O(text size + tags²).
[[nodiscard]] Result<calib::MarkerBoard> ParseBoardYaml(std::string_view text,
                                                        std::string_view name = "board.yaml");

/// Reads (bounded: kMaxBoardYamlBytes, a regular file) and parses the file at `path`; messages
/// name the path. Errors: those of files::ReadBoundedFile and ParseBoardYaml.
[[nodiscard]] Result<calib::MarkerBoard> LoadBoardYaml(const std::string& path);

/// board.yaml text for `board` (rotations as row-major matrices, numbers in their shortest
/// exact form): ParseBoardYaml gives the same board back, bit for bit.
[[nodiscard]] std::string FormatBoardYaml(const calib::MarkerBoard& board);

}  // namespace gw::board
