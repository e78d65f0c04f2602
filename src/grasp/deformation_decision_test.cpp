#include "grasp/deformation_decision.h"

#include <doctest/doctest.h>

#include <string>

namespace gw {
namespace {

TEST_CASE("every channel alone raises its bit; by default only the millimetre channels reach the FSM") {
  const ContactState held{true, false};
  const struct {
    ChannelPulses in;
    std::uint8_t bit;
    bool counted;  // in kDisplacementChannels
  } cases[] = {{{true, false, false, false, false}, kChannelHistogram, false},
               {{false, true, false, false, false}, kChannelShape, false},
               {{false, false, true, false, false}, kChannelIndentation, true},
               {{false, false, false, true, false}, kChannelPlateBend, false},
               {{false, false, false, false, true}, kChannelDisplacement, true},
               {{false, false, false, false, false, true}, kChannelGamma, false}};
  for (const auto& c : cases) {
    const DeformationDecision d = DecideDeformation(c.in, held, DecisionGates{});
    CHECK(d.pulse == c.counted);
    CHECK(d.raised == c.bit);
    CHECK(d.gate == DecisionGate::kNone);
    // With every channel counted (signature_pulses) each one pulses.
    DecisionGates all;
    all.channels = kAllChannels;
    CHECK(DecideDeformation(c.in, held, all).pulse);
  }
  const DeformationDecision none = DecideDeformation({}, held, DecisionGates{});
  CHECK_FALSE(none.pulse);
  CHECK(none.raised == 0);
  CHECK(none.gate == DecisionGate::kNone);
}

TEST_CASE("gate 1: no contact latched holds every channel") {
  const DeformationDecision d = DecideDeformation({true, true, true, true, true, true}, {false, false}, DecisionGates{});
  CHECK_FALSE(d.pulse);
  CHECK(d.raised == kAllChannels);
  CHECK(d.gate == DecisionGate::kNoContact);
  // Switched off, the same frame goes through.
  const DeformationDecision off = DecideDeformation({false, false, false, false, true}, {false, false}, {false, true});
  CHECK(off.pulse);
  CHECK(off.gate == DecisionGate::kNone);
}

TEST_CASE("gate 2: after contact loss nothing reaches the FSM") {
  const DeformationDecision d = DecideDeformation({false, false, true, false, false}, {true, true}, DecisionGates{});
  CHECK_FALSE(d.pulse);
  CHECK(d.gate == DecisionGate::kContactLost);
  const DeformationDecision off = DecideDeformation({false, false, true, false, false}, {true, true}, {true, false});
  CHECK(off.pulse);
  // Both gates would hold: the first one is named.
  const DeformationDecision both = DecideDeformation({false, false, false, false, true}, {false, true}, DecisionGates{});
  CHECK(both.gate == DecisionGate::kNoContact);
}

TEST_CASE("all combinations against the rule written out") {
  for (int bits = 0; bits < 4096; ++bits) {
    const ChannelPulses ch{(bits & 1) != 0, (bits & 2) != 0, (bits & 4) != 0, (bits & 8) != 0, (bits & 16) != 0,
                           (bits & 1024) != 0};
    const ContactState c{(bits & 32) != 0, (bits & 64) != 0};
    DecisionGates g{(bits & 128) != 0, (bits & 256) != 0};
    g.channels = (bits & 512) != 0 ? kAllChannels : kDisplacementChannels;
    if ((bits & 2048) != 0) g.channels |= kChannelGamma;
    // The reference: OR of the counted channels, then each gate in turn.
    bool pulse = ch.indentation || ch.displacement;
    if ((bits & 512) != 0) pulse = pulse || ch.histogram || ch.shape || ch.plate_bend;
    if ((bits & (512 | 2048)) != 0) pulse = pulse || ch.gamma;
    const bool counted = pulse;
    if (g.requires_contact && pulse) pulse = c.touched;
    if (g.ends_at_contact_loss && pulse) pulse = !c.contact_lost;
    const DeformationDecision d = DecideDeformation(ch, c, g);
    CHECK(d.pulse == pulse);
    CHECK(d.raised == ((bits & 31) | ((bits & 1024) != 0 ? kChannelGamma : 0)));
    CHECK((d.gate != DecisionGate::kNone) == (counted && !pulse));
  }
}

TEST_CASE("names") {
  char buf[64];
  CHECK(std::string(FormatChannels(0, buf, sizeof buf)) == "none");
  CHECK(std::string(FormatChannels(kChannelShape, buf, sizeof buf)) == "shape");
  CHECK(std::string(FormatChannels(kChannelHistogram | kChannelPlateBend, buf, sizeof buf)) == "histogram+plate-bend");
  CHECK(std::string(FormatChannels(15, buf, sizeof buf)) == "histogram+shape+indentation+plate-bend");
  CHECK(std::string(FormatChannels(kAllChannels, buf, sizeof buf)) == "histogram+shape+indentation+plate-bend+displacement+gamma");
  CHECK(std::string(FormatChannels(kChannelGamma | kChannelIndentation, buf, sizeof buf)) == "indentation+gamma");
  char tiny[8];
  CHECK(std::string(FormatChannels(15, tiny, sizeof tiny)).size() < sizeof tiny);  // cut, terminated
  CHECK(std::string(DecisionGateName(DecisionGate::kNoContact)) == "no-contact");
  CHECK(std::string(DecisionGateName(DecisionGate::kContactLost)) == "contact-lost");
  CHECK(std::string(DecisionGateName(DecisionGate::kNone)) == "none");
}

}  // namespace
}  // namespace gw
