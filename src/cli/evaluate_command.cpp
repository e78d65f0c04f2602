// graspwatch evaluate (host/evaluate_job.h): the command line parsed into its options, nothing else.
#include <memory>

#include "cli/commands.h"
#include "host/evaluate_job.h"

namespace gw::cli {

void AddEvaluateCommand(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("evaluate", "Replay sessions and score them (paper Eq. 16-18, Table 1)");
  auto o = std::make_shared<host::EvaluateJobOptions>();
  cmd->add_option("sessions", o->sessions, "TUM-style folders or .gwrec files")->required();
  cmd->add_option("--config,-c", o->config, "YAML configuration (default: built-in)")->check(kNonEmptyPath);
  cmd->add_option("--rule", o->rule,
                  "truth: against truth.csv 'deformed'; paper: a step at the onset of hand motion; both: two tables")
      ->capture_default_str()->check(CLI::IsMember({"truth", "paper", "both"}));
  cmd->add_flag("--json", o->json, "one JSON object instead of the table");
  cmd->add_option("--json-file", o->json_file, "also write the JSON object to this file");
  cmd->callback([o, &exit_code] { exit_code = host::EvaluateJob(*o); });
}

}  // namespace gw::cli
