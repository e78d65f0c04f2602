#include "recording/tum_session.h"

#include "common/bounded_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <new>
#include <system_error>

#include "recording/png_io.h"
#include "recording/session_text.h"

namespace gw::rec {
namespace {

namespace fs = std::filesystem;

// Timestamps are stored to the microsecond: every association tolerance allows for that.
constexpr double kResolution = 1e-6;
// No file of a session is this large (an 8192x8192 depth PNG is < 200 MiB); a larger one is not
// read into memory.
constexpr long long kMaxFileBytes = 1LL << 30;

// The driver edge: std::vector/std::string growth may throw; the caller gets a Status.
template <typename F>
auto NoThrow(F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const std::bad_alloc&) {
    return ResourceExhausted("tum session: out of memory");
  } catch (const std::exception& e) {
    return Internal("tum session: %s", e.what());
  }
}

// A status with `name: ` in front of its message (same code).
Status Prefixed(const Status& s, const std::string& name) {
  return Status(s.code(), "%s: %s", name.c_str(), s.message());
}

// Reads a whole file into `buf` (resized; no allocation when its capacity suffices).
Status ReadFile(const std::string& path, const std::string& name, std::vector<std::uint8_t>& buf) {
  // O_NONBLOCK: a FIFO is refused below instead of waiting here for a writer.
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) return Unavailable("cannot open %s: %s", name.c_str(), std::strerror(errno));
  struct stat st = {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    return InvalidArgument("cannot read %s: it is %s, not a file", name.c_str(), files::DescribeFileKind(st.st_mode));
  }
  if (st.st_size > kMaxFileBytes) {
    ::close(fd);
    return InvalidArgument("%s: %lld bytes, more than a session file may have (1 GiB)", name.c_str(),
                           static_cast<long long>(st.st_size));
  }
  try {
    buf.resize(static_cast<std::size_t>(st.st_size));
  } catch (const std::bad_alloc&) {
    ::close(fd);
    return ResourceExhausted("%s: out of memory", name.c_str());
  }
  std::size_t got = 0;
  while (got < buf.size()) {
    const ssize_t r = ::read(fd, buf.data() + got, buf.size() - got);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) {
      const int err = r < 0 ? errno : 0;
      ::close(fd);
      return Unavailable("cannot read %s: %s", name.c_str(), err ? std::strerror(err) : "file shrank");
    }
    got += static_cast<std::size_t>(r);
  }
  ::close(fd);
  return Status::Ok();
}

Result<std::string> ReadText(const std::string& path, const std::string& name) {
  std::vector<std::uint8_t> buf;
  GW_RETURN_IF_ERROR(ReadFile(path, name, buf));
  return std::string(buf.begin(), buf.end());
}

// A buffered output file; every failure is reported, none is silent.
class OutFile {
 public:
  OutFile() = default;
  ~OutFile() {
    if (f_ != nullptr) std::fclose(f_);
  }
  OutFile(const OutFile&) = delete;
  OutFile& operator=(const OutFile&) = delete;

  Status Open(const std::string& path, const std::string& name) {
    name_ = name;
    f_ = std::fopen(path.c_str(), "wbx");  // x: never overwrite
    if (f_ == nullptr) return Unavailable("cannot create %s: %s", name_.c_str(), std::strerror(errno));
    return Status::Ok();
  }
  bool is_open() const { return f_ != nullptr; }
  Status Write(const void* data, std::size_t n) {
    if (n > 0 && std::fwrite(data, 1, n, f_) != n) {
      return Unavailable("cannot write %s: %s", name_.c_str(), std::strerror(errno));
    }
    return Status::Ok();
  }
  Status Write(const std::string& s) { return Write(s.data(), s.size()); }
  Status Close() {
    if (f_ == nullptr) return Status::Ok();
    const bool bad = std::fflush(f_) != 0 || std::ferror(f_) != 0;
    const int err = errno;
    const bool close_failed = std::fclose(f_) != 0;
    f_ = nullptr;
    if (bad || close_failed) {
      return Unavailable("cannot write %s: %s", name_.c_str(), std::strerror(bad ? err : errno));
    }
    return Status::Ok();
  }

