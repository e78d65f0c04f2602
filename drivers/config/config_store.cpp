#include "config/config_store.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <sstream>

#include "service/config_fields.h"

namespace gw {
namespace {

Status OsError(const char* what, const std::string& path, int err) {
  return Unavailable("config store: %s %s: %s", what, path.c_str(), std::strerror(err));
}

std::string DirOf(const std::string& path) {
  const std::size_t slash = path.rfind('/');
  if (slash == std::string::npos) return ".";
  if (slash == 0) return "/";
  return path.substr(0, slash);
}

}  // namespace

Status WriteFileAtomically(const std::string& path, std::string_view contents) {
  const std::string dir = DirOf(path);
  const std::string base = path.substr(path.rfind('/') == std::string::npos ? 0 : path.rfind('/') + 1);
  if (base.empty()) return InvalidArgument("config store: %s names no file", path.c_str());
  const std::string tmp = dir + "/." + base + ".tmp-" + std::to_string(::getpid());
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return OsError("open", tmp, errno);
  auto fail = [&](const char* what, const std::string& p) {
    const int err = errno;
    ::close(fd);
    ::unlink(tmp.c_str());
    return OsError(what, p, err);
  };
  std::size_t done = 0;
  while (done < contents.size()) {
    const ssize_t n = ::write(fd, contents.data() + done, contents.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      return fail("write", tmp);
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) return fail("fsync", tmp);
  if (::close(fd) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    return OsError("close", tmp, err);
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    return OsError("rename to", path, err);
  }
  // The rename is durable only once the folder's entry is on disk.
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd < 0) return OsError("open folder", dir, errno);
  const int rc = ::fsync(dfd);
  const int err = errno;
  ::close(dfd);
  if (rc != 0) return OsError("fsync folder", dir, err);
  return Status::Ok();
}

Status SaveConfigYaml(const DeploymentConfig& cfg, const std::string& path) {
  return WriteFileAtomically(path, DumpConfig(cfg));
}

Status SaveConfigYaml(const PipelineConfig& cfg, const std::string& path) {
  // DumpConfig is the one writer of the key table; drop its hand lines that are not pipeline
  // fields (urdf, fingertips, palm), keep hand.camera_T_base; drop the run settings' section.
  DeploymentConfig d;
  d.pipeline = cfg;
  d.urdf_path = "-";
  d.fingertip_links = {"-"};
  d.palm_link = "-";
  std::istringstream in(DumpConfig(d));
  std::string out;
  std::string line;
  bool in_sensor = false;
  while (std::getline(in, line)) {
    if (!line.empty() && line[0] != ' ') in_sensor = line == "sensor:";
    if (in_sensor) continue;
    if (line.rfind("  urdf: ", 0) == 0 || line.rfind("  fingertips: ", 0) == 0 || line.rfind("  palm: ", 0) == 0) continue;
    out += line;
    out += '\n';
  }
  return WriteFileAtomically(path, out);
}

Status PersistToConfigStore(const PipelineConfig& cfg, const RunSettings& settings, void* ctx) {
  auto* store = static_cast<ConfigStore*>(ctx);
  if (store == nullptr) return InvalidArgument("config store: no store given");
  DeploymentConfig next = store->deployment;
  next.pipeline = cfg;
  next.run = settings;
  GW_RETURN_IF_ERROR(SaveConfigYaml(next, store->path));
  store->deployment = next;
  return Status::Ok();
}

Status PersistChangedFields(const PipelineConfig& candidate, const RunSettings& candidate_settings, void* ctx) {
  auto* s = static_cast<ChangedFieldsStore*>(ctx);
  if (s == nullptr || s->live == nullptr || s->live_settings == nullptr) {
    return InvalidArgument("config store: no store or no running configuration given");
  }
  PipelineConfig merged = s->store.deployment.pipeline;
  RunSettings merged_settings = s->store.deployment.run;
  for (const service::ConfigFieldInfo& f : service::ConfigFields()) {
    const service::FieldValue a = service::ReadField(f, *s->live, *s->live_settings);
    const service::FieldValue b = service::ReadField(f, candidate, candidate_settings);
    if (a.real == b.real && a.integer == b.integer && a.flag == b.flag) continue;
    service::CopyField(f, candidate, candidate_settings, merged, merged_settings);
  }
  Status valid = ValidatePipelineConfig(merged);
  if (valid.ok()) valid = ValidateRunSettings(merged_settings);
  if (!valid.ok()) {
    return Status(valid.code(), "%s: the merged file would be invalid: %s", s->store.path.c_str(), valid.message());
  }
  return PersistToConfigStore(merged, merged_settings, &s->store);
}

}  // namespace gw
