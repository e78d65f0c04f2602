// graspwatch service (host/service_job.h): the command line parsed into its options, nothing else.
#include <memory>

#include "cli/commands.h"
#include "host/service_job.h"

namespace gw::cli {

void AddServiceCommand(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand(
      "service", "Tester for a running module's service channel (ISO-TP): get-config, set KEY=VALUE..., "
                 "diagnostics, maintenance on|off, fields");
  auto o = std::make_shared<host::ServiceJobOptions>();
  cmd->add_option("action", o->action, "get-config | set | diagnostics | maintenance | fields")->required();
  cmd->add_option("args", o->args, "set: KEY=VALUE ... (keys as in the YAML config); maintenance: on|off");
  cmd->add_option("--can", o->iface, "SocketCAN interface the module is on, e.g. can0");
  cmd->add_option("--request-id", o->request_id, "the module's service request id (default 0x7A0)")
      ->check(CLI::Range(0u, 0x7FFu));
  cmd->add_option("--response-id", o->response_id, "the module's service response id (default 0x7A8)")
      ->check(CLI::Range(0u, 0x7FFu));
  cmd->add_option("--timeout-ms", o->timeout_ms, "how long to wait for the answer (default 1000)")
      ->check(CLI::Range(1, 60000));
  cmd->callback([o, &exit_code] { exit_code = host::ServiceJob(*o); });
}

}  // namespace gw::cli