 private:
  std::FILE* f_ = nullptr;
  std::string name_;
};

Status WriteWholeFile(const std::string& dir, const std::string& name, const void* data, std::size_t n) {
  OutFile f;
  GW_RETURN_IF_ERROR(f.Open(dir + "/" + name, name));
  GW_RETURN_IF_ERROR(f.Write(data, n));
  return f.Close();
}

bool IsFile(const std::string& path) {
  std::error_code ec;
  return fs::is_regular_file(path, ec);
}

// Index of the entry nearest to t within tol (ties: the earlier), or -1. `ts` is sorted.
template <typename T, typename Time>
std::ptrdiff_t Nearest(const std::vector<T>& v, Time time, double t, double tol) {
  const auto it = std::lower_bound(v.begin(), v.end(), t, [&](const T& e, double x) { return time(e) < x; });
  std::ptrdiff_t best = -1;
  double best_dt = tol + kResolution;
  if (it != v.end() && std::abs(time(*it) - t) <= best_dt) {
    best = it - v.begin();
    best_dt = std::abs(time(*it) - t);
  }
  if (it != v.begin() && std::abs(time(*(it - 1)) - t) <= best_dt) best = (it - 1) - v.begin();
  return best;
}

std::string Plural(std::size_t n, const char* word) {
  return std::to_string(n) + " " + word + (n == 1 ? "" : "s");
}

// ---------------------------------------------------------------------------------------------

class TumSessionReader final : public SessionReader {
 public:
  struct Frame {
    double timestamp = 0.0;
    std::string depth_path, depth_name;  // dir + "/" + name; name relative to the folder
    std::string rgb_path, rgb_name;      // empty: no colour
    bool has_truth = false;
    FrameTruth truth;
  };

  const SessionInfo& info() const override { return info_; }

  Status Read(std::size_t i, SessionFrame& out) override {
    return NoThrow([&] { return ReadImpl(i, out); });
  }

  Status View(std::size_t i, FrameView& out) override {
    return NoThrow([&] { return ViewImpl(i, out); });
  }

  SessionInfo info_;
  std::vector<Frame> frames_;
  std::vector<float> joints_;  // frames x joint_names, interpolated at open

 private:
  Status ReadImpl(std::size_t i, SessionFrame& out) {
    GW_RETURN_IF_ERROR(Decode(i, out.depth, out.rgb));
    const Frame& f = frames_[i];
    out.index = i;
    out.timestamp = f.timestamp;
    const std::span<const float> j = Joints(i);
    out.joints.assign(j.begin(), j.end());
    out.has_truth = f.has_truth;
    out.truth = f.truth;
    return Status::Ok();
  }

  Status ViewImpl(std::size_t i, FrameView& out) {
    GW_RETURN_IF_ERROR(Decode(i, view_depth_, view_rgb_));
    const Frame& f = frames_[i];
    out.index = i;
    out.timestamp = f.timestamp;
    out.depth = view_depth_;
    out.rgb = view_rgb_;
    out.joints = Joints(i);
    out.has_truth = f.has_truth;
    out.truth = f.truth;
    return Status::Ok();
  }

  std::span<const float> Joints(std::size_t i) const {
    const std::size_t n = info_.joint_names.size();
    return std::span<const float>(joints_).subspan(i * n, n);
  }

  Status Decode(std::size_t i, std::vector<std::uint16_t>& depth, std::vector<std::uint8_t>& rgb) {
    if (i >= frames_.size()) return InvalidArgument("frame %zu >= frames() = %zu", i, frames_.size());
    const Frame& f = frames_[i];
    const int w = info_.intrinsics.width, h = info_.intrinsics.height;
    if (file_.capacity() == 0) {
      // Compressed sizes vary from frame to frame: reserve what a PNG of this size can take
      // (raw RGB + a filter byte per row + deflate's ~0.1 % worst case + chunks), once.
      const std::size_t raw = std::size_t{3} * static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
      file_.reserve(raw + static_cast<std::size_t>(h) + raw / 500 + (std::size_t{64} << 10));
    }
    GW_RETURN_IF_ERROR(ReadFile(f.depth_path, f.depth_name, file_));
    Status s = DecodeDepthPng(file_, w, h, depth);
    if (!s.ok()) return Prefixed(s, f.depth_name);
    if (f.rgb_path.empty()) {
      rgb.clear();
      return Status::Ok();
    }
    GW_RETURN_IF_ERROR(ReadFile(f.rgb_path, f.rgb_name, file_));
    s = DecodeRgbPng(file_, w, h, rgb);
    if (!s.ok()) return Prefixed(s, f.rgb_name);
    return Status::Ok();
  }

