// graspwatch replay: runs the pipeline on every frame of a recorded session, printing each
// event as it happens; optionally the per-frame CSV and the event lines to files.
#include <cstdio>
#include <fstream>
#include <string>

#include "cli/commands.h"
#include "cli/replay_csv.h"
#include "cli/session_replay.h"

namespace gw::cli {
namespace {

struct ReplayOptions {
  std::string session;
  std::string config;
  std::string csv;
  std::string events;
  bool quiet = false;
};

int Run(const ReplayOptions& o) {
  Result<std::unique_ptr<SessionReplay>> replay = SessionReplay::Open(o.session, o.config);
  if (!replay.ok()) {
    std::fprintf(stderr, "graspwatch replay: %s\n", replay.status().message());
    return 2;
  }
  SessionReplay& r = **replay;
  for (const std::string& w : r.info().warnings) std::fprintf(stderr, "graspwatch replay: warning: %s\n", w.c_str());
  std::ofstream csv, events;
  if (!o.csv.empty()) {
    csv.open(o.csv);
    if (!csv) {
      std::fprintf(stderr, "graspwatch replay: cannot write %s\n", o.csv.c_str());
      return 2;
    }
    csv << ReplayCsvHeader();
  }
  if (!o.events.empty()) {
    events.open(o.events);
    if (!events) {
      std::fprintf(stderr, "graspwatch replay: cannot write %s\n", o.events.c_str());
      return 2;
    }
  }
  Status s = r.Run([&](const ReplayFrame& f) {
    if (csv.is_open()) csv << ReplayCsvRow(f);
    for (const GraspEvent& e : f.out->events) {
      const std::string line = EventLine(f.timestamp, e);
      if (!o.quiet) std::printf("%s\n", line.c_str());
      if (events.is_open()) events << line << '\n';
    }
  });
  if (!s.ok()) {
    std::fprintf(stderr, "graspwatch replay: %s: %s\n", o.session.c_str(), s.message());
    return 1;
  }
  if ((csv.is_open() && !csv.flush()) || (events.is_open() && !events.flush())) {
    std::fprintf(stderr, "graspwatch replay: write error\n");
    return 1;
  }
  if (!o.quiet)
    std::printf("replayed %zu frames of %s, pipeline %.2f ms/frame mean\n", r.scored().size(), o.session.c_str(),
                r.mean_ms());
  return 0;
}

}  // namespace

void AddReplayCommand(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("replay", "Run the pipeline on a recorded session (folder or .gwrec)");
  auto o = std::make_shared<ReplayOptions>();
  cmd->add_option("session", o->session, "TUM-style folder or FILE.gwrec")->required();
  cmd->add_option("--config,-c", o->config, "YAML configuration (default: built-in)");
  cmd->add_option("--csv", o->csv, "write one CSV row per frame (columns: see README)");
  cmd->add_option("--events", o->events, "write the event lines to this file");
  cmd->add_flag("--quiet,-q", o->quiet, "print nothing but errors");
  cmd->callback([o, &exit_code] { exit_code = Run(*o); });
}

}  // namespace gw::cli
