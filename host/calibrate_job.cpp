#include "host/calibrate_job.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <utility>

#include <Eigen/Eigenvalues>

#include "calibration/board_pose.h"
#include "host/board_frame.h"
#include "common/bounded_file.h"
#include "config/yaml_config.h"
#include "markerboard/apriltag_detector.h"
#include "markerboard/board_yaml.h"
#include "openni2/openni2_source.h"
#include "recording/session.h"
#include "recording/session_text.h"

namespace gw::host {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kRadToDeg = 180.0 / kPi;
// 1.4826 · MAD estimates σ of a normal sample; 3σ is the cut. The floors keep a set of
// near-identical frames (MAD ≈ 0) from rejecting frames for sub-millimetre noise.
constexpr double kMadToSigma = 1.4826;
constexpr double kOutlierSigmas = 3.0;
constexpr double kMinTranslationCutM = 0.001;
constexpr double kMinRotationCutRad = 0.2 / kRadToDeg;
constexpr std::size_t kMaxRigYamlBytes = 1024 * 1024;

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const std::size_t m = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(m), v.end());
  const double hi = v[m];
  if (v.size() % 2 == 1) return hi;
  return 0.5 * (hi + *std::max_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(m)));
}

double AngleBetween(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a * b.transpose()).angle();
}

}  // namespace

std::vector<bool> RejectPoseOutliers(std::span<const Eigen::Isometry3d> poses) {
  const std::size_t n = poses.size();
  std::vector<bool> out(n, false);
  if (n < 3) return out;
  // Translation: distance from the per-axis median.
  Eigen::Vector3d med;
  for (int a = 0; a < 3; ++a) {
    std::vector<double> v;
    for (const auto& p : poses) v.push_back(p.translation()(a));
    med(a) = Median(v);
  }
  std::vector<double> dt(n), da(n);
  for (std::size_t i = 0; i < n; ++i) dt[i] = (poses[i].translation() - med).norm();
  // Rotation: angle to the medoid (the frame whose summed angle to the others is least).
  std::size_t medoid = 0;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i) {
    double sum = 0.0;
    for (std::size_t j = 0; j < n; ++j) sum += AngleBetween(poses[i].linear(), poses[j].linear());
    if (sum < best) {
      best = sum;
      medoid = i;
    }
  }
  for (std::size_t i = 0; i < n; ++i) da[i] = AngleBetween(poses[i].linear(), poses[medoid].linear());
  const double cut_t = std::max(kMinTranslationCutM, kOutlierSigmas * kMadToSigma * Median(dt));
  const double cut_a = std::max(kMinRotationCutRad, kOutlierSigmas * kMadToSigma * Median(da));
  for (std::size_t i = 0; i < n; ++i) out[i] = dt[i] > cut_t || da[i] > cut_a;
  return out;
}

Eigen::Isometry3d AveragePoses(std::span<const Eigen::Isometry3d> poses) {
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  Eigen::Matrix4d acc = Eigen::Matrix4d::Zero();
  for (const auto& p : poses) {
    t += p.translation();
    const Eigen::Quaterniond q(p.linear());
    const Eigen::Vector4d v(q.w(), q.x(), q.y(), q.z());
    acc += v * v.transpose();  // q and -q give the same term: no sign alignment needed
  }
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  if (poses.empty()) return out;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> es(acc);
  const Eigen::Vector4d v = es.eigenvectors().col(3);  // largest eigenvalue
  out.linear() = Eigen::Quaterniond(v(0), v(1), v(2), v(3)).normalized().toRotationMatrix();
  out.translation() = t / static_cast<double>(poses.size());
  return out;
}

Eigen::Matrix<double, 6, 1> PoseSpread(std::span<const Eigen::Isometry3d> poses, const Eigen::Isometry3d& mean) {
  Eigen::Matrix<double, 6, 1> sq = Eigen::Matrix<double, 6, 1>::Zero();
  if (poses.size() < 2) return sq;
  for (const auto& p : poses) {
    const Eigen::AngleAxisd aa(p.linear() * mean.linear().transpose());
    const Eigen::Vector3d w = aa.angle() * aa.axis();
    const Eigen::Vector3d d = p.translation() - mean.translation();
    for (int a = 0; a < 3; ++a) {
      sq(a) += w(a) * w(a);
      sq(3 + a) += d(a) * d(a);
    }
  }
  return (sq / static_cast<double>(poses.size() - 1)).cwiseSqrt();
}