  std::vector<std::uint8_t> file_;  // the current PNG's bytes, reused
  std::vector<std::uint16_t> view_depth_;
  std::vector<std::uint8_t> view_rgb_;
};

struct RequiredFile {
  const char* name;
  const char* holds;
};

Result<std::string> ReadRequired(const std::string& dir, const RequiredFile& f) {
  const std::string path = dir + "/" + f.name;
  if (!IsFile(path)) return Unavailable("%s missing (%s) in %s", f.name, f.holds, dir.c_str());
  return ReadText(path, f.name);
}

// Interpolates joints.csv at t into out (size = joint count). False if t is beyond the samples.
bool InterpolateJoints(const JointsCsv& joints, double t, float* out) {
  const std::vector<JointRow>& rows = joints.rows;
  if (rows.empty()) return false;
  const double tol = kJointMaxGap + kResolution;
  if (t < rows.front().timestamp - tol || t > rows.back().timestamp + tol) return false;
  const auto it = std::lower_bound(rows.begin(), rows.end(), t,
                                   [](const JointRow& r, double x) { return r.timestamp < x; });
  const std::size_t n = joints.names.size();
  if (it == rows.begin() || it == rows.end() || it->timestamp == t) {
    const JointRow& r = it == rows.end() ? rows.back() : *it;
    std::copy(r.values.begin(), r.values.end(), out);
    return true;
  }
  const JointRow& a = *(it - 1);
  const JointRow& b = *it;
  const double w = (t - a.timestamp) / (b.timestamp - a.timestamp);  // a.t < t < b.t
  for (std::size_t j = 0; j < n; ++j) {
    const double va = a.values[j], vb = b.values[j];
    out[j] = static_cast<float>(va + w * (vb - va));
  }
  return true;
}

// ---------------------------------------------------------------------------------------------

class TumSessionWriter final : public SessionWriter {
 public:
  // Writes into `staging` (a hidden sibling of `final_dir`, created by the caller) and renames
  // it onto final_dir in Finish; a writer destroyed before that removes the staging folder.
  TumSessionWriter(std::string staging, std::string final_dir)
      : dir_(std::move(staging)), final_(std::move(final_dir)) {}
  ~TumSessionWriter() override {
    if (state_ == State::kFinished || keep_) return;
    for (OutFile* f : {&depth_txt_, &rgb_txt_, &joints_csv_, &truth_csv_}) (void)f->Close();
    std::error_code ec;
    fs::remove_all(dir_, ec);  // nothing half-written is left behind
  }
  TumSessionWriter(const TumSessionWriter&) = delete;
  TumSessionWriter& operator=(const TumSessionWriter&) = delete;

  Status Begin(const SessionInfo& info) override {
    return NoThrow([&] { return BeginImpl(info); });
  }
  Status Append(const SessionFrame& frame) override {
    return NoThrow([&] { return AppendImpl(frame); });
  }
  Status Finish() override {
    return NoThrow([&] { return FinishImpl(); });
  }

 private:
  enum class State { kNew, kBegun, kFinished, kFailed };

  Status BeginImpl(const SessionInfo& info) {
    if (state_ != State::kNew) return FailedPrecondition("tum session: Begin called twice");
    GW_RETURN_IF_ERROR(Validate(info));
    const Status s = WriteHeader(info);
    if (!s.ok()) return Fail(s);
    width_ = info.intrinsics.width;
    height_ = info.intrinsics.height;
    joints_ = info.joint_names.size();
    state_ = State::kBegun;
    return Status::Ok();
  }

