#include "host/output_file.h"

#include <doctest/doctest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace gw::host {
namespace {
namespace fs = std::filesystem;

struct TempDir {
  std::string path;
  TempDir() {
    char t[] = "/tmp/gw_output_file_XXXXXX";
    REQUIRE(::mkdtemp(t) != nullptr);
    path = t;
  }
  ~TempDir() { fs::remove_all(path); }
};

std::string Read(const std::string& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

TEST_CASE("OutputFile: the old file stays whole until Commit; an uncommitted write leaves nothing") {
  TempDir d;
  const std::string p = d.path + "/out.csv";
  { std::ofstream(p) << "old\n"; }
  const std::string partial = p + ".partial-" + std::to_string(::getpid());
  {
    OutputFile f;
    REQUIRE(f.Open(p).ok());
    f.stream() << "new, half";
    f.stream().flush();
    CHECK(Read(p) == "old\n");  // a kill here keeps the old file (and leaves the partial one)
    CHECK(fs::exists(partial));
  }  // destroyed without Commit: a failed command
  CHECK(Read(p) == "old\n");
  CHECK_FALSE(fs::exists(partial));
  OutputFile f;
  REQUIRE(f.Open(p).ok());
  f.stream() << "new\n";
  REQUIRE(f.Commit().ok());
  CHECK(Read(p) == "new\n");
  CHECK_FALSE(fs::exists(partial));
  CHECK(f.Commit().code() == StatusCode::kFailedPrecondition);
}

TEST_CASE("OutputFile: a device is written in place and never replaced; write errors name the file") {
  OutputFile null_out;
  REQUIRE(null_out.Open("/dev/null").ok());
  null_out.stream() << "x";
  REQUIRE(null_out.Commit().ok());
  struct stat st = {};
  REQUIRE(::stat("/dev/null", &st) == 0);
  CHECK(S_ISCHR(st.st_mode));
  OutputFile full;
  REQUIRE(full.Open("/dev/full").ok());
  full.stream() << std::string(1 << 16, 'x');
  const Status s = full.Commit();
  CHECK(s.code() == StatusCode::kUnavailable);
  CHECK(std::string(s.message()) == "write error on /dev/full");
  REQUIRE(::stat("/dev/full", &st) == 0);
  CHECK(S_ISCHR(st.st_mode));
  TempDir d;
  OutputFile missing;
  CHECK(std::string(missing.Open(d.path + "/no/such/dir/x.csv").message()).find("cannot write") == 0);
  CHECK(missing.Open(d.path).code() == StatusCode::kInvalidArgument);  // a folder
}

TEST_CASE("CheckNotAnInput: an input file, a file inside an input folder, or the same file by another name") {
  TempDir d;
  const std::string session = d.path + "/s";
  fs::create_directories(session);
  { std::ofstream(session + "/joints.csv") << "j"; }
  { std::ofstream(d.path + "/c.yaml") << "c"; }
  const std::string inputs[] = {session, d.path + "/c.yaml"};
  CHECK(CheckNotAnInput(d.path + "/out.csv", inputs, "--csv").ok());
  CHECK(CheckNotAnInput(session + "/new.csv", inputs, "--csv").ok());  // not a file of the session yet
  CHECK(CheckNotAnInput("", inputs, "--csv").ok());
  Status s = CheckNotAnInput(session + "/joints.csv", inputs, "--csv");
  CHECK(s.code() == StatusCode::kInvalidArgument);
  CHECK(std::string(s.message()).find("a file of the session") != std::string::npos);
  s = CheckNotAnInput(d.path + "/./s/../c.yaml", inputs, "--events");
  CHECK(std::string(s.message()).find("--events") == 0);
  CHECK(std::string(s.message()).find("an input") != std::string::npos);
  fs::create_symlink(d.path + "/c.yaml", d.path + "/link.yaml");
  CHECK_FALSE(CheckNotAnInput(d.path + "/link.yaml", inputs, "--csv").ok());
  // A .gwrec input is compared as a file.
  const std::string rec[] = {d.path + "/r.gwrec"};
  CHECK_FALSE(CheckNotAnInput(d.path + "/r.gwrec", rec, "--csv").ok());
}

}  // namespace
}  // namespace gw::host
