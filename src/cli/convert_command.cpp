// graspwatch convert: a session from one form to the other (TUM-style folder <-> .gwrec).
#include <cstdio>
#include <string>

#include "cli/commands.h"
#include "host/simulate_session.h"
#include "recording/session.h"

namespace gw::cli {
namespace {

Status Convert(const std::string& in, const std::string& out, bool quiet) {
  Result<std::unique_ptr<rec::SessionReader>> reader = rec::OpenSession(in);
  GW_RETURN_IF_ERROR(reader.status());
  Result<std::unique_ptr<rec::SessionWriter>> writer = rec::CreateSession(out);
  GW_RETURN_IF_ERROR(writer.status());
  const rec::SessionInfo& info = (*reader)->info();
  for (const std::string& w : info.warnings) std::fprintf(stderr, "graspwatch convert: warning: %s\n", w.c_str());
  GW_RETURN_IF_ERROR((*writer)->Begin(info));
  rec::SessionFrame frame;
  host::Progress progress("convert", info.frames, quiet);
  for (std::size_t i = 0; i < info.frames; ++i) {
    GW_RETURN_IF_ERROR((*reader)->Read(i, frame));
    frame.index = i;
    GW_RETURN_IF_ERROR((*writer)->Append(frame));
    progress.Update(i + 1);
  }
  return (*writer)->Finish();
}

}  // namespace

void AddConvertCommand(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("convert", "Convert a session: TUM-style folder <-> FILE.gwrec");
  auto in = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto quiet = std::make_shared<bool>(false);
  cmd->add_option("input", *in, "folder or FILE.gwrec")->required();
  cmd->add_option("output", *out, "FILE.gwrec or a new folder")->required();
  cmd->add_flag("--quiet,-q", *quiet, "no progress");
  cmd->callback([in, out, quiet, &exit_code] {
    Status s = Convert(*in, *out, *quiet);
    if (!s.ok()) std::fprintf(stderr, "graspwatch convert: %s\n", s.message());
    exit_code = s.ok() ? 0 : 1;
  });
}

}  // namespace gw::cli
