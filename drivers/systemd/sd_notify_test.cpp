// sd_notify against real AF_UNIX datagram sockets bound by the test (a path and an abstract
// name): the exact datagrams systemd would read, the environment rules, the watchdog rate, the
// errors, and no allocation per message.
#include "systemd/sd_notify.h"

#include <doctest/doctest.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "core/alloc_counter.h"

namespace gw::sysd {
namespace {

namespace fs = std::filesystem;

// A bound AF_UNIX datagram socket: what systemd listens on.
class Listener {
 public:
  // `name`: a path, or "@name" for the abstract namespace.
  explicit Listener(const std::string& name) : name_(name) {
    fd_ = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    REQUIRE(fd_ >= 0);
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    REQUIRE(name.size() < sizeof addr.sun_path);
    std::memcpy(addr.sun_path, name.data(), name.size());
    socklen_t len = static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + name.size() + 1);
    if (name[0] == '@') {
      addr.sun_path[0] = '\0';
      len = static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + name.size());
    } else {
      ::unlink(name.c_str());
    }
    REQUIRE(::bind(fd_, reinterpret_cast<const sockaddr*>(&addr), len) == 0);
  }
  ~Listener() {
    ::close(fd_);
    if (name_[0] != '@') ::unlink(name_.c_str());
  }
  // The next datagram, or "<none>" after 2 s.
  std::string Next() {
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, 2000) != 1) return "<none>";
    char buf[4096];
    const ssize_t n = ::recv(fd_, buf, sizeof buf, 0);
    REQUIRE(n >= 0);
    return std::string(buf, static_cast<std::size_t>(n));
  }
  // True if no datagram is waiting.
  bool Empty() {
    pollfd p{fd_, POLLIN, 0};
    return ::poll(&p, 1, 0) == 0;
  }

 private:
  std::string name_;
  int fd_ = -1;
};

std::string TempSocketPath(const char* tag) {
  return (fs::temp_directory_path() / ("gw-sdnotify-" + std::to_string(::getpid()) + "-" + tag)).string();
}

Notifier OpenOk(const std::string& name, std::int64_t usec = 0) {
  Result<Notifier> r = Notifier::Open(name, usec);
  REQUIRE_MESSAGE(r.ok(), r.status().message());
  return std::move(*r);
}

// Sets or unsets environment variables for one scope, restoring them afterwards.
class EnvScope {
 public:
  void Set(const char* k, const char* v) {
    Save(k);
    if (v == nullptr) ::unsetenv(k); else ::setenv(k, v, 1);
  }
  ~EnvScope() {
    for (auto it = saved_.rbegin(); it != saved_.rend(); ++it) {
      if (it->had) ::setenv(it->key.c_str(), it->value.c_str(), 1); else ::unsetenv(it->key.c_str());
    }
  }

 private:
  struct Saved { std::string key, value; bool had; };
  void Save(const char* k) {
    const char* v = std::getenv(k);
    saved_.push_back({k, v != nullptr ? v : "", v != nullptr});
  }
  std::vector<Saved> saved_;
};

}  // namespace

TEST_CASE("sd_notify: READY, STATUS, WATCHDOG, STOPPING arrive as exact datagrams on a path socket") {
  const std::string path = TempSocketPath("path");
  Listener l(path);
  Notifier n = OpenOk(path);
  CHECK(n.enabled());
  CHECK(n.Ready().ok());
  CHECK(n.SetStatus("supervising, 30 fps").ok());
  CHECK(n.Watchdog().ok());
  CHECK(n.Ready("up on can0").ok());
  CHECK(n.SetStatus("two\nlines").ok());  // a newline cannot start a second assignment
  CHECK(n.Stopping().ok());
  CHECK(n.Send("STATUS=x\nERRNO=5").ok());
  CHECK(l.Next() == "READY=1");
  CHECK(l.Next() == "STATUS=supervising, 30 fps");
  CHECK(l.Next() == "WATCHDOG=1");
  CHECK(l.Next() == "READY=1\nSTATUS=up on can0");
  CHECK(l.Next() == "STATUS=two lines");
  CHECK(l.Next() == "STOPPING=1");
  CHECK(l.Next() == "STATUS=x\nERRNO=5");
  CHECK(l.Empty());
}

