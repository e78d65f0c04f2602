#include "config/yaml_config.h"

#include <doctest/doctest.h>

#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

namespace gw {
namespace {

DeploymentConfig Base() { return DefaultDeploymentConfig("/share"); }

TEST_CASE("defaults dump and parse back to the same configuration") {
  const DeploymentConfig base = Base();
  const std::string text = DumpConfig(base);
  Result<DeploymentConfig> back = ParseConfig(text, "", DeploymentConfig{});
  REQUIRE_MESSAGE(back.ok(), back.status().message());
  CHECK(DumpConfig(*back) == text);
  CHECK(back->urdf_path == "/share/hands/allegro_hand_v4_right.urdf");
}

TEST_CASE("values override, relative paths resolve against the config folder") {
  Result<DeploymentConfig> c = ParseConfig(
      "camera: {fx: 500, depth_scale: 5000}\ncurvature:\n  radius: 0.02\n"
      "hand:\n  urdf: my.urdf\n  fingertips: [a, b]\n  palm: p\n",
      "/etc/gw", Base());
  REQUIRE_MESSAGE(c.ok(), c.status().message());
  CHECK(c->pipeline.intrinsics.fx == 500.0f);
  CHECK(c->pipeline.depth_scale == 5000.0f);
  CHECK(c->pipeline.curvature.radius == doctest::Approx(0.02f));
  CHECK(c->urdf_path == "/etc/gw/my.urdf");
  CHECK(c->fingertip_links.size() == 2);
  CHECK(c->pipeline.intrinsics.fy == 525.0f);  // untouched default
  // The fingertip indentation channel (contact.indent_depth, 0 = off).
  Result<DeploymentConfig> d = ParseConfig("contact: {indent_depth: 0.004}\n", "", Base());
  REQUIRE_MESSAGE(d.ok(), d.status().message());
  CHECK(d->pipeline.contact.indent_depth == doctest::Approx(0.004f));
  CHECK(Base().pipeline.contact.indent_depth == doctest::Approx(0.003f));
  CHECK(DumpConfig(*d).find("indent_depth: 0.004") != std::string::npos);
  // The plate bend threshold (plate.bend, 0 = off).
  Result<DeploymentConfig> e = ParseConfig("plate: {bend: 0.005}\n", "", Base());
  REQUIRE_MESSAGE(e.ok(), e.status().message());
  CHECK(e->pipeline.plate.threshold == doctest::Approx(0.005f));
  CHECK(Base().pipeline.plate.threshold == doctest::Approx(0.003f));
  CHECK(DumpConfig(*e).find("bend: 0.005") != std::string::npos);
}

TEST_CASE("sensor.stall_ms: default 200, parsed, dumped, range 20..10000") {
  CHECK(Base().run.sensor.stall_ms == 200);
  CHECK(DeploymentConfig{}.run.sensor.stall_ms == 200);
  const std::string dump = DumpConfig(Base());
  CHECK(dump.find("\nsensor:\n  stall_ms: 200  # ms without a depth frame") != std::string::npos);
  Result<DeploymentConfig> c = ParseConfig("sensor:\n  stall_ms: 350\n", "", Base());
  REQUIRE_MESSAGE(c.ok(), c.status().message());
  CHECK(c->run.sensor.stall_ms == 350);
  CHECK(DumpConfig(*c).find("  stall_ms: 350  #") != std::string::npos);
  Result<DeploymentConfig> back = ParseConfig(DumpConfig(*c), "", DeploymentConfig{});
  REQUIRE_MESSAGE(back.ok(), back.status().message());
  CHECK(back->run.sensor.stall_ms == 350);
  // A file without the key keeps the base's value (e.g. the running one).
  DeploymentConfig tuned = Base();
  tuned.run.sensor.stall_ms = 777;
  Result<DeploymentConfig> kept = ParseConfig("camera: {fx: 500}\n", "", tuned);
  REQUIRE(kept.ok());
  CHECK(kept->run.sensor.stall_ms == 777);
  // The ends of the range are in, one past them out, with the key in the message.
  for (const char* ok : {"sensor: {stall_ms: 20}\n", "sensor: {stall_ms: 10000}\n"}) CHECK(ParseConfig(ok, "", Base()).ok());
  for (const char* bad : {"sensor: {stall_ms: 19}\n", "sensor: {stall_ms: 10001}\n", "sensor: {stall_ms: -200}\n",
                          "sensor: {stall_ms: 0}\n"}) {
    Result<DeploymentConfig> r = ParseConfig(bad, "", Base());
    REQUIRE_FALSE(r.ok());
    CHECK_MESSAGE(std::string(r.status().message()).find("sensor.stall_ms must be in [20, 10000] ms") != std::string::npos,
                  r.status().message());
  }
  Result<DeploymentConfig> frac = ParseConfig("sensor:\n  stall_ms: 2.5\n", "", Base());
  REQUIRE_FALSE(frac.ok());
  CHECK(std::string(frac.status().message()).find("line 2: sensor.stall_ms: expected an integer") != std::string::npos);
  Result<DeploymentConfig> unknown = ParseConfig("sensor: {stall: 200}\n", "", Base());
  REQUIRE_FALSE(unknown.ok());
  CHECK(std::string(unknown.status().message()).find("sensor.stall: unknown key") != std::string::npos);
}

TEST_CASE("segmenter.kind: default euclidean, parsed by name, dumped in the segmenter block, bad names rejected") {
  CHECK(Base().pipeline.segmenter_kind == SegmenterKind::kEuclidean);
  const std::string dump = DumpConfig(Base());
  const std::size_t block = dump.find("\nsegmenter:\n");
  REQUIRE(block != std::string::npos);
  CHECK(dump.find("\nsegmenter:\n", block + 1) == std::string::npos);  // one block, not two
  const std::size_t kind = dump.find("\n  kind: euclidean  #");
  REQUIRE(kind != std::string::npos);
  CHECK(kind > block);
  CHECK(kind < dump.find("\ncurvature:\n"));
  Result<DeploymentConfig> c = ParseConfig("segmenter:\n  kind: supervoxel\n  seed_resolution: 0.02\n", "", Base());
  REQUIRE_MESSAGE(c.ok(), c.status().message());
  CHECK(c->pipeline.segmenter_kind == SegmenterKind::kSupervoxel);
  CHECK(c->pipeline.supervoxel.seed_resolution == 0.02f);
  Result<DeploymentConfig> back = ParseConfig(DumpConfig(*c), "", DeploymentConfig{});
  REQUIRE_MESSAGE(back.ok(), back.status().message());
  CHECK(back->pipeline.segmenter_kind == SegmenterKind::kSupervoxel);
  for (const char* bad : {"segmenter: {kind: kdtree}\n", "segmenter: {kind: 1}\n", "segmenter: {kind: [a]}\n"}) {
    Result<DeploymentConfig> r = ParseConfig(bad, "", Base());
    REQUIRE_FALSE(r.ok());
    CHECK_MESSAGE(std::string(r.status().message()).find("segmenter.kind") != std::string::npos, r.status().message());
  }
  Result<DeploymentConfig> range = ParseConfig("segmenter: {max_iterations: 0}\n", "", Base());
  REQUIRE_FALSE(range.ok());
  CHECK_MESSAGE(std::string(range.status().message()).find("max_iterations") != std::string::npos, range.status().message());
}

TEST_CASE("bad files give errors that name the key and the line") {
  auto err = [](const char* text) {
    Result<DeploymentConfig> r = ParseConfig(text, "", Base());
    CHECK_FALSE(r.ok());
    return std::string(r.status().message());
  };
  CHECK(err("camera:\n  fx: [1, 2]\n").find("line 2: camera.fx") != std::string::npos);
  CHECK(err("camera:\n  fz: 3\n").find("camera.fz: unknown key") != std::string::npos);
  CHECK(err("cameras: {}\n").find("unknown section") != std::string::npos);
  CHECK(err("camera: {width: 70000}\n").find("out of range") != std::string::npos);
  CHECK(err("camera: {fx: nan}\n").find("finite") != std::string::npos);
  CHECK(err("curvature: {radius: 5}\n").find("curvature.radius") != std::string::npos);
  // A value out of range names its line as a wrong type does.
  CHECK(err("camera:\n  fx: 500\ncurvature:\n  radius: 5\n").find("config line 4: curvature.radius must be") == 0);
  CHECK(err("sensor:\n  stall_ms: 4\n").find("config line 2: sensor.stall_ms") == 0);
  CHECK(err("contact: {indent_depth: -0.001}\n").find("contact.indent_depth") != std::string::npos);
  CHECK(err("contact: {indent_depth: 0.2}\n").find("contact.indent_depth") != std::string::npos);
  CHECK(err("plate: {bend: -0.001}\n").find("plate.bend") != std::string::npos);
  CHECK(err("plate: {bend: 0.2}\n").find("plate.bend") != std::string::npos);
  CHECK(err("hand: {camera_T_base: [1,2,3]}\n").find("16 numbers") != std::string::npos);
  CHECK(err("hand: {camera_T_base: [2,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1]}\n").find("rigid") != std::string::npos);
  CHECK(err("camera: {fx: 1\n").find("line") != std::string::npos);  // YAML syntax error
  CHECK(err("- 1\n- 2\n").find("map") != std::string::npos);
  CHECK(err("signature: {polynomial: maybe}\n").find("true or false") != std::string::npos);
  // Names are dumped verbatim: a tagged empty node (found by fuzz_config) or YAML syntax in a
  // name would not survive DumpConfig -> ParseConfig.
  CHECK(err("hand: {fingertips: [a, !b]}\n").find("hand.fingertips: expected a link name") != std::string::npos);
  CHECK(err("hand: {palm: 'a #b'}\n").find("hand.palm") != std::string::npos);
  CHECK(err("hand: {urdf: ''}\n").find("hand.urdf") != std::string::npos);
}

TEST_CASE("a key or section given twice is an error at the second, naming the first") {
  auto err = [](const char* text) {
    Result<DeploymentConfig> r = ParseConfig(text, "", Base());
    CHECK_FALSE(r.ok());
    return std::string(r.status().message());
  };
  CHECK(err("camera:\n  fx: 500\n  fx: 600\n") == "config line 3: camera.fx: given twice (first at line 2)");
  CHECK(err("camera: {fx: 500}\ncamera: {fy: 500}\n").find("line 2: camera: given twice (first at line 1)") !=
        std::string::npos);
  CHECK(err("hand:\n  palm: a\n  palm: b\n").find("line 3: hand.palm: given twice") != std::string::npos);
}

TEST_CASE("missing file is kUnavailable") {
  CHECK(LoadConfigFile("/nonexistent/gw.yaml", Base()).status().code() == StatusCode::kUnavailable);
}

TEST_CASE("a config that is no file, or too large, is refused at once with a message naming it") {
  Result<DeploymentConfig> r = LoadConfigFile("/dev/zero", Base());  // read whole, it never ends
  REQUIRE_FALSE(r.ok());
  CHECK(std::string(r.status().message()).find("/dev/zero is a character device") != std::string::npos);
  r = LoadConfigFile("/tmp", Base());
  REQUIRE_FALSE(r.ok());
  CHECK(std::string(r.status().message()).find("is a directory") != std::string::npos);
  const std::string big = "/tmp/gw_config_test_big.yaml";
  {
    std::ofstream f(big, std::ios::binary);
    f << "#" << std::string(kMaxConfigFileBytes, ' ') << "\n";  // one byte over
  }
  r = LoadConfigFile(big, Base());
  std::remove(big.c_str());
  REQUIRE_FALSE(r.ok());
  CHECK(std::string(r.status().message()).find("limit") != std::string::npos);
  // A parse error names the file and the line.
  const std::string bad = "/tmp/gw_config_test_bad.yaml";
  {
    std::ofstream f(bad, std::ios::binary);
    f << "camera:\n  fz: 3\n";
  }
  r = LoadConfigFile(bad, Base());
  std::remove(bad.c_str());
  REQUIRE_FALSE(r.ok());
  CHECK(std::string(r.status().message()) == bad + " line 2: camera.fz: unknown key");
}

TEST_CASE("the shipped board/graspwatch.yaml is valid and states the built-in defaults") {
  const std::string share = std::string(GW_SOURCE_DIR) + "/board";
  const DeploymentConfig defaults = DefaultDeploymentConfig(share);
  Result<DeploymentConfig> shipped = LoadConfigFile(share + "/graspwatch.yaml", DeploymentConfig{});
  REQUIRE_MESSAGE(shipped.ok(), shipped.status().message());
  CHECK(DumpConfig(*shipped) == DumpConfig(defaults));
  // ... and lists every key with its default (a new key must be added to the shipped file).
  Result<std::string> text = [&]() -> Result<std::string> {
    std::ifstream f(share + "/graspwatch.yaml");
    std::stringstream ss;
    ss << f.rdbuf();
    return ss.str();
  }();
  std::istringstream dump(DumpConfig(defaults));
  for (std::string line; std::getline(dump, line);) {
    if (line.rfind("  ", 0) != 0 || line.find("urdf:") != std::string::npos) continue;
    CHECK_MESSAGE(text->find(line) != std::string::npos, "board/graspwatch.yaml lacks: " << line);
  }
}

}  // namespace
}  // namespace gw