Result<std::string> ReplaceCameraTBase(std::string_view text, const Eigen::Matrix4d& m, std::string_view name) {
  const std::string file(name);
  // Which file it is: a session's rig.yaml (camera_T_base at the top level) or the deployment's
  // graspwatch.yaml (hand.camera_T_base, indented under hand:).
  const Result<rec::RigYaml> before = rec::ParseRigYaml(text, name);
  const std::string dir = std::filesystem::path(file).has_parent_path()
                              ? std::filesystem::path(file).parent_path().string() : std::string(".");
  const DeploymentConfig defaults = DefaultDeploymentConfig("");
  const bool rig = before.ok();
  if (!rig) {
    const Result<DeploymentConfig> cfg = ParseConfig(text, dir, defaults);
    if (!cfg.ok()) {
      return InvalidArgument("%s: neither a rig.yaml (%s) nor a graspwatch.yaml", file.c_str(),
                             before.status().message());
    }
  }
  constexpr std::string_view kKey = "camera_T_base";
  std::size_t key_at = std::string_view::npos;
  int key_line = 0;
  int line = 1;
  for (std::size_t pos = 0; pos < text.size(); ++line) {
    const std::size_t end = std::min(text.find('\n', pos), text.size());
    const std::string_view l = text.substr(pos, end - pos);
    std::size_t indent = 0;
    while (indent < l.size() && l[indent] == ' ') ++indent;
    // rig.yaml: the key at the start of a line; graspwatch.yaml: indented (under hand:).
    if ((indent == 0) == rig && l.substr(indent, kKey.size()) == kKey) {
      std::size_t k = indent + kKey.size();
      while (k < l.size() && (l[k] == ' ' || l[k] == '\t')) ++k;
      if (k < l.size() && l[k] == ':') {
        if (key_at != std::string_view::npos) {
          return InvalidArgument("%s line %d: camera_T_base given twice (first on line %d)", file.c_str(), line,
                                 key_line);
        }
        key_at = pos + k + 1;
        key_line = line;
      }
    }
    pos = end + 1;
  }
  if (key_at == std::string_view::npos) {
    return InvalidArgument(rig ? "%s: no top-level camera_T_base key to replace"
                               : "%s: no camera_T_base key under hand: to replace (add one)",
                           file.c_str());
  }
  std::size_t open = key_at;
  while (open < text.size() && (text[open] == ' ' || text[open] == '\t')) ++open;
  if (open >= text.size() || text[open] != '[') {
    return InvalidArgument("%s line %d: camera_T_base is not a [ ... ] flow sequence; edit it by hand", file.c_str(),
                           key_line);
  }
  std::size_t close = open + 1;
  for (; close < text.size() && text[close] != ']'; ++close) {
    if (text[close] == '#' || text[close] == '[') {
      return InvalidArgument("%s line %d: camera_T_base's [ ... ] holds a %s; edit it by hand", file.c_str(),
                             key_line, text[close] == '#' ? "comment (it would be lost)" : "nested sequence");
    }
  }
  if (close >= text.size()) return InvalidArgument("%s line %d: camera_T_base's [ has no ]", file.c_str(), key_line);
  const std::size_t line_start = text.rfind('\n', open) == std::string_view::npos ? 0 : text.rfind('\n', open) + 1;
  const bool crlf = text.find("\r\n") != std::string_view::npos;
  const std::string indent(open - line_start + 1, ' ');
  std::string value = "[";
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) {
      char num[40];
      // 10 significant digits: 0.1 nm in the translation, 1e-10 in the rotation.
      std::snprintf(num, sizeof(num), "%.10g", r == 3 ? (c == 3 ? 1.0 : 0.0) : m(r, c));
      value += num;
      if (c < 3) value += ", ";
    }
    if (r < 3) value += std::string(crlf ? ",\r\n" : ",\n") + indent;
  }
  value += "]";
  std::string out(text.substr(0, open));
  out += value;
  out += text.substr(close + 1);
  if (rig) {
    const Result<rec::RigYaml> after = rec::ParseRigYaml(out, name);
    if (!after.ok()) return Internal("%s: the edited text does not read back: %s", file.c_str(), after.status().message());
    if (after->base_link != before->base_link || after->palm_link != before->palm_link ||
        after->fingertip_links != before->fingertip_links || !after->camera_T_base.isApprox(m, 1e-8)) {
      return Internal("%s: the edited text reads back different (not written)", file.c_str());
    }
  } else {
    const Result<DeploymentConfig> after = ParseConfig(out, dir, defaults);
    if (!after.ok()) return Internal("%s: the edited text does not read back: %s", file.c_str(), after.status().message());
    // The configuration holds floats.
    if (!after->pipeline.camera_T_base.matrix().cast<double>().isApprox(m, 1e-6)) {
      return Internal("%s: the edited text reads back different (not written)", file.c_str());
    }
  }
  return out;
}

