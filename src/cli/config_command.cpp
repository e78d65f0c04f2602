#include <cstdio>
#include <string>

#include "cli/commands.h"
#include "host/pipeline_host.h"

namespace gw::cli {

void AddConfigCommand(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("config", "Print the configuration in force, or check a file");
  auto path = std::make_shared<std::string>();
  cmd->add_option("--file,-c", *path, "YAML configuration to check and print (default: built-in)")->check(kNonEmptyPath);
  cmd->callback([path, &exit_code] {
    Result<DeploymentConfig> cfg = host::LoadDeployment(*path);
    if (!cfg.ok()) {
      std::fprintf(stderr, "graspwatch config: %s\n", cfg.status().message());
      exit_code = 2;
      return;
    }
    Result<std::unique_ptr<host::PipelineHost>> host = host::PipelineHost::Create(*cfg);
    if (!host.ok()) {
      std::fprintf(stderr, "graspwatch config: %s\n", host.status().message());
      exit_code = 2;
      return;
    }
    std::fputs(DumpConfig(*cfg).c_str(), stdout);
    std::printf("# valid: hand %s, %zu actuated joints, arena %zu bytes\n", cfg->urdf_path.c_str(),
                (*host)->model().num_actuated(), (*host)->arena_bytes());
  });
}

}  // namespace gw::cli
