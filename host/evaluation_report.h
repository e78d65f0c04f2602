#pragma once
/// \file
/// `graspwatch evaluate`: replays sessions, scores each (app/session_score.h) and pools them
/// per object and overall, like the paper's Table 1; as a text table or one JSON object.

#include <map>
#include <string>
#include <vector>

#include "app/session_score.h"

namespace gw::host {

struct SessionResult {
  std::string path;
  std::string object;
  std::string scenario;
  SessionScore score;
  double mean_ms = 0.0;
};

/// Pooled over sessions: confusion counts summed (Eq. 16-18 on all their frames), latencies
/// averaged over the sessions that have them, alarms summed.
struct PooledScore {
  int sessions = 0;
  Confusion confusion;
  int onset_sessions = 0;
  double onset_latency_mean = 0.0;
  int onset_latency_max = 0;
  int releases = 0;              ///< sessions where the object left the hand
  int contact_loss_detected = 0;
  double contact_loss_latency_mean = 0.0;   ///< vs the truth release
  int contact_loss_after_i_zero_max = 0;    ///< vs I -> 0 (the goal: <= 2)
  int false_deformation_events = 0;
  int early_deformation_events = 0;
  int false_contact_loss_events = 0;
  int deformation_events = 0;
  /// Per session with both: first deformed event - truth's first deformed frame (frames).
  std::vector<int> deformation_event_latencies;
  /// Median of deformation_event_latencies (mean of the middle two for an even count); NaN
  /// when there is none.
  [[nodiscard]] double deformation_event_latency_median() const;
  void Add(const SessionScore& s);
};

struct EvaluationReport {
  ScoreRule rule = ScoreRule::kTruth;
  std::vector<SessionResult> sessions;
  std::map<std::string, PooledScore> objects;
  PooledScore overall;
};

/// Scores one replayed session into the report.
void AddSession(EvaluationReport& report, SessionResult result);

std::string FormatTable(const EvaluationReport& report);
/// {"rule": ..., "objects": {"sponge": {"sensitivity": ..., ...}}, "overall": {...},
///  "sessions": [{"path": ..., "object": ..., ...}]}; undefined metrics are null (an object
/// that is never deformed, e.g. a rigid control, has sensitivity null). Objects are whatever
/// names the sessions carry, each pooled on its own.
std::string FormatJson(const EvaluationReport& report);

}  // namespace gw::host