namespace {

Status WriteSynced(const std::string& path, std::string_view data, mode_t mode) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, mode);
  if (fd < 0) return Unavailable("cannot create %s: %s", path.c_str(), std::strerror(errno));
  std::size_t done = 0;
  while (done < data.size()) {
    const ssize_t w = ::write(fd, data.data() + done, data.size() - done);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) {
      const int e = errno;
      ::close(fd);
      ::unlink(path.c_str());
      return Unavailable("cannot write %s: %s", path.c_str(), std::strerror(e));
    }
    done += static_cast<std::size_t>(w);
  }
  // fchmod: the umask must not narrow the original's permissions.
  if (::fchmod(fd, mode) != 0 || ::fsync(fd) != 0) {
    const int e = errno;
    ::close(fd);
    ::unlink(path.c_str());
    return Unavailable("cannot sync %s: %s", path.c_str(), std::strerror(e));
  }
  if (::close(fd) != 0) {
    const int e = errno;
    ::unlink(path.c_str());
    return Unavailable("cannot close %s: %s", path.c_str(), std::strerror(e));
  }
  return Status::Ok();
}

}  // namespace

Status ReplaceFileKeepingBackup(const std::string& path, std::string_view text, std::string_view previous) {
  struct stat st = {};
  if (::stat(path.c_str(), &st) != 0) return Unavailable("cannot stat %s: %s", path.c_str(), std::strerror(errno));
  const std::filesystem::path p(path);
  const std::string dir = p.has_parent_path() ? p.parent_path().string() : ".";
  const std::string base = p.filename().string();
  const std::string pid = std::to_string(::getpid());
  const std::string tmp = dir + "/." + base + ".calibrate-" + pid;
  const std::string tmp_bak = dir + "/." + base + ".bak.calibrate-" + pid;
  const mode_t mode = st.st_mode & 07777;
  GW_RETURN_IF_ERROR(WriteSynced(tmp_bak, previous, mode));
  if (Status s = WriteSynced(tmp, text, mode); !s.ok()) {
    ::unlink(tmp_bak.c_str());
    return s;
  }
  if (::rename(tmp_bak.c_str(), (path + ".bak").c_str()) != 0) {
    const int e = errno;
    ::unlink(tmp_bak.c_str());
    ::unlink(tmp.c_str());
    return Unavailable("cannot rename %s onto %s.bak: %s", tmp_bak.c_str(), path.c_str(), std::strerror(e));
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const int e = errno;
    ::unlink(tmp.c_str());
    return Unavailable("cannot rename %s onto %s: %s", tmp.c_str(), path.c_str(), std::strerror(e));
  }
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd < 0) return Unavailable("cannot open %s to sync it: %s", dir.c_str(), std::strerror(errno));
  const int synced = ::fsync(dfd);
  const int e = errno;
  ::close(dfd);
  if (synced != 0) return Unavailable("cannot sync %s: %s", dir.c_str(), std::strerror(e));
  return Status::Ok();
}

