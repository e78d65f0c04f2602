#pragma once
/// \file
/// The one place where a frame's deformation pulse is decided: the pulse the DeformationFsm
/// receives. Inputs are each channel's own pulse this frame and the grasp's contact state;
/// the output says whether the FSM gets a pulse, which channels raised one, and which gate,
/// if any, held it back:
///
///   raised  = histogram | shape | indentation | plate bend | displacement  (each channel's own test)
///   counted = raised & gates.channels: the channels that decide (default: the two that
///           measure the surface's displacement in millimetres, displacement and indentation;
///           the appearance channels, histogram, shape and plate bend, are reported only)
///   gate 1  (requires_contact):     no fingertip contact latched -> held ("no-contact"): a
///           changing signature without a hand on the object is the view changing (the moving
///           hand occluding other parts), not the object being squeezed;
///   gate 2  (ends_at_contact_loss): the grasp has lost contact (GraspEvaluation's kContactLost
///           up to the previous frame) -> held ("contact-lost"): the object is sliding out of
///           or has left the hand, a changing signature is the view.
///   pulse   = counted != 0 and no gate held it.
///
/// Pure, O(1), no memory beyond the result.

#include <cstddef>
#include <cstdint>

namespace gw {

/// Bits of DeformationDecision::raised, in the order the CSV lists them.
enum DeformationChannel : std::uint8_t {
  kChannelHistogram = 1u << 0,    ///< Signature Δ-bits vs t0 above the calibrated threshold
  kChannelShape = 1u << 1,        ///< whole-object shape feature beyond its calibrated σ
  kChannelIndentation = 1u << 2,  ///< a fingertip past the remembered surface (fingertip_contact.h)
  kChannelPlateBend = 1u << 3,    ///< a plate bent by plate.bend since the latch (plate_bend.h)
  kChannelDisplacement = 1u << 4, ///< the seen surface moved by deformation.threshold_mm (surface_displacement.h)
  kChannelGamma = 1u << 5,        ///< the tracker's γ(t) above Γ(t−1) (the paper's cue of surface change)
};
/// The channels that measure displacement in millimetres: what decides by default.
inline constexpr std::uint8_t kDisplacementChannels = kChannelDisplacement | kChannelIndentation;
/// Every channel.
inline constexpr std::uint8_t kAllChannels = 63;

struct ChannelPulses {
  bool histogram = false;
  bool shape = false;
  bool indentation = false;
  bool plate_bend = false;
  bool displacement = false;
  bool gamma = false;
};

struct ContactState {
  bool touched = false;       ///< the fingertip touch latch (FingertipContact::touched, t0)
  bool contact_lost = false;  ///< the hand lost the object (I/O: GraspEvaluation::contact_lost) before this frame
};

struct DecisionGates {
  bool requires_contact = true;      ///< PipelineConfig::deformation_requires_contact
  bool ends_at_contact_loss = true;  ///< PipelineConfig::deformation_ends_at_contact_loss
  /// DeformationChannel bits that may pulse the FSM (PipelineConfig::signature_pulses adds the
  /// appearance channels).
  std::uint8_t channels = kDisplacementChannels;
};

enum class DecisionGate : std::uint8_t {
  kNone,         ///< nothing counted was raised, or the pulse went through
  kNoContact,    ///< raised, held by gate 1
  kContactLost,  ///< raised, held by gate 2
};

struct DeformationDecision {
  bool pulse = false;       ///< what the FSM receives
  std::uint8_t raised = 0;  ///< DeformationChannel bits of the channels that pulsed (counted or not)
  DecisionGate gate = DecisionGate::kNone;
};

[[nodiscard]] DeformationDecision DecideDeformation(const ChannelPulses& channels, const ContactState& contact,
                                                    const DecisionGates& gates);

/// "none", "no-contact", "contact-lost". Never null.
const char* DecisionGateName(DecisionGate gate);

/// The raised channels as "histogram+shape+indentation+plate-bend+displacement+gamma" (those set,
/// in that order), "none" when no bit is set, into `out` (NUL-terminated, cut to `size`); returns
/// `out`. 64 bytes hold every combination.
const char* FormatChannels(std::uint8_t raised, char* out, std::size_t size);

}  // namespace gw
