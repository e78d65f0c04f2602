#include "recording/session.h"

#include <string_view>

#include "recording/gwrec_session.h"
#include "recording/tum_session.h"

namespace gw::rec {
namespace {

bool IsGwrec(std::string_view path) {
  constexpr std::string_view kSuffix = ".gwrec";
  return path.size() > kSuffix.size() && path.substr(path.size() - kSuffix.size()) == kSuffix;
}

}  // namespace

Result<std::unique_ptr<SessionReader>> OpenSession(const std::string& path) {
  return IsGwrec(path) ? OpenGwrecSession(path) : OpenTumSession(path);
}

Result<std::unique_ptr<SessionWriter>> CreateSession(const std::string& path, bool overwrite) {
  return IsGwrec(path) ? CreateGwrecSession(path, kGwrecMaxBytes, overwrite) : CreateTumSession(path);
}

}  // namespace gw::rec
