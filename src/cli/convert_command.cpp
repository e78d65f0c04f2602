// graspwatch convert (host/convert_job.h): the command line parsed, nothing else.
#include <cstdio>
#include <memory>
#include <string>

#include "cli/commands.h"
#include "host/convert_job.h"

namespace gw::cli {

void AddConvertCommand(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("convert", "Convert a session: TUM-style folder <-> FILE.gwrec");
  auto in = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto quiet = std::make_shared<bool>(false);
  auto force = std::make_shared<bool>(false);
  cmd->add_option("input", *in, "folder or FILE.gwrec")->required();
  cmd->add_option("output", *out, "FILE.gwrec or a new folder (an existing file only with --force; a folder must be new or empty)")->required();
  cmd->add_flag("--quiet,-q", *quiet, "no progress");
  cmd->add_flag("--force", *force, "replace an existing FILE.gwrec");
  cmd->callback([in, out, quiet, force, &exit_code] {
    Status s = host::ConvertSession(*in, *out, *quiet, *force);
    if (!s.ok()) std::fprintf(stderr, "graspwatch convert: %s\n", s.message());
    // A refused input or output (missing, malformed, exists) is a usage error: 2.
    exit_code = s.ok() ? 0 : (s.code() == StatusCode::kInvalidArgument || s.code() == StatusCode::kFailedPrecondition) ? kUsageExit : 1;
  });
}

}  // namespace gw::cli