TEST_CASE("sd_notify: the abstract namespace ('@' in NOTIFY_SOCKET)") {
  const std::string name = "@gw-sdnotify-test-" + std::to_string(::getpid());
  Listener l(name);
  Notifier n = OpenOk(name);
  CHECK(n.Ready().ok());
  CHECK(l.Next() == "READY=1");
  // The name is exactly its bytes: a listener on a longer abstract name does not get it.
  const std::string longer = name + "x";
  Listener other(longer);
  CHECK(n.Watchdog().ok());
  CHECK(l.Next() == "WATCHDOG=1");
  CHECK(other.Empty());
}

TEST_CASE("sd_notify: from the environment") {
  const std::string path = TempSocketPath("env");
  Listener l(path);
  SUBCASE("unset or empty: disabled, every call OK and nothing sent") {
    for (const char* v : {static_cast<const char*>(nullptr), ""}) {
      EnvScope env;
      env.Set("NOTIFY_SOCKET", v);
      env.Set("WATCHDOG_USEC", "2000000");
      Result<Notifier> r = Notifier::FromEnvironment();
      REQUIRE(r.ok());
      CHECK(!r->enabled());
      CHECK(r->Ready().ok());
      CHECK(r->MaybeWatchdog(0).ok());
      CHECK(r->Stopping().ok());
    }
    CHECK(l.Empty());
  }
  SUBCASE("NOTIFY_SOCKET and WATCHDOG_USEC for this pid") {
    EnvScope env;
    env.Set("NOTIFY_SOCKET", path.c_str());
    env.Set("WATCHDOG_USEC", "2000000");
    const std::string pid = std::to_string(::getpid());
    env.Set("WATCHDOG_PID", pid.c_str());
    Result<Notifier> r = Notifier::FromEnvironment();
    REQUIRE(r.ok());
    CHECK(r->enabled());
    CHECK(r->watchdog_usec() == 2'000'000);
    CHECK(r->Ready().ok());
    CHECK(l.Next() == "READY=1");
  }
  SUBCASE("WATCHDOG_PID of another process, or WATCHDOG_USEC malformed: no watchdog") {
    for (const auto& [pid, usec] : std::vector<std::pair<const char*, const char*>>{
             {"1", "2000000"}, {nullptr, "2s"}, {nullptr, "-5"}, {nullptr, ""}, {"x", "100"}}) {
      CAPTURE(usec);
      EnvScope env;
      env.Set("NOTIFY_SOCKET", path.c_str());
      env.Set("WATCHDOG_USEC", usec);
      env.Set("WATCHDOG_PID", pid);
      Result<Notifier> r = Notifier::FromEnvironment();
      REQUIRE(r.ok());
      CHECK(r->enabled());
      CHECK(r->watchdog_usec() == 0);
      CHECK(r->MaybeWatchdog(10'000'000).ok());
    }
    CHECK(l.Empty());
  }
}

TEST_CASE("sd_notify: MaybeWatchdog pings at most every watchdog_usec/4") {
  const std::string path = TempSocketPath("wd");
  Listener l(path);
  Notifier n = OpenOk(path, 2'000'000);  // WatchdogSec=2: a ping every 500 ms at most
  std::vector<std::int64_t> pings;
  // Heartbeats every 100 ms for 3 s: pings at 1.0, 1.5, ... 4.0 s.
  for (std::int64_t t = 1'000'000; t <= 4'000'000; t += 100'000) {
    CHECK(n.MaybeWatchdog(t).ok());
    while (!l.Empty()) {
      CHECK(l.Next() == "WATCHDOG=1");
      pings.push_back(t);
    }
  }
  CHECK(pings == std::vector<std::int64_t>{1'000'000, 1'500'000, 2'000'000, 2'500'000, 3'000'000,
                                           3'500'000, 4'000'000});
  Notifier none = OpenOk(path, 0);  // no watchdog configured
  CHECK(none.MaybeWatchdog(0).ok());
  CHECK(none.MaybeWatchdog(10'000'000).ok());
  CHECK(l.Empty());
}

