#include "host/pipeline_host.h"

#include "common/bounded_file.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string_view>
#include <vector>

namespace gw::host {

std::string ShareDir() {
  if (const char* s = std::getenv("GRASPWATCH_SHARE"); s != nullptr && *s != '\0') return s;
  return GW_DEFAULT_SHARE_DIR;
}

Result<std::string> ReadFile(const std::string& path) {
  return files::ReadBoundedFile(path, "file", kMaxTextFileBytes);
}

Result<DeploymentConfig> LoadDeployment(const std::string& config_path) {
  DeploymentConfig base = DefaultDeploymentConfig(ShareDir());
  if (config_path.empty()) return base;
  return LoadConfigFile(config_path, base);
}

Result<std::unique_ptr<PipelineHost>> PipelineHost::Create(const DeploymentConfig& cfg,
                                                           std::string_view urdf_xml) {
  auto host = std::make_unique<PipelineHost>();
  host->cfg_ = cfg;
  std::string text(urdf_xml);
  if (text.empty()) {
    Result<std::string> urdf = ReadFile(cfg.urdf_path);
    if (!urdf.ok()) return urdf.status();
    text = std::move(*urdf);
  }
  Status s = HandModel::Parse(text, host->model_);
  if (!s.ok()) return Status(s.code(), "%s: %s", cfg.urdf_path.c_str(), s.message());
  if (host->model_.skipped_meshes() > 0) {
    // Not silent: the hand filter sees only the box, cylinder and sphere solids, so a link whose
    // collision is a mesh is not cut from the cloud and its points may be taken for the object's.
    std::fprintf(stderr,
                 "graspwatch: warning: %s: %zu <collision> <mesh> elements skipped (only box, cylinder and sphere "
                 "solids are the hand's body)\n",
                 cfg.urdf_path.c_str(), host->model_.skipped_meshes());
  }
  std::vector<std::string_view> tips(cfg.fingertip_links.begin(), cfg.fingertip_links.end());
  GW_RETURN_IF_ERROR(host->model_.SetKeyLinks(tips, cfg.palm_link));

  Arena sizing;
  GW_RETURN_IF_ERROR(host->pipeline_.Init(cfg.pipeline, host->model_, sizing));
  host->arena_bytes_ = sizing.used() + Arena::kSlack;
  host->memory_ = std::make_unique<std::byte[]>(host->arena_bytes_);
  Arena arena(std::span<std::byte>(host->memory_.get(), host->arena_bytes_));
  GW_RETURN_IF_ERROR(host->pipeline_.Init(cfg.pipeline, host->model_, arena));
  host->pipeline_.set_clock(&NowNs);
  return host;
}

std::uint64_t NowNs() {
  return static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                        std::chrono::steady_clock::now().time_since_epoch())
                                        .count());
}

}  // namespace gw::host
