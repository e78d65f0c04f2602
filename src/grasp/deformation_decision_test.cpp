#include "grasp/deformation_decision.h"

#include <doctest/doctest.h>

#include <string>

namespace gw {
namespace {

TEST_CASE("every channel alone raises a pulse that reaches the FSM in contact") {
  const ContactState held{true, false};
  const DecisionGates gates;
  const struct {
    ChannelPulses in;
    std::uint8_t bit;
  } cases[] = {{{true, false, false, false}, kChannelHistogram},
               {{false, true, false, false}, kChannelShape},
               {{false, false, true, false}, kChannelIndentation},
               {{false, false, false, true}, kChannelPlateBend}};
  for (const auto& c : cases) {
    const DeformationDecision d = DecideDeformation(c.in, held, gates);
    CHECK(d.pulse);
    CHECK(d.raised == c.bit);
    CHECK(d.gate == DecisionGate::kNone);
  }
  const DeformationDecision none = DecideDeformation({}, held, gates);
  CHECK_FALSE(none.pulse);
  CHECK(none.raised == 0);
  CHECK(none.gate == DecisionGate::kNone);
}

TEST_CASE("gate 1: no contact latched holds every channel") {
  const DeformationDecision d = DecideDeformation({true, true, true, true}, {false, false}, DecisionGates{});
  CHECK_FALSE(d.pulse);
  CHECK(d.raised == (kChannelHistogram | kChannelShape | kChannelIndentation | kChannelPlateBend));
  CHECK(d.gate == DecisionGate::kNoContact);
  // Switched off, the same frame goes through.
  const DeformationDecision off = DecideDeformation({true, false, false, false}, {false, false}, {false, true});
  CHECK(off.pulse);
  CHECK(off.gate == DecisionGate::kNone);
}

TEST_CASE("gate 2: after contact loss nothing reaches the FSM") {
  const DeformationDecision d = DecideDeformation({false, true, false, false}, {true, true}, DecisionGates{});
  CHECK_FALSE(d.pulse);
  CHECK(d.gate == DecisionGate::kContactLost);
  const DeformationDecision off = DecideDeformation({false, true, false, false}, {true, true}, {true, false});
  CHECK(off.pulse);
  // Both gates would hold: the first one is named.
  const DeformationDecision both = DecideDeformation({true, false, false, false}, {false, true}, DecisionGates{});
  CHECK(both.gate == DecisionGate::kNoContact);
}

TEST_CASE("all 256 combinations against the rule as Pipeline::Process wrote it") {
  for (int bits = 0; bits < 256; ++bits) {
    const ChannelPulses ch{(bits & 1) != 0, (bits & 2) != 0, (bits & 4) != 0, (bits & 8) != 0};
    const ContactState c{(bits & 16) != 0, (bits & 32) != 0};
    const DecisionGates g{(bits & 64) != 0, (bits & 128) != 0};
    // The reference: OR of the channels, then each gate in turn.
    bool pulse = ch.histogram || ch.shape || ch.indentation || ch.plate_bend;
    if (g.requires_contact && pulse) pulse = c.touched;
    if (g.ends_at_contact_loss && pulse) pulse = !c.contact_lost;
    const DeformationDecision d = DecideDeformation(ch, c, g);
    CHECK(d.pulse == pulse);
    CHECK(d.raised == (bits & 15));
    CHECK((d.gate != DecisionGate::kNone) == ((bits & 15) != 0 && !pulse));
  }
}

TEST_CASE("names") {
  char buf[48];
  CHECK(std::string(FormatChannels(0, buf, sizeof buf)) == "none");
  CHECK(std::string(FormatChannels(kChannelShape, buf, sizeof buf)) == "shape");
  CHECK(std::string(FormatChannels(kChannelHistogram | kChannelPlateBend, buf, sizeof buf)) == "histogram+plate-bend");
  CHECK(std::string(FormatChannels(15, buf, sizeof buf)) == "histogram+shape+indentation+plate-bend");
  char tiny[8];
  CHECK(std::string(FormatChannels(15, tiny, sizeof tiny)).size() < sizeof tiny);  // cut, terminated
  CHECK(std::string(DecisionGateName(DecisionGate::kNoContact)) == "no-contact");
  CHECK(std::string(DecisionGateName(DecisionGate::kContactLost)) == "contact-lost");
  CHECK(std::string(DecisionGateName(DecisionGate::kNone)) == "none");
}

}  // namespace
}  // namespace gw