#include <random>

#include "testing/mutate.h"

namespace gw {
namespace {

TEST_CASE("mutated configuration files: a configuration or an error with a message") {
  const std::string share = std::string(GW_SOURCE_DIR) + "/board";
  std::ifstream f(share + "/graspwatch.yaml");
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string text = ss.str();
  REQUIRE(!text.empty());
  std::mt19937 rng(640);
  int rejected = 0;
  for (int i = 0; i < 1500; ++i) {
    Result<DeploymentConfig> r = ParseConfig(testing::Mutate(text, rng), share, Base());
    if (!r.ok()) {
      ++rejected;
      CHECK(std::string(r.status().message()).size() > 0);
    } else {
      CHECK(ValidatePipelineConfig(r->pipeline).ok());
    }
  }
  CHECK(rejected > 100);
}

}  // namespace
}  // namespace gw

#include <cstdlib>
#include <map>

#include "service/service_handler.h"

// The configuration file and the service channel describe the same pipeline settings: every
// key of the file but the hand's (URDF, links, rig: not settable at run time) is a service
// field with the same path, and every service field is a key of the file.
TEST_CASE("config: every pipeline key of the file is a service-channel field, and back") {
  const std::string dump = gw::DumpConfig(gw::DefaultDeploymentConfig(GW_SOURCE_DIR "/board"));
  std::set<std::string> yaml_keys;
  std::string section;
  std::size_t pos = 0;
  while (pos < dump.size()) {
    std::size_t end = dump.find('\n', pos);
    if (end == std::string::npos) end = dump.size();
    const std::string line = dump.substr(pos, end - pos);
    pos = end + 1;
    const std::size_t colon = line.find(':');
    if (line.empty() || line[0] == '#' || colon == std::string::npos) continue;
    if (line[0] != ' ') {
      section = line.substr(0, colon);
    } else if (line.rfind("  ", 0) == 0 && line[2] != ' ' && line[2] != '#') {
      if (section != "hand") yaml_keys.insert(section + "." + line.substr(2, colon - 2));
    }
  }
  std::set<std::string> service_keys;
  for (const gw::service::ConfigFieldInfo& f : gw::service::ConfigFields()) service_keys.insert(f.path);
  for (const std::string& k : yaml_keys) CHECK_MESSAGE(service_keys.count(k) == 1, "not a service field: ", k);
  for (const std::string& k : service_keys) CHECK_MESSAGE(yaml_keys.count(k) == 1, "not a file key: ", k);
  CHECK(yaml_keys.size() >= 60);
  CHECK(yaml_keys.count("sensor.stall_ms") == 1);
}

