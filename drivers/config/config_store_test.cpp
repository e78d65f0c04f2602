#include "config/config_store.h"

#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>

namespace gw {
namespace {

namespace fs = std::filesystem;

struct TempDir {
  fs::path dir;
  TempDir() {
    dir = fs::temp_directory_path() / ("gw_store_test_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  ~TempDir() { fs::remove_all(dir); }
};

std::string Read(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

PipelineConfig Tuned() {
  PipelineConfig c;
  c.curvature.radius = 0.0317f;
  c.signature.bins = 48;
  c.signature.polynomial = false;
  c.delta.delta = 0.0023f;
  c.delta.alpha = 3;
  c.workspace.leaf_fraction = 0.0731f;
  c.table.ransac.seed = 4000000000u;
  c.capacity.max_voxels = 54321;
  c.camera_T_base.translation() = Eigen::Vector3f(0.1f, -0.2f, 0.7f);
  return c;
}

TEST_CASE("a saved deployment config loads back identically") {
  TempDir t;
  DeploymentConfig d = DefaultDeploymentConfig("/opt/graspwatch/share");
  d.pipeline = Tuned();
  const std::string path = (t.dir / "graspwatch.yaml").string();
  REQUIRE(SaveConfigYaml(d, path).ok());
  const Result<DeploymentConfig> back = LoadConfigFile(path, DefaultDeploymentConfig("/elsewhere"));
  REQUIRE_MESSAGE(back.ok(), back.status().message());
  CHECK(DumpConfig(*back) == DumpConfig(d));  // every key of the table, the hand and the rig
  CHECK(back->pipeline.curvature.radius == 0.0317f);
  CHECK(back->pipeline.table.ransac.seed == 4000000000u);
  CHECK(back->urdf_path == d.urdf_path);
  CHECK(back->pipeline.camera_T_base.translation().isApprox(Eigen::Vector3f(0.1f, -0.2f, 0.7f)));
  // No temporary file is left behind.
  int files = 0;
  for (const auto& e : fs::directory_iterator(t.dir)) {
    (void)e;
    ++files;
  }
  CHECK(files == 1);
}

TEST_CASE("a saved pipeline config loads back identically over any base, keeping the base's hand") {
  TempDir t;
  const std::string path = (t.dir / "pipeline.yaml").string();
  const PipelineConfig tuned = Tuned();
  REQUIRE(SaveConfigYaml(tuned, path).ok());
  const std::string text = Read(path);
  CHECK(text.find("urdf") == std::string::npos);
  CHECK(text.find("camera_T_base") != std::string::npos);
  CHECK(text.find("sensor:") == std::string::npos);
  DeploymentConfig base = DefaultDeploymentConfig("/x");
  base.palm_link = "my_palm";
  base.run.sensor.stall_ms = 321;
  const Result<DeploymentConfig> back = LoadConfigFile(path, base);
  REQUIRE_MESSAGE(back.ok(), back.status().message());
  DeploymentConfig expect = base;
  expect.pipeline = tuned;
  CHECK(DumpConfig(*back) == DumpConfig(expect));
  CHECK(back->palm_link == "my_palm");
  CHECK(back->run.sensor.stall_ms == 321);
}

TEST_CASE("the persist hook saves the candidate into the store's file") {
  TempDir t;
  ConfigStore store{(t.dir / "g.yaml").string(), DefaultDeploymentConfig("/s")};
  PipelineConfig c = Tuned();
  RunSettings r;
  r.sensor.stall_ms = 450;
  REQUIRE(PersistToConfigStore(c, r, &store).ok());
  CHECK(store.deployment.pipeline.signature.bins == 48);
  CHECK(store.deployment.run.sensor.stall_ms == 450);
  const Result<DeploymentConfig> back = LoadConfigFile(store.path, DefaultDeploymentConfig("/s"));
  REQUIRE(back.ok());
  CHECK(back->pipeline.signature.bins == 48);
  CHECK(back->run.sensor.stall_ms == 450);
  // A failing save leaves the store's copy as it was.
  ConfigStore bad{(t.dir / "missing" / "g.yaml").string(), DefaultDeploymentConfig("/s")};
  c.signature.bins = 20;
  CHECK_FALSE(PersistToConfigStore(c, r, &bad).ok());
  CHECK(bad.deployment.pipeline.signature.bins == 32);
  CHECK(bad.deployment.run.sensor.stall_ms == 200);
  CHECK(PersistToConfigStore(c, r, nullptr).code() == StatusCode::kInvalidArgument);
}

TEST_CASE("errors name the path and the errno text; the old file survives") {
  TempDir t;
  const std::string missing = (t.dir / "no_such_dir" / "g.yaml").string();
  Status s = WriteFileAtomically(missing, "x: 1\n");
  CHECK(s.code() == StatusCode::kUnavailable);
  CHECK(std::string(s.message()).find("no_such_dir") != std::string::npos);
  CHECK(std::string(s.message()).find("No such file or directory") != std::string::npos);
  // Target is a non-empty folder: the rename fails, the folder is untouched, no temp file left.
  const fs::path target = t.dir / "occupied";
  fs::create_directories(target / "inside");
  s = WriteFileAtomically(target.string(), "x: 1\n");
  CHECK(s.code() == StatusCode::kUnavailable);
  CHECK(std::string(s.message()).find("rename") != std::string::npos);
  CHECK(fs::is_directory(target / "inside"));
  int files = 0;
  for (const auto& e : fs::directory_iterator(t.dir)) {
    (void)e;
    ++files;
  }
  CHECK(files == 1);
  // Replacing an existing file.
  const std::string path = (t.dir / "f.txt").string();
  REQUIRE(WriteFileAtomically(path, "old\n").ok());
  REQUIRE(WriteFileAtomically(path, "new\n").ok());
  CHECK(Read(path) == "new\n");
  CHECK(WriteFileAtomically((t.dir / "").string(), "x").code() == StatusCode::kInvalidArgument);
}

TEST_CASE("PersistChangedFields writes only the fields the write changed, keeping the file's own values") {
  TempDir t;
  // The file: its own curvature radius and stall threshold.
  DeploymentConfig file = DefaultDeploymentConfig("/s");
  file.pipeline.curvature.radius = 0.021f;
  file.run.sensor.stall_ms = 333;
  // Running: the file's values, but the source replaced the camera (a simulated one).
  PipelineConfig live = file.pipeline;
  live.intrinsics.fx = 611.0f;
  live.intrinsics.width = 320;
  RunSettings live_run = file.run;
  ChangedFieldsStore store{{(t.dir / "g.yaml").string(), file}, &live, &live_run};
  // The write: signature.bins and sensor.stall_ms changed, the simulated camera still in it.
  PipelineConfig cand = live;
  cand.signature.bins = 40;
  RunSettings cand_run = live_run;
  cand_run.sensor.stall_ms = 450;
  REQUIRE(PersistChangedFields(cand, cand_run, &store).ok());
  const Result<DeploymentConfig> back = LoadConfigFile(store.store.path, DefaultDeploymentConfig("/s"));
  REQUIRE(back.ok());
  CHECK(back->pipeline.signature.bins == 40);                       // written
  CHECK(back->run.sensor.stall_ms == 450);                          // written
  CHECK(back->pipeline.curvature.radius == doctest::Approx(0.021)); // the file's own, kept
  CHECK(back->pipeline.intrinsics.fx == file.pipeline.intrinsics.fx);  // the camera did not leak
  CHECK(back->pipeline.intrinsics.width == file.pipeline.intrinsics.width);
  // A change that makes the merged file invalid writes nothing.
  const std::string before = Read(store.store.path);
  PipelineConfig bad = live;
  bad.signature.bins = 0;
  const Status s = PersistChangedFields(bad, live_run, &store);
  CHECK_FALSE(s.ok());
  CHECK(std::string(s.message()).find("merged file would be invalid") != std::string::npos);
  CHECK(Read(store.store.path) == before);
  CHECK(PersistChangedFields(cand, cand_run, nullptr).code() == StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace gw