  Status AppendImpl(const SessionFrame& frame) {
    if (state_ == State::kFailed) return error_;
    if (state_ != State::kBegun) {
      return FailedPrecondition(state_ == State::kNew ? "tum session: Append before Begin"
                                                      : "tum session: Append after Finish");
    }
    // Everything is checked before anything is written (all or nothing).
    if (frame.index != appended_) {
      return InvalidArgument("frame index %zu, expected %zu (frames in order)", frame.index, appended_);
    }
    if (!std::isfinite(frame.timestamp)) {
      return InvalidArgument("frame %zu: timestamp is not a finite number", frame.index);
    }
    const std::string ts = FormatTimestamp(frame.timestamp);
    double stored = 0.0;  // the timestamp as the reader will see it
    std::from_chars(ts.data(), ts.data() + ts.size(), stored);
    if (appended_ > 0 && !(stored > last_timestamp_)) {
      return InvalidArgument("frame %zu: timestamp %s not after the previous frame's (>= 1 us apart)",
                             frame.index, ts.c_str());
    }
    const std::size_t pixels = std::size_t{width_} * height_;
    if (frame.depth.size() != pixels) {
      return InvalidArgument("frame %zu: depth has %zu samples, expected %ux%u", frame.index,
                             frame.depth.size(), unsigned{width_}, unsigned{height_});
    }
    if (!frame.rgb.empty() && frame.rgb.size() != pixels * 3) {
      return InvalidArgument("frame %zu: rgb has %zu bytes, expected %ux%ux3 (or none)", frame.index,
                             frame.rgb.size(), unsigned{width_}, unsigned{height_});
    }
    if (frame.joints.size() != joints_) {
      return InvalidArgument("frame %zu: %zu joint values, expected %zu (joint_names)", frame.index,
                             frame.joints.size(), joints_);
    }
    for (std::size_t j = 0; j < joints_; ++j) {
      if (!std::isfinite(frame.joints[j])) {
        return InvalidArgument("frame %zu: joint %zu is not finite", frame.index, j);
      }
    }
    GW_RETURN_IF_ERROR(EncodeDepthPng(frame.depth, width_, height_, depth_png_));
    if (!frame.rgb.empty()) GW_RETURN_IF_ERROR(EncodeRgbPng(frame.rgb, width_, height_, rgb_png_));

    const Status s = WriteFrame(frame, ts);
    if (!s.ok()) return Fail(s);
    last_timestamp_ = stored;
    ++appended_;
    return Status::Ok();
  }

  Status FinishImpl() {
    if (state_ == State::kFailed) return error_;
    if (state_ != State::kBegun) {
      return FailedPrecondition(state_ == State::kNew ? "tum session: Finish before Begin"
                                                      : "tum session: Finish called twice");
    }
    for (OutFile* f : {&depth_txt_, &rgb_txt_, &joints_csv_, &truth_csv_}) {
      const Status s = f->Close();
      if (!s.ok()) return Fail(s);
    }
    // The session appears at its name only complete: rename(2) moves the folder onto a missing
    // or empty one and refuses a non-empty one (something else appeared there meanwhile).
    if (::rename(dir_.c_str(), final_.c_str()) != 0) {
      const int e = errno;
      keep_ = true;  // complete: kept under its staging name, which the message gives
      return Fail(Unavailable("cannot move %s onto %s: %s", dir_.c_str(), final_.c_str(), std::strerror(e)));
    }
    state_ = State::kFinished;
    return Status::Ok();
  }

  Status Fail(const Status& s) {
    state_ = State::kFailed;
    error_ = s;
    return s;
  }

  // camera.yaml and rig.yaml as the session describes them (Validate decodes what Begin writes).
  static CameraYaml CameraOf(const SessionInfo& info) {
    CameraYaml cam;
    cam.intrinsics = info.intrinsics;
    cam.distortion_model = info.distortion_model;
    cam.distortion = info.distortion;
    cam.depth_scale = info.depth_scale;
    return cam;
  }
  static RigYaml RigOf(const SessionInfo& info) {
    RigYaml rig;
    rig.base_link = info.base_link;
    rig.fingertip_links = info.fingertip_links;
    rig.palm_link = info.palm_link;
    rig.camera_T_base = info.camera_T_base;
    return rig;
  }

