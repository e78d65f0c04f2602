#include "host/evaluate_job.h"

#include <cstdio>
#include <string>
#include <vector>

#include "host/evaluation_report.h"
#include "host/session_replay.h"

namespace gw::host {
namespace {


}  // namespace

int EvaluateJob(const EvaluateJobOptions& o) {
  // One replay per session, scored under one rule or both (--rule both: the truth table, then
  // the paper's).
  EvaluationReport report, paper;
  report.rule = o.rule == "paper" ? ScoreRule::kPaper : ScoreRule::kTruth;
  paper.rule = ScoreRule::kPaper;
  const bool both = o.rule == "both";
  int failures = 0;
  for (std::size_t k = 0; k < o.sessions.size(); ++k) {
    const std::string& path = o.sessions[k];
    std::fprintf(stderr, "evaluate: [%zu/%zu] %s\n", k + 1, o.sessions.size(), path.c_str());
    Result<std::unique_ptr<host::SessionReplay>> replay = host::SessionReplay::Open(path, o.config);
    Status s = replay.status();
    if (s.ok()) {
      for (const std::string& w : (*replay)->info().warnings)
        std::fprintf(stderr, "graspwatch evaluate: %s: warning: %s\n", path.c_str(), w.c_str());
      s = (*replay)->Run([](const host::ReplayFrame&) {});
      if (s.ok() && (*replay)->refused_frames() > 0) {
        // Scored without them, and the evaluation is not clean (exit 1).
        std::fprintf(stderr, "graspwatch evaluate: %s: %zu frames not processed, their joints beyond the hand's limits (first: %s)\n",
                     path.c_str(), (*replay)->refused_frames(), (*replay)->first_refusal().c_str());
        ++failures;
      }
    }
    Result<SessionScore> score = s.ok() ? ScoreSession((*replay)->scored(), report.rule, (*replay)->motion_onset())
                                        : Result<SessionScore>(s);
    if (!score.ok()) {
      std::fprintf(stderr, "graspwatch evaluate: %s: %s\n", path.c_str(), score.status().message());
      ++failures;
      continue;
    }
    if ((*replay)->scored().empty() || (*score).scored == 0)
      std::fprintf(stderr, "graspwatch evaluate: warning: %s has no truth.csv rows: not scored\n", path.c_str());
    AddSession(report, SessionResult{path, (*replay)->label(), (*replay)->info().scenario, *score, (*replay)->mean_ms()});
    if (both) {
      Result<SessionScore> p = ScoreSession((*replay)->scored(), ScoreRule::kPaper, (*replay)->motion_onset());
      if (p.ok()) AddSession(paper, SessionResult{path, (*replay)->label(), (*replay)->info().scenario, *p, (*replay)->mean_ms()});
      else std::fprintf(stderr, "graspwatch evaluate: %s: rule paper: %s\n", path.c_str(), p.status().message());
    }
  }
  const std::string json = FormatJson(report);
  if (o.json) {
    std::fputs(json.c_str(), stdout);
  } else {
    std::fputs(FormatTable(report).c_str(), stdout);
    if (both) {
      const std::string t = FormatTable(paper);
      std::fputs(("\n" + t.substr(t.find("\n\n") + 2)).c_str(), stdout);  // the pooled part
    }
  }
  if (!o.json_file.empty()) {
    std::FILE* f = std::fopen(o.json_file.c_str(), "w");
    if (f == nullptr || std::fputs(json.c_str(), f) < 0 || std::fclose(f) != 0) {
      std::fprintf(stderr, "graspwatch evaluate: cannot write %s\n", o.json_file.c_str());
      return 2;
    }
  }
  return failures ? 1 : 0;
}

}  // namespace gw::host