TEST_CASE("sd_notify: errors") {
  CHECK(Notifier::Open("relative/socket").status().code() == StatusCode::kInvalidArgument);
  CHECK(Notifier::Open(std::string(108, '/')).status().code() == StatusCode::kInvalidArgument);
  CHECK(Notifier::Open("@" + std::string(107, 'a')).ok());  // 108 bytes of sun_path, no NUL
  CHECK(Notifier::Open("/" + std::string(106, 'a')).ok());  // 107 bytes + NUL
  {
    Result<Notifier> empty = Notifier::Open("");
    REQUIRE(empty.ok());
    CHECK(!empty->enabled());
  }
  // Nobody listens: the send fails with the reason, it does not crash or block.
  Notifier n = OpenOk(TempSocketPath("nobody"));
  const Status s = n.Ready();
  CHECK(s.code() == StatusCode::kUnavailable);
  CHECK(std::string(s.message()).find("gw-sdnotify-") != std::string::npos);
  Notifier a = OpenOk("@gw-sdnotify-nobody-" + std::to_string(::getpid()));
  CHECK(a.Watchdog().code() == StatusCode::kUnavailable);
  // Malformed messages are refused before anything is sent.
  const std::string path = TempSocketPath("bad");
  Listener l(path);
  Notifier m = OpenOk(path);
  CHECK(m.Send(std::string_view("READY=1\0X", 9)).code() == StatusCode::kInvalidArgument);
  CHECK(m.Send(std::string(Notifier::kMaxMessage + 1, 'x')).code() == StatusCode::kInvalidArgument);
  CHECK(l.Empty());
  // A status longer than a datagram is cut, not refused.
  CHECK(m.SetStatus(std::string(3000, 's')).ok());
  CHECK(l.Next() == "STATUS=" + std::string(Notifier::kMaxMessage - 7, 's'));
}

TEST_CASE("sd_notify: moving keeps one socket; steady-state messages allocate nothing") {
  const std::string path = TempSocketPath("alloc");
  Listener l(path);
  Notifier a = OpenOk(path, 400'000);
  Notifier b = std::move(a);
  CHECK(!a.enabled());  // NOLINT(bugprone-use-after-move): the moved-from state is specified
  CHECK(a.Ready().ok());  // disabled: a no-op
  CHECK(b.enabled());
  std::int64_t t = 0;
  bool all_ok = true;
  {
    alloc::Scope s;
    for (int i = 0; i < 4; ++i, t += 100'000) {  // 8 datagrams: within the listener's queue
      all_ok = all_ok && b.MaybeWatchdog(t).ok();
      all_ok = all_ok && b.SetStatus("supervising").ok();
    }
    CHECK(s.allocations() == 0);
  }
  CHECK(all_ok);
  int watchdogs = 0, statuses = 0;
  while (!l.Empty()) {
    const std::string m = l.Next();
    watchdogs += m == "WATCHDOG=1" ? 1 : 0;
    statuses += m == "STATUS=supervising" ? 1 : 0;
  }
  CHECK(watchdogs == 4);  // every 100 ms = watchdog_usec / 4
  CHECK(statuses == 4);
}

TEST_CASE("sd_notify: a listener that does not read makes sends fail, never block") {
  const std::string path = TempSocketPath("full");
  Listener l(path);
  Notifier n = OpenOk(path);
  int sent = 0;
  Status last;
  for (int i = 0; i < 10000 && last.ok(); ++i) {
    last = n.Watchdog();
    sent += last.ok() ? 1 : 0;
  }
  CHECK(last.code() == StatusCode::kUnavailable);
  CHECK(sent > 0);
  CHECK(l.Next() == "WATCHDOG=1");  // the queued ones are intact
}

}  // namespace gw::sysd
