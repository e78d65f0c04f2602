// Decoder messages: where (file, line; a long path keeps its end), then what (clipped, masked).
#include "common/file_messages.h"

#include <doctest/doctest.h>

#include <string>

TEST_CASE("FileLineError: file and line, a long path keeps its last 40 characters") {
  const gw::Status s = gw::files::FileLineError("rig.yaml", 7, "camera_T_base: %s", "not a rotation");
  CHECK(s.code() == gw::StatusCode::kInvalidArgument);
  CHECK(std::string(s.message()) == "rig.yaml line 7: camera_T_base: not a rotation");
  CHECK(std::string(gw::files::FileLineError("a.csv", 0, "empty").message()) == "a.csv: empty");
  const std::string deep = "/very/deep/folder/of/sessions/number/forty-two/rig.yaml";
  const std::string m = gw::files::FileLineError(deep, 3, "x").message();
  CHECK(m == deep.substr(deep.size() - 40) + " line 3: x");
}

TEST_CASE("QuoteField: clipped with ..., control characters as ?") {
  CHECK(gw::files::QuoteField("abc") == "'abc'");
  CHECK(gw::files::QuoteField("a\x1b[2Jb\x7f", 24) == "'a?[2Jb?'");
  CHECK(gw::files::QuoteField("0123456789", 4) == "'0123...'");
  CHECK(gw::files::QuoteField("", 4) == "''");
}
