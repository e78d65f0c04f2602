#include "host/convert_job.h"

#include <cstdio>
#include <string>

#include "host/simulate_session.h"
#include "recording/session.h"

namespace gw::host {
Status ConvertSession(const std::string& in, const std::string& out, bool quiet, bool overwrite) {
  Result<std::unique_ptr<rec::SessionReader>> reader = rec::OpenSession(in);
  GW_RETURN_IF_ERROR(reader.status());
  Result<std::unique_ptr<rec::SessionWriter>> writer = rec::CreateSession(out, overwrite);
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

}  // namespace gw::host
