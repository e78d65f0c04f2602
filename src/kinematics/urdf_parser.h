#pragma once
/// \file
/// URDF text -> HandModel, with tinyxml2. Start-up only (tinyxml2 allocates its DOM on the heap;
/// our code does not). Reads <robot name>, <link name>, per link every <collision> (<origin xyz
/// rpy>, <geometry> with one of <cylinder radius length>, <sphere radius>, <box size>; <mesh> is
/// skipped and counted), and per <joint name type>: <parent link>, <child link>, <origin xyz
/// rpy>, <axis xyz>, <limit lower upper>, <mimic joint multiplier offset>; everything else
/// (visual, inertial, dynamics, transmission, gazebo, effort, velocity, collision names) is
/// ignored. A cylinder becomes a capsule of the same radius and axis length (see LinkShape). Numbers are parsed locale-independently (std::from_chars).
/// URDF defaults apply: origin xyz/rpy 0, axis (1,0,0), limit lower/upper 0, mimic multiplier 1,
/// offset 0. Continuous joints get limits -inf/+inf.
/// Errors: see HandModel::Parse (every message names the element/attribute and its line).
/// Memory: about 31 KB of stack (document-order scratch + the model being built); nothing is
/// kept after return.
/// Complexity: O(J^2 + L*J), J joints and L links (both <= 64).

#include <string_view>

#include "core/status.h"
#include "kinematics/hand_model.h"

namespace gw {

/// Same as HandModel::Parse.
[[nodiscard]] Status ParseUrdf(std::string_view urdf_xml, HandModel& out);

}  // namespace gw