namespace {

using Reject = BoardReject;
using FrameResult = BoardFrame;
const char* RejectName(Reject r) { return BoardRejectName(r); }

struct FrameSet {
  Intrinsics k;
  float depth_scale = 1000.0f;
  bool has_distortion = false;
  std::string what;  // "SESSION" or "sensor URI", for messages
  bool has_truth_rig = false;
  Eigen::Isometry3d rig = Eigen::Isometry3d::Identity();
};

std::string IdList(const std::vector<int>& ids) {
  std::string s;
  for (std::size_t i = 0; i < ids.size() && i < 8; ++i) s += (i ? ", " : "") + std::to_string(ids[i]);
  if (ids.size() > 8) s += ", ...";
  return s;
}

// "0-29", "3, 7, 9-12": ascending frame numbers as runs, at most 4 (then ", ...").
std::string FrameList(const std::vector<int>& frames) {
  std::string s;
  int runs = 0;
  for (std::size_t i = 0; i < frames.size();) {
    std::size_t j = i;
    while (j + 1 < frames.size() && frames[j + 1] == frames[j] + 1) ++j;
    if (++runs > 4) return s + ", ...";
    s += (i ? ", " : "") + std::to_string(frames[i]);
    if (j > i) s += "-" + std::to_string(frames[j]);
    i = j + 1;
  }
  return s;
}

// A path for a message of at most 118 characters: a long one keeps its last 40 characters
// (the file's name is what tells), as drivers/common/file_messages does.
std::string ShortPath(const std::string& path) {
  return path.size() <= 40 ? path : "..." + path.substr(path.size() - 37);
}

class Calibrator {
 public:
  Calibrator(const calib::MarkerBoard& board, const FrameSet& set, std::unique_ptr<board::AprilTagDetector> det)
      : board_(board), set_(set), det_(std::move(det)) {}

  Status Frame(int index, std::span<const std::uint8_t> rgb, std::span<const std::uint16_t> depth) {
    if (first_rgb_.empty()) first_rgb_.assign(rgb.begin(), rgb.end());
    FrameResult r;
    r.index = index;
    GW_RETURN_IF_ERROR(MeasureBoardFrame(*det_, board_, BoardCamera{set_.k, set_.depth_scale}, rgb, depth, r));
    for (int id : r.foreign) {
      if (std::find(foreign_.begin(), foreign_.end(), id) == foreign_.end()) foreign_.push_back(id);
    }
    frames_.push_back(std::move(r));
    return Status::Ok();
  }

  const std::vector<FrameResult>& frames() const { return frames_; }
  std::vector<FrameResult>& frames() { return frames_; }
  const std::vector<int>& foreign() const { return foreign_; }
  const std::vector<std::uint8_t>& first_rgb() const { return first_rgb_; }

 private:
  const calib::MarkerBoard& board_;
  const FrameSet& set_;
  std::unique_ptr<board::AprilTagDetector> det_;
  std::vector<FrameResult> frames_;
  std::vector<int> foreign_;
  std::vector<std::uint8_t> first_rgb_;
};

// Frames of a session (folder or .gwrec) into `cal`: the first n (all if fewer).
Status ReadSessionFrames(rec::SessionReader& reader, int n, Calibrator& cal) {
  rec::FrameView v;
  const int count = std::min<int>(n, static_cast<int>(reader.info().frames));
  for (int i = 0; i < count; ++i) {
    GW_RETURN_IF_ERROR(reader.View(static_cast<std::size_t>(i), v));
    if (v.rgb.empty()) return InvalidArgument("frame %d has no colour image", i);
    GW_RETURN_IF_ERROR(cal.Frame(i, v.rgb, v.depth));
  }
  return Status::Ok();
}

void PrintMatrix(const Eigen::Matrix4d& m) {
  std::printf("camera_T_base: [");
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) std::printf("%.6f%s", r == 3 ? (c == 3 ? 1.0 : 0.0) : m(r, c), c < 3 ? ", " : "");
    std::printf("%s", r < 3 ? ",\n                " : "]\n");
  }
}

constexpr const char* kPrefix = "graspwatch calibrate";

int Fail(int code, const std::string& message) {
  std::fprintf(stderr, "%s: %s\n", kPrefix, message.c_str());
  return code;
}

}  // namespace

