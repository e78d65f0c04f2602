// graspwatch sensors (host/sensors_job.h): the command, nothing else.
#include "cli/commands.h"
#include "host/sensors_job.h"

namespace gw::cli {

void AddSensorsCommand(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("sensors", "List the RGB-D sensors: OpenNI2 devices and supported USB sensors");
  cmd->callback([&exit_code] { exit_code = host::ListSensors(); });
}

}  // namespace gw::cli