  // Decodes what Begin would write with the reader's decoders.
  static Status Validate(const SessionInfo& info) {
    const Result<CameraYaml> c = ParseCameraYaml(FormatCameraYaml(CameraOf(info)));
    if (!c.ok()) return InvalidArgument("SessionInfo -> %s", c.status().message());
    const Result<RigYaml> r = ParseRigYaml(FormatRigYaml(RigOf(info)));
    if (!r.ok()) return InvalidArgument("SessionInfo -> %s", r.status().message());
    if (info.urdf.empty()) return InvalidArgument("SessionInfo: urdf is empty (hand.urdf)");
    const Result<JointsCsv> j = ParseJointsCsv(FormatJointsHeader(info.joint_names));
    if (!j.ok()) return InvalidArgument("SessionInfo -> %s", j.status().message());
    if (j->names != info.joint_names) {
      return InvalidArgument("SessionInfo: joint names need no commas nor outer blanks (joints.csv)");
    }
    for (std::size_t i = 0; i < info.can.size(); ++i) {
      const CanRecord& a = info.can[i];
      const Result<CanLog> log = ParseCandump(FormatCandumpLine(a));
      if (!log.ok()) return InvalidArgument("SessionInfo: can[%zu] -> %s", i, log.status().message());
      const bool same =
          log->records.size() == 1 && log->records[0].id == a.id && log->records[0].extended == a.extended &&
          log->records[0].fd == a.fd && log->records[0].len == a.len && log->records[0].interface == a.interface &&
          std::memcmp(log->records[0].data, a.data, a.len) == 0 &&
          std::abs(log->records[0].timestamp - a.timestamp) <= kResolution * std::max(1.0, std::abs(a.timestamp));
      if (!same) return InvalidArgument("SessionInfo: can[%zu] cannot be written as candump (id, len, interface)", i);
    }
    return Status::Ok();
  }

  Status WriteHeader(const SessionInfo& info) {
    std::error_code ec;
    fs::create_directory(dir_ + "/depth", ec);
    if (ec) return Unavailable("cannot create %s/depth: %s", dir_.c_str(), ec.message().c_str());
    const std::string camera = FormatCameraYaml(CameraOf(info));
    GW_RETURN_IF_ERROR(WriteWholeFile(dir_, "camera.yaml", camera.data(), camera.size()));
    GW_RETURN_IF_ERROR(WriteWholeFile(dir_, "hand.urdf", info.urdf.data(), info.urdf.size()));
    const std::string rig_text = FormatRigYaml(RigOf(info));
    GW_RETURN_IF_ERROR(WriteWholeFile(dir_, "rig.yaml", rig_text.data(), rig_text.size()));
    if (!info.object.empty() || !info.scenario.empty()) {
      const std::string labels = FormatSessionYaml(SessionYaml{info.object, info.scenario, {}});
      GW_RETURN_IF_ERROR(WriteWholeFile(dir_, "session.yaml", labels.data(), labels.size()));
    }
    if (!info.board_yaml.empty()) {
      GW_RETURN_IF_ERROR(WriteWholeFile(dir_, "board.yaml", info.board_yaml.data(), info.board_yaml.size()));
    }
    if (!info.can.empty()) {
      std::string log;
      for (const CanRecord& r : info.can) log += FormatCandumpLine(r);
      GW_RETURN_IF_ERROR(WriteWholeFile(dir_, "can.log", log.data(), log.size()));
    }
    GW_RETURN_IF_ERROR(depth_txt_.Open(dir_ + "/depth.txt", "depth.txt"));
    GW_RETURN_IF_ERROR(depth_txt_.Write(FormatTumListHeader("depth maps")));
    GW_RETURN_IF_ERROR(joints_csv_.Open(dir_ + "/joints.csv", "joints.csv"));
    return joints_csv_.Write(FormatJointsHeader(info.joint_names));
  }

