#include "common/bounded_file.h"

#include <doctest/doctest.h>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <sys/stat.h>
#include <unistd.h>

#include "testing/says.h"

namespace gw::files {
namespace {

using ::gw::testing::Says;

struct TempDir {
  std::string path;
  TempDir() {
    char t[] = "/tmp/gw_bounded_file_XXXXXX";
    REQUIRE(::mkdtemp(t) != nullptr);
    path = t;
  }
  ~TempDir() { std::system(("rm -rf '" + path + "'").c_str()); }
  std::string Write(const std::string& name, const std::string& text) const {
    const std::string p = path + "/" + name;
    std::FILE* f = std::fopen(p.c_str(), "wb");
    REQUIRE(f != nullptr);
    REQUIRE(std::fwrite(text.data(), 1, text.size(), f) == text.size());
    REQUIRE(std::fclose(f) == 0);
    return p;
  }
};

TEST_CASE("a regular file is read whole, up to and including the limit") {
  TempDir d;
  const std::string text = "hand:\n  palm: palm\n";
  const std::string p = d.Write("c.yaml", text);
  Result<std::string> r = ReadBoundedFile(p, "config file", text.size());
  REQUIRE(r.ok());
  CHECK(*r == text);
  const std::string empty = d.Write("empty", "");
  r = ReadBoundedFile(empty, "config file", 10);
  REQUIRE(r.ok());
  CHECK(r->empty());
}

TEST_CASE("a file over the limit is refused with both sizes, not read") {
  TempDir d;
  const std::string p = d.Write("big", std::string(1001, 'x'));
  Result<std::string> r = ReadBoundedFile(p, "config file", 1000);
  REQUIRE_FALSE(r.ok());
  CHECK(r.status().code() == StatusCode::kInvalidArgument);
  CHECK(Says(r.status(), "1001 bytes"));
  CHECK(Says(r.status(), "1000-byte limit"));
  CHECK(Says(r.status(), "config file"));
}

TEST_CASE("what is not a regular file is named as what it is") {
  TempDir d;
  Result<std::string> r = ReadBoundedFile(d.path, "config file", 1000);
  REQUIRE_FALSE(r.ok());
  CHECK(Says(r.status(), "is a directory"));
  r = ReadBoundedFile("/dev/zero", "config file", 1000);  // would never end
  REQUIRE_FALSE(r.ok());
  CHECK(Says(r.status(), "is a character device"));
  const std::string fifo = d.path + "/fifo";
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  r = ReadBoundedFile(fifo, "config file", 1000);  // returns at once: a FIFO is never opened
  REQUIRE_FALSE(r.ok());
  CHECK(Says(r.status(), "is a FIFO"));
  r = ReadBoundedFile(d.path + "/missing.yaml", "config file", 1000);
  REQUIRE_FALSE(r.ok());
  CHECK(r.status().code() == StatusCode::kUnavailable);
  CHECK(Says(r.status(), "does not exist"));
  r = ReadBoundedFile("", "config file", 1000);
  REQUIRE_FALSE(r.ok());
  CHECK(Says(r.status(), "empty"));
}

TEST_CASE("a file whose stat size is 0 but has contents (/proc) is read up to the limit") {
  Result<std::string> r = ReadBoundedFile("/proc/self/status", "status", 1 << 20);
  REQUIRE(r.ok());
  CHECK(r->find("Name:") != std::string::npos);
  r = ReadBoundedFile("/proc/self/status", "status", 8);
  REQUIRE_FALSE(r.ok());
  CHECK(Says(r.status(), "8-byte limit"));
}

}  // namespace
}  // namespace gw::files