// The two tables point at the same members: each key's value in the dump of the defaults is what
// the service channel reads for that field; and a value written through the service table's
// address survives the file (dump -> parse) and reads back through the table.
TEST_CASE("config: the service table reads what the file says, and a field written through it round-trips") {
  gw::DeploymentConfig d = gw::DefaultDeploymentConfig(GW_SOURCE_DIR "/board");
  const std::string dump = gw::DumpConfig(d);
  std::map<std::string, std::string> text;  // key path -> value text
  std::string section;
  std::istringstream in(dump);
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    const std::size_t colon = line.find(':');
    if (line[0] != ' ') {
      section = line.substr(0, colon);
      continue;
    }
    const std::size_t hash = line.find("  #");
    text[section + "." + line.substr(2, colon - 2)] = line.substr(colon + 2, hash - colon - 2);
  }
  for (const gw::service::ConfigFieldInfo& f : gw::service::ConfigFields()) {
    REQUIRE_MESSAGE(text.count(f.path) == 1, f.path);
    const std::string& t = text[f.path];
    const gw::service::FieldValue v = gw::service::ReadField(f, d.pipeline, d.run);
    switch (v.kind) {
      case gw::service::ValueKind::kReal: CHECK_MESSAGE(std::strtof(t.c_str(), nullptr) == v.real, f.path); break;
      case gw::service::ValueKind::kInteger: CHECK_MESSAGE(std::strtoll(t.c_str(), nullptr, 10) == v.integer, f.path); break;
      case gw::service::ValueKind::kFlag: CHECK_MESSAGE(t == (v.flag ? "true" : "false"), f.path); break;
      case gw::service::ValueKind::kNone: FAIL(f.path); break;
    }
  }
  const gw::service::ConfigFieldInfo* stall = gw::service::FindConfigField(140);
  REQUIRE(stall != nullptr);
  *static_cast<std::int32_t*>(gw::service::FieldAddress(*stall, d.pipeline, d.run)) = 1234;
  CHECK(d.run.sensor.stall_ms == 1234);
  gw::Result<gw::DeploymentConfig> back = gw::ParseConfig(gw::DumpConfig(d), "", gw::DeploymentConfig{});
  REQUIRE_MESSAGE(back.ok(), back.status().message());
  CHECK(gw::service::ReadField(*stall, back->pipeline, back->run).integer == 1234);
}