  Status WriteFrame(const SessionFrame& frame, const std::string& ts) {
    const std::string depth_name = "depth/" + ts + ".png";
    GW_RETURN_IF_ERROR(WriteWholeFile(dir_, depth_name, depth_png_.data(), depth_png_.size()));
    GW_RETURN_IF_ERROR(depth_txt_.Write(FormatTumLine({frame.timestamp, depth_name, 0})));
    if (!frame.rgb.empty()) {
      if (!rgb_txt_.is_open()) {
        std::error_code ec;
        fs::create_directory(dir_ + "/rgb", ec);
        if (ec) return Unavailable("cannot create %s/rgb: %s", dir_.c_str(), ec.message().c_str());
        GW_RETURN_IF_ERROR(rgb_txt_.Open(dir_ + "/rgb.txt", "rgb.txt"));
        GW_RETURN_IF_ERROR(rgb_txt_.Write(FormatTumListHeader("color images")));
      }
      const std::string rgb_name = "rgb/" + ts + ".png";
      GW_RETURN_IF_ERROR(WriteWholeFile(dir_, rgb_name, rgb_png_.data(), rgb_png_.size()));
      GW_RETURN_IF_ERROR(rgb_txt_.Write(FormatTumLine({frame.timestamp, rgb_name, 0})));
    }
    GW_RETURN_IF_ERROR(joints_csv_.Write(FormatJointsRow(frame.timestamp, frame.joints)));
    if (frame.has_truth) {
      if (!truth_csv_.is_open()) {
        GW_RETURN_IF_ERROR(truth_csv_.Open(dir_ + "/truth.csv", "truth.csv"));
        GW_RETURN_IF_ERROR(truth_csv_.Write(FormatTruthHeader()));
      }
      GW_RETURN_IF_ERROR(truth_csv_.Write(FormatTruthRow(frame.timestamp, frame.truth)));
    }
    return Status::Ok();
  }

  std::string dir_;
  State state_ = State::kNew;
  Status error_;
  std::string final_;
  bool keep_ = false;
  std::uint16_t width_ = 0, height_ = 0;
  std::size_t joints_ = 0;
  std::size_t appended_ = 0;
  double last_timestamp_ = 0.0;
  OutFile depth_txt_, rgb_txt_, joints_csv_, truth_csv_;
  std::vector<std::uint8_t> depth_png_, rgb_png_;
};