int CalibrateJob(const CalibrateJobOptions& o) {
  if (o.use_sensor == !o.session.empty()) {
    return Fail(2, "give a SESSION or --sensor URI (one of them)");
  }
  if (o.frames < 1) return Fail(2, "--frames must be at least 1");
  // The session (header only until the frames are read), its board unless --board.
  std::unique_ptr<rec::SessionReader> reader;
  FrameSet set;
  if (!o.use_sensor) {
    auto r = rec::OpenSession(o.session);
    if (!r.ok()) return Fail(2, r.status().message());
    reader = std::move(r).value();
    const rec::SessionInfo& info = reader->info();
    if (!info.has_rgb) return Fail(2, o.session + " has no colour images (the tags are found in colour)");
    set.k = info.intrinsics;
    set.depth_scale = info.depth_scale;
    set.what = o.session;
    set.has_truth_rig = true;
    set.rig = Eigen::Isometry3d(info.camera_T_base);
    for (double d : info.distortion) set.has_distortion = set.has_distortion || d != 0.0;
  }
  calib::MarkerBoard board;
  std::string board_name = o.board;
  if (!o.board.empty()) {
    auto b = board::LoadBoardYaml(o.board);
    if (!b.ok()) return Fail(2, b.status().message());
    board = *b;
  } else if (reader != nullptr && !reader->info().board_yaml.empty()) {
    const bool folder = !std::filesystem::is_regular_file(o.session);
    board_name = folder ? o.session + "/board.yaml" : o.session + " (its board.yaml)";
    auto b = board::ParseBoardYaml(reader->info().board_yaml, board_name);
    if (!b.ok()) return Fail(2, b.status().message());
    board = *b;
  } else {
    return Fail(2, o.use_sensor ? std::string("--board FILE is required with --sensor")
                                : o.session + " has no board.yaml: --board FILE is required");
  }
  // The rig.yaml to update, read and checked before any frame (nothing is written on error).
  std::string rig_text;
  if (!o.write.empty()) {
    auto t = files::ReadBoundedFile(o.write, "rig.yaml", kMaxRigYamlBytes);
    if (!t.ok()) return Fail(2, t.status().message());
    rig_text = *t;
    auto check = ReplaceCameraTBase(rig_text, Eigen::Matrix4d::Identity(), o.write);
    if (!check.ok()) return Fail(2, check.status().message());
  }
  auto det = board::AprilTagDetector::Create(board.family);
  if (!det.ok()) return Fail(2, det.status().message());

  std::unique_ptr<Calibrator> cal;
  Status read;
  if (!o.use_sensor) {
    cal = std::make_unique<Calibrator>(board, set, std::move(det).value());
    read = ReadSessionFrames(*reader, o.frames, *cal);
  } else {
    // A live sensor (or a session served by the graspwatch OpenNI2 plugin): colour registered to
    // depth, frames as they come.
    oni2::OpenNi2Options so;
    so.uri = o.sensor;
    so.color = true;
    so.registration = true;
    so.lossless = true;
    auto src = oni2::OpenNi2Source::Open(so);
    if (!src.ok()) return Fail(2, src.status().message());
    oni2::OpenNi2Source& s = **src;
    if (!s.has_color()) return Fail(2, "sensor " + o.sensor + " has no colour stream (the tags are found in colour)");
    set.k = s.intrinsics();
    set.depth_scale = static_cast<float>(s.depth_units_per_metre());
    set.what = "sensor " + (o.sensor.empty() ? std::string("(first device)") : o.sensor);
    cal = std::make_unique<Calibrator>(board, set, std::move(det).value());
    read = s.Start();
    std::vector<std::uint16_t> depth(static_cast<std::size_t>(s.width()) * static_cast<std::size_t>(s.height()));
    std::vector<std::uint8_t> rgb(depth.size() * 3);
    int n = 0;
    while (read.ok() && n < o.frames) {
      if (!s.WaitForFrame(3000)) {
        if (s.AtEnd()) break;
        read = Unavailable("no frame from the sensor for 3 s (after %d of %d)", n, o.frames);
        break;
      }
      oni2::OpenNi2Frame meta;
      bool got = false;
      read = s.Read(depth, rgb, meta, got);
      if (read.ok() && got) read = cal->Frame(n++, rgb, depth);
    }
    s.Stop();
  }
  if (!read.ok()) return Fail(2, set.what + ": " + read.message());
  std::vector<FrameResult>& frames = cal->frames();
  const int total = static_cast<int>(frames.size());
  if (total == 0) return Fail(1, set.what + ": no frames");

  // Outliers among the frames that gave a pose.
  std::vector<Eigen::Isometry3d> poses;
  std::vector<std::size_t> which;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    if (frames[i].reject == Reject::kNone) {
      poses.push_back(frames[i].camera_T_base);
      which.push_back(i);
    }
  }
  const std::vector<bool> out = RejectPoseOutliers(poses);
  std::vector<Eigen::Isometry3d> kept;
  for (std::size_t j = 0; j < which.size(); ++j) {
    if (out[j]) {
      frames[which[j]].reject = Reject::kOutlier;
      frames[which[j]].detail = "camera_T_base far from the other frames' median";
    } else {
      kept.push_back(poses[j]);
    }
  }
  const int need = std::max(3, (total + 1) / 2);
  const int used = static_cast<int>(kept.size());
  // The reasons, most frequent first, each with its frames and the first frame's detail.
  std::map<Reject, std::vector<int>> by_reason;
  std::map<Reject, std::string> detail;
  for (const FrameResult& f : frames) {
    if (f.reject == Reject::kNone) continue;
    by_reason[f.reject].push_back(f.index);
    if (!detail.count(f.reject)) detail[f.reject] = f.detail;
  }
  if (used < need) {
    std::fprintf(stderr, "%s: %s: %d of %d frames usable, %d needed; nothing written\n", kPrefix,
                 ShortPath(set.what).c_str(), used, total, need);
    std::fprintf(stderr, "%s:   board %s (%s, %zu tags of %.1f mm)\n", kPrefix, ShortPath(board_name).c_str(),
                 calib::TagFamilyName(board.family), board.tag_count, board.tag_size * 1000.0);
    for (const auto& [why, list] : by_reason) {
      std::fprintf(stderr, "%s:   frames %s: %s\n", kPrefix, FrameList(list).c_str(), RejectName(why));
      std::fprintf(stderr, "%s:     frame %d: %s\n", kPrefix, list.front(), detail[why].c_str());
    }
    if (by_reason.count(Reject::kNoTag) && static_cast<int>(by_reason[Reject::kNoTag].size()) == total) {
      // The other family on the first frame: a board file naming the wrong family sees nothing.
      const calib::TagFamily other = board.family == calib::TagFamily::kTag36h11 ? calib::TagFamily::kTagStandard41h12
                                                                                  : calib::TagFamily::kTag36h11;
      auto od = board::AprilTagDetector::Create(other);
      std::vector<calib::TagDetection> seen;
      if (od.ok() && (*od)->DetectRgb(cal->first_rgb(), set.k.width, set.k.height, seen).ok() && !seen.empty()) {
        std::vector<int> ids;
        for (const auto& t : seen) ids.push_back(t.id);
        std::fprintf(stderr, "%s:   frame 0 shows %zu %s tags (%s), the board file says %s: wrong family?\n",
                     kPrefix, seen.size(), calib::TagFamilyName(other), IdList(ids).c_str(),
                     calib::TagFamilyName(board.family));
      } else if (!cal->foreign().empty()) {
        std::fprintf(stderr, "%s:   tags seen (%s) are none of the board's: wrong board file?\n", kPrefix,
                     IdList(cal->foreign()).c_str());
      } else {
        std::fprintf(stderr, "%s:   is the board in view, lit and not too far?\n", kPrefix);
      }
    }
    return 1;
  }

  const Eigen::Isometry3d mean = AveragePoses(kept);
  const Eigen::Matrix<double, 6, 1> spread = PoseSpread(kept, mean);
  // Reprojection per corner (tag id, corner) over the used frames, and over all of them.
  std::map<std::pair<int, int>, std::pair<double, int>> per_corner;
  double sq = 0.0;
  int corners = 0, with_depth = 0;
  double distance = 0.0;
  for (const FrameResult& f : frames) {
    if (f.reject != Reject::kNone) continue;
    with_depth += f.used_depth;
    distance += f.board_distance_m / used;
    for (std::size_t t = 0; t < f.tags.size(); ++t) {
      for (int c = 0; c < 4; ++c) {
        const double e = f.corner_error_px[4 * t + static_cast<std::size_t>(c)];
        auto& pc = per_corner[{f.tags[t].id, c}];
        pc.first += e * e;
        ++pc.second;
        sq += e * e;
        ++corners;
      }
    }
  }
  std::pair<int, int> worst{-1, -1};
  double worst_rms = -1.0;
  for (const auto& [key, v] : per_corner) {
    const double rms = std::sqrt(v.first / v.second);
    if (rms > worst_rms) {
      worst_rms = rms;
      worst = key;
    }
  }
  if (!o.quiet) {
  std::printf("%s: %s\n", kPrefix, ShortPath(set.what).c_str());
  std::printf("board: %s (%s, %zu tags of %.1f mm)\n", ShortPath(board_name).c_str(),
              calib::TagFamilyName(board.family), board.tag_count, board.tag_size * 1000.0);
  std::printf("frames: %d read, %d used (%d with the depth plane), %d rejected; board at %.3f m\n", total, used,
              with_depth, total - used, distance);
  for (const auto& [why, list] : by_reason) {
    std::printf("  rejected, frames %s: %s\n", FrameList(list).c_str(), RejectName(why));
    std::printf("    frame %d: %s\n", list.front(), detail[why].c_str());
  }
  // How often each of the board's tags was found (a tag hidden by the hand shows here).
  std::string seen = "tags found (in frames of " + std::to_string(total) + "):";
  for (std::size_t t = 0; t < board.tag_count && t < 16; ++t) {
    int count = 0;
    for (const FrameResult& f : frames) {
      for (const auto& d : f.tags) count += d.id == board.tags[t].id;
    }
    seen += " " + std::to_string(board.tags[t].id) + " (" + std::to_string(count) + ")";
  }
  std::printf("%s%s\n", seen.c_str(), board.tag_count > 16 ? " ..." : "");
  std::printf("# camera <- hand base (camera x right, y down, z forward), row-major 4x4, metres\n");
  std::printf("# = camera_T_board (C_T_MA) * MA_T_FA of the board file\n");
  PrintMatrix(mean.matrix());
  std::printf("std dev per frame: translation x %.2f y %.2f z %.2f mm, rotation about x %.3f y %.3f z %.3f deg\n",
              spread(3) * 1000, spread(4) * 1000, spread(5) * 1000, spread(0) * kRadToDeg, spread(1) * kRadToDeg,
              spread(2) * kRadToDeg);
  std::printf("reprojection: RMS %.3f px over %d corners; worst corner (tag %d corner %d) RMS %.3f px\n",
              std::sqrt(sq / std::max(corners, 1)), corners, worst.first, worst.second, worst_rms);
  if (set.has_distortion) std::printf("warning: the session's lens distortion is ignored (corners not undistorted)\n");
  if (set.has_truth_rig) {
    const double dt = (mean.translation() - set.rig.translation()).norm();
    const double da = AngleBetween(mean.linear(), set.rig.linear());
    std::printf("vs the session's rig.yaml camera_T_base: %.2f mm, %.3f deg\n", dt * 1000, da * kRadToDeg);
  }
  }
  if (!o.write.empty()) {
    auto edited = ReplaceCameraTBase(rig_text, mean.matrix(), o.write);
    if (!edited.ok()) return Fail(1, edited.status().message());
    const Status s = ReplaceFileKeepingBackup(o.write, *edited, rig_text);
    if (!s.ok()) return Fail(1, std::string(s.message()) + " (nothing written)");
    if (!o.quiet) std::printf("wrote camera_T_base into %s (the previous file: .bak)\n", ShortPath(o.write).c_str());
  }
  return 0;
}

}  // namespace gw::host
