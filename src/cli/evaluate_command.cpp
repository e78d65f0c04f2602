// graspwatch evaluate: replays sessions and scores them as the paper's Table 1.
#include <cstdio>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "cli/evaluation_report.h"
#include "cli/session_replay.h"

namespace gw::cli {
namespace {

struct EvaluateOptions {
  std::vector<std::string> sessions;
  std::string config;
  std::string rule = "truth";
  bool json = false;
};

int Run(const EvaluateOptions& o) {
  EvaluationReport report;
  report.rule = o.rule == "paper" ? ScoreRule::kPaper : ScoreRule::kTruth;
  int failures = 0;
  for (std::size_t k = 0; k < o.sessions.size(); ++k) {
    const std::string& path = o.sessions[k];
    std::fprintf(stderr, "evaluate: [%zu/%zu] %s\n", k + 1, o.sessions.size(), path.c_str());
    Result<std::unique_ptr<SessionReplay>> replay = SessionReplay::Open(path, o.config);
    Status s = replay.status();
    if (s.ok()) s = (*replay)->Run([](const ReplayFrame&) {});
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
  }
  std::fputs(o.json ? FormatJson(report).c_str() : FormatTable(report).c_str(), stdout);
  return failures ? 1 : 0;
}

}  // namespace

void AddEvaluateCommand(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("evaluate", "Replay sessions and score them (paper Eq. 16-18, Table 1)");
  auto o = std::make_shared<EvaluateOptions>();
  cmd->add_option("sessions", o->sessions, "TUM-style folders or .gwrec files")->required();
  cmd->add_option("--config,-c", o->config, "YAML configuration (default: built-in)");
  cmd->add_option("--rule", o->rule, "truth: against truth.csv 'deformed'; paper: a step at the onset of hand motion")
      ->capture_default_str()->check(CLI::IsMember({"truth", "paper"}));
  cmd->add_flag("--json", o->json, "one JSON object instead of the table");
  cmd->callback([o, &exit_code] { exit_code = Run(*o); });
}

}  // namespace gw::cli
