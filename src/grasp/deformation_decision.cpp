#include "grasp/deformation_decision.h"

#include <cstddef>
#include <cstdio>

namespace gw {

DeformationDecision DecideDeformation(const ChannelPulses& channels, const ContactState& contact,
                                      const DecisionGates& gates) {
  DeformationDecision d;
  if (channels.histogram) d.raised |= kChannelHistogram;
  if (channels.shape) d.raised |= kChannelShape;
  if (channels.indentation) d.raised |= kChannelIndentation;
  if (channels.plate_bend) d.raised |= kChannelPlateBend;
  if (channels.displacement) d.raised |= kChannelDisplacement;
  if (channels.gamma) d.raised |= kChannelGamma;
  if ((d.raised & gates.channels) == 0) return d;
  if (gates.requires_contact && !contact.touched) {
    d.gate = DecisionGate::kNoContact;
  } else if (gates.ends_at_contact_loss && contact.contact_lost) {
    d.gate = DecisionGate::kContactLost;
  } else {
    d.pulse = true;
  }
  return d;
}

const char* DecisionGateName(DecisionGate gate) {
  switch (gate) {
    case DecisionGate::kNone: return "none";
    case DecisionGate::kNoContact: return "no-contact";
    case DecisionGate::kContactLost: return "contact-lost";
  }
  return "none";
}

const char* FormatChannels(std::uint8_t raised, char* out, std::size_t size) {
  static constexpr struct {
    std::uint8_t bit;
    const char* name;
  } kNames[] = {{kChannelHistogram, "histogram"},
                {kChannelShape, "shape"},
                {kChannelIndentation, "indentation"},
                {kChannelPlateBend, "plate-bend"},
                {kChannelDisplacement, "displacement"},
                {kChannelGamma, "gamma"}};
  if (size == 0) return out;
  out[0] = '\0';
  std::size_t at = 0;
  for (const auto& n : kNames) {
    if ((raised & n.bit) == 0) continue;
    const int w = std::snprintf(out + at, size - at, "%s%s", at == 0 ? "" : "+", n.name);
    if (w < 0 || static_cast<std::size_t>(w) >= size - at) return out;  // cut: snprintf terminated it
    at += static_cast<std::size_t>(w);
  }
  if (at == 0) std::snprintf(out, size, "none");
  return out;
}

}  // namespace gw
