#pragma once
/// \file
/// Test helper: seeded structural mutations of a text (byte flips, deletions, duplications,
/// truncations, inserted syntax characters) for robustness tests of the decoders: whatever the
/// input, a decoder returns OK or an error with a message, and never crashes (run under ASan).
/// Not a replacement for coverage-guided fuzzing; a deterministic floor that runs in every CI.

#include <random>
#include <string>

namespace gw::testing {

inline std::string Mutate(const std::string& in, std::mt19937& rng) {
  std::string s = in;
  const int edits = 1 + static_cast<int>(rng() % 4);
  static const char kSyntax[] = "<>/=\"' \n\t:-[]{}#&;0123456789.eE+-nan";
  for (int e = 0; e < edits && !s.empty(); ++e) {
    const std::size_t at = rng() % s.size();
    switch (rng() % 6) {
      case 0: s[at] = static_cast<char>(rng() % 256); break;
      case 1: s.erase(at, 1 + rng() % 32); break;
      case 2: s.insert(at, s.substr(rng() % s.size(), 1 + rng() % 64)); break;
      case 3: s.resize(at); break;
      case 4: s.insert(at, 1, kSyntax[rng() % (sizeof(kSyntax) - 1)]); break;
      default: s[at] = kSyntax[rng() % (sizeof(kSyntax) - 1)]; break;
    }
  }
  return s;
}

}  // namespace gw::testing
