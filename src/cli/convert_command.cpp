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
  cmd->add_option("input", *in, "folder or FILE.gwrec")->required();
  cmd->add_option("output", *out, "FILE.gwrec or a new folder")->required();
  cmd->add_flag("--quiet,-q", *quiet, "no progress");
  cmd->callback([in, out, quiet, &exit_code] {
    Status s = host::ConvertSession(*in, *out, *quiet);
    if (!s.ok()) std::fprintf(stderr, "graspwatch convert: %s\n", s.message());
    exit_code = s.ok() ? 0 : 1;
  });
}

}  // namespace gw::cli
