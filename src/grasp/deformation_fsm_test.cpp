#include "grasp/deformation_fsm.h"

#include <doctest/doctest.h>

#include <Eigen/Core>
#include <random>
#include <string>
#include <vector>

#include "core/alloc_counter.h"

namespace gw {
namespace {

DeformationFsm Make(int hold, int release) {
  DeformationFsm f;
  FsmConfig c;
  c.hold_frames = hold;
  c.release_frames = release;
  REQUIRE(f.Configure(c).ok());
  return f;
}

// Drives a fresh machine into `s` (hold_frames = 3).
DeformationFsm In(FsmState s, int release = 0) {
  DeformationFsm f = Make(3, release);
  if (s == FsmState::kOnHold) f.Update(true);
  if (s == FsmState::kDeformed) {
    for (int i = 0; i < 3; ++i) f.Update(true);
  }
  REQUIRE(f.state() == s);
  return f;
}

TEST_CASE("transition table (hold_frames = 3, latched)") {
  using S = FsmState;
  struct Row { S from; bool pulse; S to; };
  const Row table[] = {
      {S::kUndeformed, false, S::kUndeformed}, {S::kUndeformed, true, S::kOnHold},
      {S::kOnHold, false, S::kUndeformed},     {S::kOnHold, true, S::kOnHold},  // 2nd pulse of 3
      {S::kDeformed, false, S::kDeformed},     {S::kDeformed, true, S::kDeformed},
  };
  for (const Row& r : table) {
    DeformationFsm f = In(r.from);
    CHECK(f.Update(r.pulse) == r.to);
    CHECK(f.state() == r.to);
    CHECK_FALSE(f.entered_deformed());
  }
  DeformationFsm f = In(S::kOnHold);
  CHECK(f.Update(true) == S::kOnHold);
  CHECK(f.Update(true) == S::kDeformed);  // 3rd consecutive pulse
  CHECK(f.entered_deformed());
  CHECK(f.Update(false) == S::kDeformed);
  CHECK_FALSE(f.entered_deformed());
  f.Reset();
  CHECK(f.state() == S::kUndeformed);
  CHECK(std::string(FsmStateName(S::kOnHold)) == "on-hold");
}

TEST_CASE("onset: pulses from frame k -> deformed exactly at k + hold_frames - 1") {
  for (int hold : {1, 2, 3, 5}) {
    for (int k : {0, 4, 17}) {
      DeformationFsm f = Make(hold, 0);
      int entered = -1, entered_count = 0;
      for (int t = 0; t < 40; ++t) {
        const FsmState s = f.Update(t >= k);
        if (f.entered_deformed()) {
          entered = t;
          ++entered_count;
        }
        if (t < k) CHECK(s == FsmState::kUndeformed);
        else if (t < k + hold - 1) CHECK(s == FsmState::kOnHold);
        else CHECK(s == FsmState::kDeformed);
      }
      CHECK(entered == k + hold - 1);
      CHECK(entered_count == 1);
    }
  }
}

TEST_CASE("interrupted pulses restart the hold count") {
  DeformationFsm f = Make(3, 0);
  const bool p[] = {true, true, false, true, true, false, true, true, true};
  const FsmState u = FsmState::kUndeformed, h = FsmState::kOnHold, d = FsmState::kDeformed;
  const FsmState want[] = {h, h, u, h, h, u, h, h, d};
  for (int i = 0; i < 9; ++i) CHECK(f.Update(p[i]) == want[i]);
}

// Independent reference: the state is a function of the run lengths of the input so far.
std::vector<FsmState> Reference(const std::vector<bool>& p, int hold, int release) {
  std::vector<FsmState> out;
  bool deformed = false;
  for (std::size_t t = 0; t < p.size(); ++t) {
    if (!deformed) {
      std::size_t run = 0;
      while (run <= t && p[t - run]) ++run;
      if (run >= static_cast<std::size_t>(hold)) deformed = true;
    } else if (release > 0) {
      std::size_t quiet = 0;
      while (quiet <= t && !p[t - quiet]) ++quiet;
      if (quiet >= static_cast<std::size_t>(release)) deformed = false;
    }
    if (deformed) out.push_back(FsmState::kDeformed);
    else out.push_back(p[t] ? FsmState::kOnHold : FsmState::kUndeformed);
  }
  return out;
}

TEST_CASE("random pulse trains agree with the run-length reference (latched and releasing)") {
  std::mt19937 rng(21);
  for (int trial = 0; trial < 200; ++trial) {
    const int hold = 1 + trial % 4;
    const int release = (trial / 4) % 3;  // 0 = latched
    std::bernoulli_distribution coin(0.3 + 0.4 * ((trial % 7) / 6.0));
    std::vector<bool> p(120);
    for (std::size_t i = 0; i < p.size(); ++i) p[i] = coin(rng);
    const std::vector<FsmState> ref = Reference(p, hold, release);
    DeformationFsm f = Make(hold, release);
    FsmState prev = FsmState::kUndeformed;
    for (std::size_t t = 0; t < p.size(); ++t) {
      const FsmState s = f.Update(p[t]);
      REQUIRE(s == ref[t]);
      CHECK(f.entered_deformed() == (s == FsmState::kDeformed && prev != FsmState::kDeformed));
      prev = s;
    }
  }
}

TEST_CASE("release_frames: back to undeformed after that many quiet frames") {
  DeformationFsm f = In(FsmState::kDeformed, 2);
  CHECK(f.Update(false) == FsmState::kDeformed);
  CHECK(f.Update(true) == FsmState::kDeformed);   // a pulse restarts the quiet count
  CHECK(f.Update(false) == FsmState::kDeformed);
  CHECK(f.Update(false) == FsmState::kUndeformed);
  CHECK(f.Update(true) == FsmState::kOnHold);
}

TEST_CASE("config validation keeps the previous config") {
  DeformationFsm f = Make(2, 0);
  FsmConfig bad;
  bad.hold_frames = 0;
  CHECK(f.Configure(bad).code() == StatusCode::kInvalidArgument);
  bad.hold_frames = 3;
  bad.release_frames = -1;
  CHECK(f.Configure(bad).code() == StatusCode::kInvalidArgument);
  CHECK(f.config().hold_frames == 2);
}

TEST_CASE("Update allocates nothing") {
  DeformationFsm f = Make(3, 0);
  Eigen::internal::set_is_malloc_allowed(false);
  gw::alloc::Scope scope;
  int deformed = 0;
  for (int t = 0; t < 100; ++t) deformed += f.Update(t % 5 != 0) == FsmState::kDeformed;
  const auto allocations = scope.allocations();
  Eigen::internal::set_is_malloc_allowed(true);
  CHECK(deformed > 0);
  CHECK(allocations == 0);
}

}  // namespace
}  // namespace gw
