// The evaluation report pools sessions per object name, whatever the name, and reports the
// median onset of the first deformed event against the truth.
#include "host/evaluation_report.h"

#include <doctest/doctest.h>

#include <cmath>
#include <string>
#include <vector>

namespace gw::host {
namespace {

// n frames, truth deformed from truth_on (-1: never), a deformed event at event_on (-1: none)
// and predicted deformed from then on; contact from frame 10.
SessionResult Session(const std::string& object, int n, int truth_on, int event_on) {
  std::vector<ScoredFrame> v(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    ScoredFrame& f = v[static_cast<std::size_t>(i)];
    f.has_truth = true;
    f.truth_contact = i >= 10;
    f.truth_in_hand = i >= 10;
    f.truth_deformed = truth_on >= 0 && i >= truth_on;
    f.predicted_deformed = event_on >= 0 && i >= event_on;
    f.event_deformed = i == event_on;
  }
  Result<SessionScore> s = ScoreSession(v, ScoreRule::kTruth, 5);
  REQUIRE(s.ok());
  SessionResult r;
  r.path = object + "_" + std::to_string(event_on);
  r.object = object;
  r.scenario = "grasp";
  r.score = *s;
  return r;
}

}  // namespace

TEST_CASE("a new object name is pooled on its own; a never-deformed object has no sensitivity") {
  EvaluationReport r;
  AddSession(r, Session("sponge", 100, 40, 43));
  AddSession(r, Session("block", 100, -1, -1));  // rigid control, detector quiet
  AddSession(r, Session("block", 100, -1, 60));  // rigid control, one deformed event
  REQUIRE(r.objects.count("block") == 1);
  const PooledScore& block = r.objects.at("block");
  CHECK(block.sessions == 2);
  CHECK(block.confusion.tp == 0);
  CHECK(block.confusion.fn == 0);
  CHECK(block.confusion.fp == 40);   // frames 60..99 of the second session
  CHECK(block.confusion.tn == 160);
  CHECK(std::isnan(block.confusion.sensitivity()));
  CHECK(block.confusion.specificity() == doctest::Approx(160.0 / 200.0));
  CHECK(block.confusion.accuracy() == doctest::Approx(160.0 / 200.0));
  CHECK(block.deformation_events == 1);
  CHECK(block.early_deformation_events == 1);  // in contact, no truth onset: never right
  CHECK(std::isnan(block.deformation_event_latency_median()));
  const std::string json = FormatJson(r);
  CHECK(json.find("\"block\": {\"sessions\": 2, \"sensitivity\": null, \"specificity\": 0.800, \"accuracy\": 0.800") !=
        std::string::npos);
  CHECK(json.find("\"deformation_event_latency_median_frames\": null") != std::string::npos);
  // Per session too, so a script can pool sessions its own way (e.g. per hand).
  CHECK(json.find("\"path\": \"block_60\", \"object\": \"block\", \"scenario\": \"grasp\", \"frames\": 100, "
                  "\"scored\": 100, \"sensitivity\": null, \"specificity\": 0.600, \"accuracy\": 0.600, "
                  "\"tp\": 0, \"tn\": 60, \"fp\": 40, \"fn\": 0") != std::string::npos);
  CHECK(FormatTable(r).find("block") != std::string::npos);
}

TEST_CASE("deformed event latency: first event minus the truth's first deformed frame, median per object") {
  EvaluationReport r;
  AddSession(r, Session("glass", 100, 40, 43));  // +3
  AddSession(r, Session("glass", 100, 50, 45));  // -5 (early)
  AddSession(r, Session("glass", 100, 30, 40));  // +10
  AddSession(r, Session("glass", 100, 30, -1));  // missed: no latency
  const PooledScore& g = r.objects.at("glass");
  REQUIRE(g.deformation_event_latencies.size() == 3);
  CHECK(g.deformation_event_latency_median() == 3.0);
  AddSession(r, Session("glass", 100, 30, 38));  // +8: even count, mean of 3 and 8
  CHECK(r.objects.at("glass").deformation_event_latency_median() == 5.5);
  CHECK(r.overall.deformation_event_latency_median() == 5.5);
  const std::string json = FormatJson(r);
  CHECK(json.find("\"deformation_event_latency_median_frames\": 5.5") != std::string::npos);
  CHECK(json.find("\"truth_deformed_frame\": 50, \"first_deformation_event_frame\": 45, "
                  "\"deformation_event_latency_frames\": -5") != std::string::npos);
}

}  // namespace gw::host