Result<std::unique_ptr<SessionReader>> OpenTumSessionImpl(const std::string& dir) {
  std::error_code ec;
  if (!fs::exists(dir, ec)) return Unavailable("session folder %s does not exist", dir.c_str());
  if (!fs::is_directory(dir, ec)) return Unavailable("%s is not a session folder", dir.c_str());

  static constexpr RequiredFile kCamera{"camera.yaml", "camera intrinsics, depth scale"};
  static constexpr RequiredFile kUrdf{"hand.urdf", "the hand's URDF"};
  static constexpr RequiredFile kRig{"rig.yaml", "hand links, camera_T_base"};
  static constexpr RequiredFile kDepth{"depth.txt", "the depth image list"};
  static constexpr RequiredFile kJoints{"joints.csv", "the joint angles"};

  auto reader = std::make_unique<TumSessionReader>();
  SessionInfo& info = reader->info_;

  Result<std::string> text = ReadRequired(dir, kCamera);
  if (!text.ok()) return text.status();
  Result<CameraYaml> cam = ParseCameraYaml(*text);
  if (!cam.ok()) return cam.status();
  info.intrinsics = cam->intrinsics;
  info.depth_scale = cam->depth_scale;
  info.distortion_model = cam->distortion_model;
  info.distortion = cam->distortion;
  info.warnings = cam->warnings;

  text = ReadRequired(dir, kUrdf);
  if (!text.ok()) return text.status();
  if (text->empty()) return InvalidArgument("hand.urdf: empty (expected the hand's URDF)");
  info.urdf = std::move(*text);

  text = ReadRequired(dir, kRig);
  if (!text.ok()) return text.status();
  Result<RigYaml> rig = ParseRigYaml(*text);
  if (!rig.ok()) return rig.status();
  info.base_link = rig->base_link;
  info.fingertip_links = rig->fingertip_links;
  info.palm_link = rig->palm_link;
  info.camera_T_base = rig->camera_T_base;
  info.warnings.insert(info.warnings.end(), rig->warnings.begin(), rig->warnings.end());

  text = ReadRequired(dir, kDepth);
  if (!text.ok()) return text.status();
  Result<std::vector<TumEntry>> depth = ParseTumList(*text, "depth.txt");
  if (!depth.ok()) return depth.status();
  // The frames, each once and in time order (a repeated line would replay a frame twice).
  for (std::size_t i = 1; i < depth->size(); ++i) {
    const TumEntry& a = (*depth)[i - 1];
    const TumEntry& b = (*depth)[i];
    if (!(b.timestamp > a.timestamp)) {
      return InvalidArgument("depth.txt line %zu: timestamp %.6f is not after line %zu's %.6f (frames in time order, each once)",
                             b.line, b.timestamp, a.line, a.timestamp);
    }
  }

  text = ReadRequired(dir, kJoints);
  if (!text.ok()) return text.status();
  Result<JointsCsv> joints = ParseJointsCsv(*text);
  if (!joints.ok()) return joints.status();
  info.joint_names = joints->names;

  std::vector<TumEntry> rgb;
  if (IsFile(dir + "/rgb.txt")) {
    text = ReadText(dir + "/rgb.txt", "rgb.txt");
    if (!text.ok()) return text.status();
    Result<std::vector<TumEntry>> r = ParseTumList(*text, "rgb.txt");
    if (!r.ok()) return r.status();
    rgb = std::move(*r);
  }
  std::vector<TruthRow> truth;
  if (IsFile(dir + "/truth.csv")) {
    text = ReadText(dir + "/truth.csv", "truth.csv");
    if (!text.ok()) return text.status();
    Result<TruthCsv> t = ParseTruthCsv(*text);
    if (!t.ok()) return t.status();
    truth = std::move(t->rows);
    info.has_truth = true;
    if (!t->ignored_columns.empty()) {
      std::string names;
      for (std::size_t i = 0; i < t->ignored_columns.size() && i < 4; ++i) {
        names += (i ? ", " : "") + t->ignored_columns[i];
      }
      info.warnings.push_back("truth.csv: " + Plural(t->ignored_columns.size(), "extra column") +
                              " ignored (" + names + (t->ignored_columns.size() > 4 ? ", ..." : "") + ")");
    }
  }
  if (IsFile(dir + "/session.yaml")) {
    text = ReadText(dir + "/session.yaml", "session.yaml");
    if (!text.ok()) return text.status();
    Result<SessionYaml> labels = ParseSessionYaml(*text);
    if (!labels.ok()) return labels.status();
    info.object = labels->object;
    info.scenario = labels->scenario;
    for (const std::string& w : labels->warnings) info.warnings.push_back(w);
  }
  if (IsFile(dir + "/board.yaml")) {
    text = ReadText(dir + "/board.yaml", "board.yaml");
    if (!text.ok()) return text.status();
    info.board_yaml = std::move(*text);
  }
  if (IsFile(dir + "/can.log")) {
    text = ReadText(dir + "/can.log", "can.log");
    if (!text.ok()) return text.status();
    Result<CanLog> log = ParseCandump(*text);
    if (!log.ok()) return log.status();
    info.can = std::move(log->records);
    if (log->remote_frames > 0) {
      info.warnings.push_back("can.log: " + Plural(log->remote_frames, "remote (RTR) frame") +
                              " skipped (CanRecord holds data frames only)");
    }
    if (log->error_frames > 0) {
      info.warnings.push_back("can.log: " + Plural(log->error_frames, "error frame") + " skipped");
    }
  }

  // Association (associate.py): frames are the depth entries that have joints.
  const std::size_t nj = info.joint_names.size();
  std::size_t no_joints = 0, no_rgb = 0, no_truth = 0;
  std::vector<float> values(nj);
  for (const TumEntry& d : *depth) {
    if (!InterpolateJoints(*joints, d.timestamp, values.data())) {
      ++no_joints;
      continue;
    }
    TumSessionReader::Frame f;
    f.timestamp = d.timestamp;
    f.depth_name = d.file;
    f.depth_path = dir + "/" + d.file;
    if (!IsFile(f.depth_path)) {
      return Unavailable("depth.txt line %zu: %s does not exist", d.line, d.file.c_str());
    }
    const std::ptrdiff_t r = Nearest(rgb, [](const TumEntry& e) { return e.timestamp; }, d.timestamp, kRgbMaxDt);
    if (r >= 0) {
      const TumEntry& e = rgb[static_cast<std::size_t>(r)];
      f.rgb_name = e.file;
      f.rgb_path = dir + "/" + e.file;
      if (!IsFile(f.rgb_path)) {
        return Unavailable("rgb.txt line %zu: %s does not exist", e.line, e.file.c_str());
      }
    } else if (!rgb.empty()) {
      ++no_rgb;
    }
    const std::ptrdiff_t t = Nearest(truth, [](const TruthRow& e) { return e.timestamp; }, d.timestamp, kTruthMaxDt);
    if (t >= 0) {
      f.has_truth = true;
      f.truth = truth[static_cast<std::size_t>(t)].truth;
    } else if (info.has_truth) {
      ++no_truth;
    }
    reader->frames_.push_back(std::move(f));
    reader->joints_.insert(reader->joints_.end(), values.begin(), values.end());
  }
  const std::size_t total = depth->size(), frames = reader->frames_.size();
  info.frames = frames;
  info.has_rgb = !rgb.empty() && no_rgb < frames;
  if (no_joints > 0) {
    const std::string span = joints->rows.empty()
                                 ? std::string("joints.csv has no samples")
                                 : "joints.csv covers " + FormatTimestamp(joints->rows.front().timestamp) +
                                       " .. " + FormatTimestamp(joints->rows.back().timestamp);
    info.warnings.push_back(Plural(no_joints, "depth frame") + " of " + std::to_string(total) +
                            " skipped: no joint sample within 50 ms (" + span + ")");
  }
  if (no_rgb > 0) {
    info.warnings.push_back(Plural(no_rgb, "frame") + " of " + std::to_string(frames) +
                            " without an rgb image within 20 ms (they replay without colour)");
  }
  if (no_truth > 0) {
    info.warnings.push_back(Plural(no_truth, "frame") + " of " + std::to_string(frames) +
                            " without a truth.csv row within 20 ms (has_truth = false)");
  }
  return std::unique_ptr<SessionReader>(std::move(reader));
}

