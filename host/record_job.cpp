#include "host/record_job.h"

#include <cerrno>

#include <cstring>

#include <unistd.h>

#include <sys/stat.h>

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "host/simulate_session.h"
#include "openni2/graspwatch_device.h"
#include "openni2/oni_recorder.h"
#include "openni2/openni2_source.h"
#include "recording/session.h"

namespace gw::host {
namespace {


bool RecordHasSuffix(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// A folder or .gwrec that exists is a session, served through the plugin; anything else is an
// OpenNI2 URI or .oni file ("" = the first device).
bool IsSession(const std::string& source) {
  std::error_code ec;
  return !source.empty() && source.find("://") == std::string::npos && !RecordHasSuffix(source, ".oni") &&
         std::filesystem::exists(source, ec);
}

Status RecordSession(const RecordJobOptions& a, const std::string& uri, rec::SessionReader* session) {
  oni2::OpenNi2Options o;
  o.uri = uri;
  o.lossless = true;
  o.playback_speed = -1.0f;  // .oni: as fast as written; a session or sensor runs in real time
  o.depth_unit = a.depth_unit == "100um" ? oni2::DepthUnit::k100Micrometre : oni2::DepthUnit::kMillimetre;
  if (session != nullptr) {
    o.width = session->info().intrinsics.width;
    o.height = session->info().intrinsics.height;
    o.intrinsics = session->info().intrinsics;
  }
  auto src = oni2::OpenNi2Source::Open(o);
  GW_RETURN_IF_ERROR(src.status());
  oni2::OpenNi2Source& s = **src;
  int limit = a.frames;
  if (session != nullptr && (limit <= 0 || limit > static_cast<int>(session->info().frames))) {
    limit = static_cast<int>(session->info().frames);
  }
  if (s.info().is_file && (limit <= 0 || limit > s.info().file_frames)) limit = s.info().file_frames;
  if (limit <= 0) return InvalidArgument("record: --frames N is required for a live sensor");

  rec::SessionInfo info;
  if (session != nullptr) info = session->info();
  info.intrinsics = s.intrinsics();
  info.depth_scale = static_cast<float>(s.depth_units_per_metre());
  info.has_rgb = s.has_color();
  info.frames = static_cast<std::size_t>(limit);
  info.warnings.clear();
  auto writer = rec::CreateSession(a.out, a.force);
  GW_RETURN_IF_ERROR(writer.status());
  GW_RETURN_IF_ERROR((*writer)->Begin(info));
  GW_RETURN_IF_ERROR(s.Start());
  rec::SessionFrame f, from;
  f.depth.resize(static_cast<std::size_t>(s.width()) * static_cast<std::size_t>(s.height()));
  f.rgb.resize(s.has_color() ? f.depth.size() * 3 : 0);
  host::Progress progress("record", static_cast<std::size_t>(limit), a.quiet);
  int n = 0;
  while (n < limit) {
    if (!s.WaitForFrame(3000)) {
      if (s.AtEnd()) break;
      // A session or sensor runs in real time: what the writer could not keep up with is lost.
      return DataLoss("record: %d of %d frames, then none for 3 s (source faster than the writer?)", n, limit);
    }
    oni2::OpenNi2Frame meta;
    bool got = false;
    GW_RETURN_IF_ERROR(s.Read(f.depth, f.rgb, meta, got));
    if (!got) continue;
    f.index = static_cast<std::size_t>(n);
    f.timestamp = static_cast<double>(meta.depth_ts_us) * 1e-6;
    f.joints.clear();
    f.has_truth = false;
    if (session != nullptr) {
      GW_RETURN_IF_ERROR(session->Read(static_cast<std::size_t>(meta.device_index), from));
      f.joints = from.joints;
      f.has_truth = from.has_truth;
      f.truth = from.truth;
    }
    GW_RETURN_IF_ERROR((*writer)->Append(f));
    progress.Update(static_cast<std::size_t>(++n));
  }
  s.Stop();
  if (n < limit) return DataLoss("record: %d of %d frames", n, limit);
  return (*writer)->Finish();
}

}  // namespace

int RecordJob(const RecordJobOptions& a) {
  std::string uri = a.source;
  std::unique_ptr<rec::SessionReader> session;
  if (IsSession(a.source)) {
    auto r = rec::OpenSession(a.source);
    if (!r.ok()) {
      std::fprintf(stderr, "graspwatch record: %s\n", r.status().message());
      return 1;
    }
    session = std::move(r).value();
    uri = std::string(oni2::kUriScheme) + std::filesystem::absolute(a.source).string();
  }
  Status st;
  int recorded = 0;
  if (RecordHasSuffix(a.out, ".oni")) {
    struct stat existing = {};
    if (::stat(a.out.c_str(), &existing) == 0 && (!a.force || !S_ISREG(existing.st_mode))) {
      std::fprintf(stderr, "graspwatch record: %s exists (not overwritten%s)\n", a.out.c_str(),
                   S_ISREG(existing.st_mode) ? "; --force replaces it" : "");
      return 2;
    }
    // OpenNI2 writes the file as it goes: it is named only when complete.
    const std::string partial = a.out + ".partial-" + std::to_string(::getpid());
    oni2::RecordOniOptions o;
    o.uri = uri;
    o.out = partial;
    o.frames = a.frames;
    o.depth_unit = a.depth_unit == "100um" ? oni2::DepthUnit::k100Micrometre : oni2::DepthUnit::kMillimetre;
    st = oni2::RecordOni(o, &recorded);
    if (st.ok() && ::rename(partial.c_str(), a.out.c_str()) != 0) {
      st = Unavailable("cannot rename %s onto %s: %s", partial.c_str(), a.out.c_str(), std::strerror(errno));
    }
    if (!st.ok()) ::unlink(partial.c_str());
  } else {
    st = RecordSession(a, uri, session.get());
  }
  if (!st.ok()) {
    std::fprintf(stderr, "graspwatch record: %s\n", st.message());
    return 1;
  }
  if (!a.quiet && recorded > 0) std::fprintf(stderr, "graspwatch record: %d frames to %s\n", recorded, a.out.c_str());
  return 0;
}

}  // namespace gw::host