// The hidden folder a session is written in before Finish renames it: ".NAME.partial-PID" next
// to it (so a killed writer leaves no folder that looks like a session, and its leftover says
// what it is).
std::string StagingFolder(const std::string& dir) {
  std::string d = dir;
  while (d.size() > 1 && d.back() == '/') d.pop_back();
  const std::size_t slash = d.rfind('/');
  const std::string parent = slash == std::string::npos ? "" : d.substr(0, slash + 1);
  const std::string name = slash == std::string::npos ? d : d.substr(slash + 1);
  return parent + "." + name + ".partial-" + std::to_string(::getpid());
}

Result<std::unique_ptr<SessionWriter>> CreateTumSessionImpl(const std::string& dir) {
  std::error_code ec;
  if (fs::exists(dir, ec)) {
    if (!fs::is_directory(dir, ec)) {
      return FailedPrecondition("%s exists and is not a folder", dir.c_str());
    }
    if (!fs::is_empty(dir, ec) || ec) {
      return FailedPrecondition("%s is not empty (a session is never overwritten)", dir.c_str());
    }
  } else {
    const fs::path parent = fs::path(dir).parent_path();
    if (!parent.empty()) {
      fs::create_directories(parent, ec);
      if (ec) return Unavailable("cannot create %s: %s", parent.c_str(), ec.message().c_str());
    }
  }
  const std::string staging = StagingFolder(dir);
  fs::remove_all(staging, ec);  // a leftover of this same process id: not a session of anyone's
  if (!fs::create_directory(staging, ec) || ec) {
    return Unavailable("cannot create %s: %s", staging.c_str(), ec ? ec.message().c_str() : "exists");
  }
  return std::unique_ptr<SessionWriter>(std::make_unique<TumSessionWriter>(staging, dir));
}

}  // namespace

Result<std::unique_ptr<SessionReader>> OpenTumSession(const std::string& dir) {
  return NoThrow([&] { return OpenTumSessionImpl(dir); });
}

Result<std::unique_ptr<SessionWriter>> CreateTumSession(const std::string& dir) {
  return NoThrow([&] { return CreateTumSessionImpl(dir); });
}

}  // namespace gw::rec
