#include "recording/gwrec_session.h"

#include "common/bounded_file.h"
#include "recording/gwrec_checksum.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <limits>
#include <system_error>
#include <utility>
#include <vector>

#include "gwrec_generated.h"

namespace gw::rec {
namespace {

namespace fb = ::gw::gwrec;

static_assert(std::endian::native == std::endian::little,
              "a .gwrec is little-endian and read in place");
static_assert(kGwrecMaxBytes < FLATBUFFERS_MAX_BUFFER_SIZE);

constexpr std::uint32_t kMaxImageSide = 8192;
// Upper bounds of the bytes one record adds to the builder beyond its payload: the table with its
// vtable, one length prefix and up to 7 alignment bytes per vector, the offset in the parent
// vector. Used only to refuse a frame before the builder would pass the size limit.
constexpr std::size_t kFrameOverhead = 128;
constexpr std::size_t kCanOverhead = 96;
constexpr std::size_t kStringOverhead = 16;
// Bytes Finish adds besides the frames vector: the root table, its vtable, the root offset,
// the identifier and the final alignment.
constexpr std::size_t kFinishReserve = 256;

// ---- the rules both sides apply (the writer with kInvalidArgument, the reader with kDataLoss)

Status CheckCamera(StatusCode code, unsigned width, unsigned height, float fx, float fy, float cx,
                   float cy, float depth_scale) {
  if (width < 1 || width > kMaxImageSide || height < 1 || height > kMaxImageSide)
    return Status(code, "camera: size %ux%u outside 1..%u", width, height, kMaxImageSide);
  if (!std::isfinite(fx) || !std::isfinite(fy) || fx <= 0.0f || fy <= 0.0f)
    return Status(code, "camera: focal length fx=%g fy=%g must be finite and > 0",
                  static_cast<double>(fx), static_cast<double>(fy));
  if (!std::isfinite(cx) || !std::isfinite(cy))
    return Status(code, "camera: principal point cx=%g cy=%g must be finite",
                  static_cast<double>(cx), static_cast<double>(cy));
  if (!std::isfinite(depth_scale) || depth_scale <= 0.0f)
    return Status(code, "camera: depth_scale %g must be finite and > 0",
                  static_cast<double>(depth_scale));
  return Status::Ok();
}

// `m` row-major, 16 values.
Status CheckPose(StatusCode code, const double* m) {
  for (int k = 0; k < 16; ++k)
    if (!std::isfinite(m[k]))
      return Status(code, "rig.camera_T_base[%d][%d] is not finite", k / 4, k % 4);
  if (m[12] != 0.0 || m[13] != 0.0 || m[14] != 0.0 || m[15] != 1.0)
    return Status(code, "rig.camera_T_base: last row is %g %g %g %g, expected 0 0 0 1", m[12],
                  m[13], m[14], m[15]);
  // A rotation, as rig.yaml's reader requires (session_text.cpp): orthonormal to 1e-3, det > 0.
  double err = 0.0;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      double dot = 0.0;
      for (int k = 0; k < 3; ++k) dot += m[4 * k + i] * m[4 * k + j];
      err = std::max(err, std::fabs(dot - (i == j ? 1.0 : 0.0)));
    }
  }
  if (!(err <= 1e-3))
    return Status(code, "rig.camera_T_base: 3x3 block not orthonormal (max |R^T R - I| = %.3g > 1e-3)", err);
  const double det = m[0] * (m[5] * m[10] - m[6] * m[9]) - m[1] * (m[4] * m[10] - m[6] * m[8]) +
                     m[2] * (m[4] * m[9] - m[5] * m[8]);
  if (!(det > 0.0))
    return Status(code, "rig.camera_T_base: 3x3 block has det %.3g: a reflection, not a rotation", det);
  return Status::Ok();
}

Status CheckCan(StatusCode code, std::size_t i, double timestamp, double previous,
                std::uint32_t id, bool extended, bool fd, unsigned fd_flags, unsigned len,
                std::size_t data_size) {
  if (!std::isfinite(timestamp)) return Status(code, "can[%zu]: timestamp is not finite", i);
  if (timestamp < previous)
    return Status(code, "can[%zu]: timestamp %.6f before the previous record's %.6f", i,
                  timestamp, previous);
  const std::uint32_t max_id = extended ? 0x1FFFFFFFu : 0x7FFu;
  if (id > max_id)
    return Status(code, "can[%zu]: id 0x%X exceeds %s bits", i, id, extended ? "29" : "11");
  const unsigned max_len = fd ? 64u : 8u;
  if (len > max_len)
    return Status(code, "can[%zu]: len %u exceeds %u (%s)", i, len, max_len,
                  fd ? "CAN FD" : "classic CAN");
  if (len > data_size)
    return Status(code, "can[%zu]: len %u but only %zu data bytes", i, len, data_size);
  if (fd_flags > 3u || (!fd && fd_flags != 0u))
    return Status(code, "can[%zu]: fd_flags 0x%X (only BRS 1 and ESI 2, on CAN FD frames)", i, fd_flags);
  return Status::Ok();
}

struct FrameShape {
  std::size_t pixels = 0;  // width * height
  std::size_t joints = 0;  // joint names
};

Status CheckFrame(StatusCode code, const FrameShape& shape, std::size_t i, double timestamp,
                  double previous, std::size_t depth, std::size_t rgb, std::size_t joints) {
  if (!std::isfinite(timestamp)) return Status(code, "frame %zu: timestamp is not finite", i);
  if (timestamp < previous)
    return Status(code, "frame %zu: timestamp %.6f before the previous frame's %.6f", i,
                  timestamp, previous);
  if (depth != shape.pixels)
    return Status(code, "frame %zu: depth has %zu values, expected width*height = %zu", i, depth,
                  shape.pixels);
  if (rgb != 0 && rgb != 3 * shape.pixels)
    return Status(code, "frame %zu: rgb has %zu bytes, expected 0 or width*height*3 = %zu", i,
                  rgb, 3 * shape.pixels);
  if (joints != shape.joints)
    return Status(code, "frame %zu: %zu joint values for %zu joint names", i, joints,
                  shape.joints);
  return Status::Ok();
}

// The tail of a long path, so that a truncated Status message keeps the reason.
std::string ShortPath(const std::string& path) {
  constexpr std::size_t kKeep = 48;
  return path.size() <= kKeep ? path : "..." + path.substr(path.size() - kKeep);
}

Status WithPath(const Status& s, const std::string& path) {
  return Status(s.code(), "%s: %s", ShortPath(path).c_str(), s.message());
}

std::string ToString(const flatbuffers::String* s) {
  return s != nullptr ? std::string(s->data(), s->size()) : std::string();
}

template <typename T>
std::span<const T> ToSpan(const flatbuffers::Vector<T>* v) {
  if (v == nullptr) return {};
  return {v->data(), static_cast<std::size_t>(v->size())};
}

// ---- reading

// A read-only private mapping of a whole file; unmapped on destruction.
class Mapping {
 public:
  Mapping() = default;
  Mapping(const void* data, std::size_t size) : data_(data), size_(size) {}
  Mapping(Mapping&& o) noexcept : data_(std::exchange(o.data_, nullptr)), size_(o.size_) {}
  Mapping& operator=(Mapping&&) = delete;
  Mapping(const Mapping&) = delete;
  ~Mapping() {
    if (data_ != nullptr) munmap(const_cast<void*>(data_), size_);
  }
  [[nodiscard]] std::span<const std::uint8_t> bytes() const {
    return {static_cast<const std::uint8_t*>(data_), size_};
  }

 private:
  const void* data_ = nullptr;
  std::size_t size_ = 0;
};

class GwrecReader final : public SessionReader {
 public:
  // Verifies `bytes` and builds the SessionInfo. `mapping` (possibly empty) owns the bytes.
  static Result<std::unique_ptr<SessionReader>> Open(std::span<const std::uint8_t> bytes,
                                                     Mapping mapping);

  [[nodiscard]] const SessionInfo& info() const override { return info_; }

  [[nodiscard]] Status View(std::size_t i, FrameView& out) override {
    const fb::Frame* f = nullptr;
    GW_RETURN_IF_ERROR(Get(i, f));
    out.index = i;
    out.timestamp = f->timestamp();
    out.depth = ToSpan(f->depth());
    out.rgb = ToSpan(f->rgb());
    out.joints = ToSpan(f->joints());
    SetTruth(*f, out.has_truth, out.truth);
    return Status::Ok();
  }

  [[nodiscard]] Status Read(std::size_t i, SessionFrame& out) override {
    const fb::Frame* f = nullptr;
    GW_RETURN_IF_ERROR(Get(i, f));
    out.index = i;
    out.timestamp = f->timestamp();
    const auto depth = ToSpan(f->depth());
    const auto rgb = ToSpan(f->rgb());
    const auto joints = ToSpan(f->joints());
    out.depth.assign(depth.begin(), depth.end());
    out.rgb.assign(rgb.begin(), rgb.end());
    out.joints.assign(joints.begin(), joints.end());
    SetTruth(*f, out.has_truth, out.truth);
    return Status::Ok();
  }

 private:
  GwrecReader(Mapping mapping, const fb::Recording* root)
      : mapping_(std::move(mapping)), frames_(root->frames()) {}

  Status Get(std::size_t i, const fb::Frame*& f) const {
    if (i >= info_.frames)
      return InvalidArgument("frame %zu out of range (the session has %zu)", i, info_.frames);
    f = frames_->Get(static_cast<flatbuffers::uoffset_t>(i));
    return Status::Ok();
  }

  static void SetTruth(const fb::Frame& f, bool& has, FrameTruth& truth) {
    const fb::Truth* t = f.truth();
    has = t != nullptr;
    truth = has ? FrameTruth{t->deformed(), t->contact(), t->in_hand()} : FrameTruth{};
  }

  // Fills info_ from a verified root; the semantic checks of the file comment.
  Status Load(const fb::Recording& root);

  Mapping mapping_;
  const flatbuffers::Vector<flatbuffers::Offset<fb::Frame>>* frames_;
  SessionInfo info_;
};

Result<std::unique_ptr<SessionReader>> GwrecReader::Open(std::span<const std::uint8_t> bytes,
                                                         Mapping mapping) {
  if (reinterpret_cast<std::uintptr_t>(bytes.data()) % 8 != 0)
    return InvalidArgument("buffer is not 8-byte aligned");
  if (bytes.size() > kGwrecMaxBytes)
    return InvalidArgument("%zu bytes exceed the .gwrec limit of %zu", bytes.size(),
                           kGwrecMaxBytes);
  // The checksum trailer (gwrec_checksum.h) first: every byte is checked before any is parsed,
  // and the FlatBuffers buffer is what precedes the trailer. A file without one is accepted
  // only at format version 1 (written before checksums), with a warning.
  const bool has_trailer = FindGwrecTrailer(bytes) == GwrecTrailerKind::kPresent;
  if (has_trailer) {
    std::size_t buffer_bytes = 0;
    GW_RETURN_IF_ERROR(VerifyGwrecTrailer(bytes, buffer_bytes));
    if (buffer_bytes < 16)
      return DataLoss("not a .gwrec: %zu bytes before the trailer are too short", buffer_bytes);
    bytes = bytes.first(buffer_bytes);
  }
  // Root offset + identifier, plus the smallest possible table.
  if (bytes.size() < 16)
    return DataLoss("not a .gwrec: %zu bytes are too short", bytes.size());
  if (!fb::RecordingBufferHasIdentifier(bytes.data())) {
    char id[5] = {};
    for (int k = 0; k < 4; ++k) {
      const auto c = static_cast<char>(bytes[4 + static_cast<std::size_t>(k)]);
      id[k] = (c >= 0x20 && c < 0x7F) ? c : '?';
    }
    return DataLoss("not a .gwrec: file identifier \"%s\", expected \"%s\"", id,
                    fb::RecordingIdentifier());
  }
  flatbuffers::Verifier::Options options;
  // Recording -> frames -> Frame -> depth is the deepest path (4); headroom for added fields.
  options.max_depth = 8;
  // Every table the writer makes holds its vtable offset and at least one field (8 bytes), so a
  // real file has fewer tables than this; the bound caps the time a hostile file can cost.
  options.max_tables = static_cast<flatbuffers::uoffset_t>(bytes.size() / 8 + 16);
  options.check_alignment = true;
  flatbuffers::Verifier verifier(bytes.data(), bytes.size(), options);
  if (!fb::VerifyRecordingBuffer(verifier))
    return DataLoss("corrupt or truncated .gwrec (%zu bytes): FlatBuffers verification failed",
                    bytes.size());
  const fb::Recording* root = fb::GetRecording(bytes.data());
  const std::uint32_t version = root->format_version();
  if (version != kGwrecFormatVersion && version != kGwrecFormatVersionUnchecked)
    return DataLoss("format version %u not supported (this build reads %u and %u)", version,
                    kGwrecFormatVersionUnchecked, kGwrecFormatVersion);
  if (version == kGwrecFormatVersion && !has_trailer)
    return DataLoss("checksum trailer missing: no \"GWRCSUMS\" at the end (byte %zu): cut short?",
                    bytes.size());
  std::unique_ptr<GwrecReader> reader(new GwrecReader(std::move(mapping), root));
  GW_RETURN_IF_ERROR(reader->Load(*root));
  if (!has_trailer)
    reader->info_.warnings.push_back(
        "format version 1: no checksums, corruption cannot be detected (graspwatch convert "
        "rewrites it with them)");
  return std::unique_ptr<SessionReader>(std::move(reader));
}

Status GwrecReader::Load(const fb::Recording& root) {
  constexpr StatusCode kBad = StatusCode::kDataLoss;
  const fb::Camera* cam = root.camera();
  if (cam == nullptr) return DataLoss("camera missing");
  GW_RETURN_IF_ERROR(CheckCamera(kBad, cam->width(), cam->height(), cam->fx(), cam->fy(),
                                 cam->cx(), cam->cy(), cam->depth_scale()));
  const fb::Rig* rig = root.rig();
  if (rig == nullptr) return DataLoss("rig missing");
  const fb::Matrix4d* pose = rig->camera_T_base();
  if (pose == nullptr) return DataLoss("rig.camera_T_base missing");
  double m[16];
  for (flatbuffers::uoffset_t k = 0; k < 16; ++k) m[k] = pose->m()->Get(k);
  GW_RETURN_IF_ERROR(CheckPose(kBad, m));
  if (frames_ == nullptr || frames_->size() == 0) return DataLoss("no frames");

  const FrameShape shape{std::size_t{cam->width()} * cam->height(),
                         root.joint_names() != nullptr ? root.joint_names()->size() : 0u};
  double previous = -std::numeric_limits<double>::infinity();
  bool has_rgb = false, has_truth = false;
  for (flatbuffers::uoffset_t i = 0; i < frames_->size(); ++i) {
    const fb::Frame* f = frames_->Get(i);
    const std::size_t depth = f->depth() != nullptr ? f->depth()->size() : 0u;
    const std::size_t rgb = f->rgb() != nullptr ? f->rgb()->size() : 0u;
    const std::size_t joints = f->joints() != nullptr ? f->joints()->size() : 0u;
    GW_RETURN_IF_ERROR(CheckFrame(kBad, shape, i, f->timestamp(), previous, depth, rgb, joints));
    previous = f->timestamp();
    has_rgb = has_rgb || rgb != 0;
    has_truth = has_truth || f->truth() != nullptr;
  }

  std::vector<CanRecord> can;
  if (const auto* records = root.can(); records != nullptr) {
    can.reserve(records->size());
    previous = -std::numeric_limits<double>::infinity();
    for (flatbuffers::uoffset_t i = 0; i < records->size(); ++i) {
      const fb::CanFrame* r = records->Get(i);
      const auto bytes = ToSpan(r->data());
      GW_RETURN_IF_ERROR(CheckCan(kBad, i, r->timestamp(), previous, r->id(), r->extended(),
                                  r->fd(), r->fd_flags(), r->len(), bytes.size()));
      previous = r->timestamp();
      // Filled locally and appended: GCC 12 cannot see that can[i] of a resize()d vector is
      // non-empty storage and reported a false -Warray-bounds on the copy below (armhf -O2).
      CanRecord c;
      c.timestamp = r->timestamp();
      c.id = r->id();
      c.extended = r->extended();
      c.fd = r->fd();
      c.fd_flags = r->fd_flags();
      c.len = r->len();
      // CheckCan bounded len by 64 and by the stored vector; the min states it for the compiler.
      const std::size_t n = std::min({std::size_t{c.len}, sizeof c.data, bytes.size()});
      if (n > 0) std::memcpy(c.data, bytes.data(), n);
      c.interface = ToString(r->interface());
      can.push_back(std::move(c));
    }
  }

  SessionInfo& info = info_;
  info.intrinsics.width = cam->width();
  info.intrinsics.height = cam->height();
  info.intrinsics.fx = cam->fx();
  info.intrinsics.fy = cam->fy();
  info.intrinsics.cx = cam->cx();
  info.intrinsics.cy = cam->cy();
  info.depth_scale = cam->depth_scale();
  info.distortion_model = ToString(cam->distortion_model());
  const auto distortion = ToSpan(cam->distortion());
  info.distortion.assign(distortion.begin(), distortion.end());
  info.urdf = ToString(root.urdf());
  info.object = ToString(root.object());
  info.scenario = ToString(root.scenario());
  info.board_yaml = ToString(root.board_yaml());
  info.base_link = ToString(rig->base_link());
  info.palm_link = ToString(rig->palm_link());
  info.fingertip_links.clear();
  if (const auto* tips = rig->fingertip_links(); tips != nullptr)
    for (const flatbuffers::String* s : *tips) info.fingertip_links.push_back(ToString(s));
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) info.camera_T_base(r, c) = m[4 * r + c];
  info.joint_names.clear();
  if (const auto* names = root.joint_names(); names != nullptr)
    for (const flatbuffers::String* s : *names) info.joint_names.push_back(ToString(s));
  info.frames = frames_->size();
  info.has_rgb = has_rgb;
  info.has_truth = has_truth;
  info.can = std::move(can);
  info.warnings.clear();
  return Status::Ok();
}

// Reads errno first: building the path string may allocate, which may change errno.
Status Errno(const char* what, const std::string& path) {
  const int err = errno;
  return Unavailable("cannot %s %s: %s", what, ShortPath(path).c_str(), std::strerror(err));
}

// ---- writing

// Where a recording is written before it takes its name: PATH.partial-PID.
std::string PartialName(const std::string& path, long pid) { return path + ".partial-" + std::to_string(pid); }

// The partial files of `path` (PATH.partial-PID) whose writer process is gone: a killed
// write's leftover, removed by the next write of the same recording.
void RemoveStalePartials(const std::string& path) {
  // std::filesystem, not readdir(3): a 32-bit build's readdir fails with EOVERFLOW on a 64-bit
  // host's directories (armhf under qemu-user).
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path p(path);
  const fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
  const std::string prefix = p.filename().string() + ".partial-";
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.rfind(prefix, 0) != 0) continue;
    const std::string digits = name.substr(prefix.size());
    if (digits.empty() || digits.size() > 9 || digits.find_first_not_of("0123456789") != std::string::npos) continue;
    const long pid = std::stol(digits);
    if (pid > 0 && ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) {
      std::error_code rm;
      fs::remove(it->path(), rm);
    }
  }
}

class GwrecWriter final : public SessionWriter {
 public:
  GwrecWriter(std::string path, std::size_t max_bytes, bool overwrite)
      : path_(std::move(path)), max_bytes_(max_bytes), overwrite_(overwrite), builder_(1u << 20) {}

  [[nodiscard]] Status Begin(const SessionInfo& info) override;
  [[nodiscard]] Status Append(const SessionFrame& frame) override;
  [[nodiscard]] Status Finish() override;

 private:
  enum class State { kNew, kBegun, kFinished };

  // The builder's size if `more` bytes were added now and Finish ran after.
  [[nodiscard]] std::size_t Projected(std::size_t more) const {
    const std::size_t buffer = builder_.GetSize() + more + 4 * (frames_.size() + 1) + kFinishReserve;
    return buffer + GwrecTrailerBytes(buffer);
  }
  Status WriteFile(std::span<const std::uint8_t> buffer, std::span<const std::uint8_t> trailer) const;

  std::string path_;
  std::size_t max_bytes_;
  bool overwrite_ = false;
  State state_ = State::kNew;
  flatbuffers::FlatBufferBuilder builder_;
  FrameShape shape_;
  double last_timestamp_ = -std::numeric_limits<double>::infinity();
  flatbuffers::Offset<fb::Camera> camera_;
  flatbuffers::Offset<fb::Rig> rig_;
  flatbuffers::Offset<flatbuffers::String> urdf_;
  flatbuffers::Offset<flatbuffers::String> object_;
  flatbuffers::Offset<flatbuffers::String> scenario_;
  flatbuffers::Offset<flatbuffers::String> board_;  // 0 (absent) without a board: same bytes as before
  flatbuffers::Offset<flatbuffers::Vector<flatbuffers::Offset<flatbuffers::String>>> joints_;
  flatbuffers::Offset<flatbuffers::Vector<flatbuffers::Offset<fb::CanFrame>>> can_;
  std::vector<flatbuffers::Offset<fb::Frame>> frames_;
};

Status GwrecWriter::Begin(const SessionInfo& info) {
  if (state_ != State::kNew) return FailedPrecondition("gwrec writer: Begin called twice");
  constexpr StatusCode kBad = StatusCode::kInvalidArgument;
  const Intrinsics& in = info.intrinsics;
  GW_RETURN_IF_ERROR(
      CheckCamera(kBad, in.width, in.height, in.fx, in.fy, in.cx, in.cy, info.depth_scale));
  double m[16];
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m[4 * r + c] = info.camera_T_base(r, c);
  GW_RETURN_IF_ERROR(CheckPose(kBad, m));
  double previous = -std::numeric_limits<double>::infinity();
  std::size_t bytes = info.urdf.size() + info.object.size() + info.scenario.size() + info.base_link.size() + info.palm_link.size() +
                      info.board_yaml.size() +
                      info.distortion_model.size() + 8 * info.distortion.size() +
                      16 * kStringOverhead;
  for (std::size_t i = 0; i < info.can.size(); ++i) {
    const CanRecord& r = info.can[i];
    GW_RETURN_IF_ERROR(CheckCan(kBad, i, r.timestamp, previous, r.id, r.extended, r.fd, r.fd_flags, r.len,
                                sizeof(r.data)));
    previous = r.timestamp;
    bytes += kCanOverhead + r.len + r.interface.size();
  }
  for (const std::string& s : info.fingertip_links) bytes += s.size() + kStringOverhead;
  for (const std::string& s : info.joint_names) bytes += s.size() + kStringOverhead;
  if (Projected(bytes) > max_bytes_)
    return ResourceExhausted("gwrec: the session header (URDF, names, %zu CAN records) needs "
                             "~%zu bytes, over the %zu-byte limit",
                             info.can.size(), bytes, max_bytes_);

  // Every part is its own FlatBuffers object; Finish ties them to the root.
  std::vector<flatbuffers::Offset<fb::CanFrame>> can(info.can.size());
  for (std::size_t i = 0; i < info.can.size(); ++i) {
    const CanRecord& r = info.can[i];
    // Shared: one copy of "can0" for the whole session.
    const auto interface = builder_.CreateSharedString(r.interface);
    const auto data = builder_.CreateVector(r.data, r.len);
    can[i] = fb::CreateCanFrame(builder_, r.timestamp, r.id, r.extended, r.fd, r.len, data,
                                interface, r.fd_flags);
  }
  can_ = builder_.CreateVector(can);
  const auto distortion_model = builder_.CreateString(info.distortion_model);
  const auto distortion = builder_.CreateVector(info.distortion);
  camera_ = fb::CreateCamera(builder_, in.width, in.height, in.fx, in.fy, in.cx, in.cy,
                             info.depth_scale, distortion_model, distortion);
  const auto base_link = builder_.CreateString(info.base_link);
  const auto palm_link = builder_.CreateString(info.palm_link);
  const auto tips = builder_.CreateVectorOfStrings(info.fingertip_links);
  const fb::Matrix4d pose(flatbuffers::span<const double, 16>(m, 16));
  rig_ = fb::CreateRig(builder_, base_link, tips, palm_link, &pose);
  urdf_ = builder_.CreateString(info.urdf);
  object_ = builder_.CreateString(info.object);
  scenario_ = builder_.CreateString(info.scenario);
  if (!info.board_yaml.empty()) board_ = builder_.CreateString(info.board_yaml);
  joints_ = builder_.CreateVectorOfStrings(info.joint_names);
  shape_ = FrameShape{std::size_t{in.width} * in.height, info.joint_names.size()};
  state_ = State::kBegun;
  return Status::Ok();
}

Status GwrecWriter::Append(const SessionFrame& frame) {
  if (state_ != State::kBegun)
    return FailedPrecondition(state_ == State::kNew ? "gwrec writer: Append before Begin"
                                                    : "gwrec writer: Append after Finish");
  const std::size_t n = frames_.size();
  if (frame.index != n)
    return InvalidArgument("gwrec: frame index %zu, expected %zu (the frames appended so far)",
                           frame.index, n);
  GW_RETURN_IF_ERROR(CheckFrame(StatusCode::kInvalidArgument, shape_, n, frame.timestamp,
                                last_timestamp_, frame.depth.size(), frame.rgb.size(),
                                frame.joints.size()));
  const std::size_t bytes = 2 * frame.depth.size() + frame.rgb.size() +
                            4 * frame.joints.size() + kFrameOverhead;
  if (Projected(bytes) > max_bytes_) {
    const std::size_t room = max_bytes_ > Projected(0) ? max_bytes_ - Projected(0) : 0;
    return ResourceExhausted("gwrec: frame %zu would pass the %zu-byte file limit; %zu frames "
                             "of %zu bytes fit in one file",
                             n, max_bytes_, n + room / (bytes + 4), bytes);
  }
  const auto depth = builder_.CreateVector(frame.depth);
  flatbuffers::Offset<flatbuffers::Vector<std::uint8_t>> rgb;
  if (!frame.rgb.empty()) rgb = builder_.CreateVector(frame.rgb);
  const auto joints = builder_.CreateVector(frame.joints);
  const fb::Truth truth(frame.truth.deformed, frame.truth.contact, frame.truth.in_hand);
  frames_.push_back(fb::CreateFrame(builder_, frame.timestamp, depth, rgb, joints,
                                    frame.has_truth ? &truth : nullptr));
  last_timestamp_ = frame.timestamp;
  return Status::Ok();
}

Status GwrecWriter::Finish() {
  if (state_ != State::kBegun)
    return FailedPrecondition(state_ == State::kNew ? "gwrec writer: Finish before Begin"
                                                    : "gwrec writer: Finish called twice");
  if (frames_.empty()) return FailedPrecondition("gwrec writer: no frames appended");
  const auto frames = builder_.CreateVector(frames_);
  const auto root =
      fb::CreateRecording(builder_, kGwrecFormatVersion, camera_, rig_, urdf_, joints_, frames,
                          can_, object_, scenario_, board_);
  fb::FinishRecordingBuffer(builder_, root);
  state_ = State::kFinished;
  const std::span<const std::uint8_t> buffer(builder_.GetBufferPointer(), builder_.GetSize());
  std::vector<std::uint8_t> trailer(GwrecTrailerBytes(buffer.size()));
  Status s = WriteGwrecTrailer(buffer, kGwrecSectionBytes, trailer);
  if (s.ok()) s = WriteFile(buffer, trailer);
  builder_.Reset();  // releases the buffer
  frames_ = {};
  return s;
}

// Writes all of `bytes` to `fd`; false with errno set on failure.
bool WriteAll(int fd, std::span<const std::uint8_t> bytes) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t w = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) {
      if (w == 0) errno = EIO;  // no progress and no error: do not loop forever
      return false;
    }
    done += static_cast<std::size_t>(w);
  }
  return true;
}

Status GwrecWriter::WriteFile(std::span<const std::uint8_t> buffer,
                              std::span<const std::uint8_t> trailer) const {
  const std::string tmp = PartialName(path_, ::getpid());
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return Errno("create", tmp);
  if (!WriteAll(fd, buffer) || !WriteAll(fd, trailer)) {
    const Status s = Errno("write", tmp);
    ::close(fd);
    ::unlink(tmp.c_str());
    return s;
  }
  // fsync before rename: otherwise a crash can leave the new name on an empty file.
  if (::fsync(fd) != 0) {
    const Status s = Errno("fsync", tmp);
    ::close(fd);
    ::unlink(tmp.c_str());
    return s;
  }
  if (::close(fd) != 0) {
    const Status s = Errno("close", tmp);
    ::unlink(tmp.c_str());
    return s;
  }
  if (overwrite_) {
    if (::rename(tmp.c_str(), path_.c_str()) != 0) {
      const Status s = Errno("rename onto", path_);
      ::unlink(tmp.c_str());
      return s;
    }
    return Status::Ok();
  }
  // link(2) never replaces: a file that appeared at the name meanwhile is kept (EEXIST), and
  // the recording stays under its partial name, which the message gives.
  if (::link(tmp.c_str(), path_.c_str()) != 0) {
    const int err = errno;
    if (err == EEXIST) {
      // The partial name first: it is what the user needs (a message is at most 118 characters).
      return FailedPrecondition("recording kept as %s: %s appeared meanwhile (not overwritten)",
                                ShortPath(tmp).c_str(), ShortPath(path_).c_str());
    }
    errno = err;
    const Status s = Errno("link onto", path_);
    ::unlink(tmp.c_str());
    return s;
  }
  ::unlink(tmp.c_str());
  return Status::Ok();
}

}  // namespace

Result<std::unique_ptr<SessionReader>> OpenGwrecBuffer(std::span<const std::uint8_t> bytes) {
  Result<std::unique_ptr<SessionReader>> r = GwrecReader::Open(bytes, Mapping());
  if (!r.ok()) return Status(r.status().code(), "buffer: %s", r.status().message());
  return r;
}

Result<std::unique_ptr<SessionReader>> OpenGwrecSession(const std::string& path) {
  // O_NONBLOCK: a FIFO is refused below instead of waiting here for a writer.
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) return Errno("open", path);
  struct stat st = {};
  if (::fstat(fd, &st) != 0) {
    const Status s = Errno("stat", path);
    ::close(fd);
    return s;
  }
  if (!S_ISREG(st.st_mode)) {
    ::close(fd);
    return InvalidArgument("cannot open %s: it is %s, not a file", ShortPath(path).c_str(), files::DescribeFileKind(st.st_mode));
  }
  const auto size = static_cast<std::size_t>(st.st_size);
  if (size < 16 || size > kGwrecMaxBytes) {
    ::close(fd);
    if (size > kGwrecMaxBytes)
      return InvalidArgument("%s: %zu bytes exceed the .gwrec limit of %zu",
                             ShortPath(path).c_str(), size, kGwrecMaxBytes);
    return DataLoss("%s: not a .gwrec: %zu bytes are too short", ShortPath(path).c_str(), size);
  }
  void* p = ::mmap(nullptr, size, PROT_READ, MAP_PRIVATE, fd, 0);
  const int mmap_errno = errno;
  ::close(fd);  // the mapping keeps the file open
  if (p == MAP_FAILED) {
    errno = mmap_errno;
    return Errno("map", path);
  }
  Mapping mapping(p, size);
  const std::span<const std::uint8_t> bytes = mapping.bytes();
  Result<std::unique_ptr<SessionReader>> r = GwrecReader::Open(bytes, std::move(mapping));
  if (!r.ok()) return WithPath(r.status(), path);
  return r;
}

Result<std::unique_ptr<SessionWriter>> CreateGwrecSession(const std::string& path, std::size_t max_bytes,
                                                          bool overwrite) {
  if (max_bytes < 1024 || max_bytes > kGwrecMaxBytes)
    return InvalidArgument("gwrec: size limit %zu outside 1024..%zu", max_bytes, kGwrecMaxBytes);
  if (path.empty()) return InvalidArgument("gwrec: empty path");
  struct stat st = {};
  if (::stat(path.c_str(), &st) == 0) {
    if (!S_ISREG(st.st_mode))
      return FailedPrecondition("%s exists and is %s", ShortPath(path).c_str(), files::DescribeFileKind(st.st_mode));
    if (!overwrite)
      return FailedPrecondition("%s exists (a recording is not overwritten unless asked to)", ShortPath(path).c_str());
  }
  RemoveStalePartials(path);
  return std::unique_ptr<SessionWriter>(new GwrecWriter(path, max_bytes, overwrite));
}

Result<std::unique_ptr<SessionWriter>> CreateGwrecSession(const std::string& path) {
  return CreateGwrecSession(path, kGwrecMaxBytes, false);
}

}  // namespace gw::rec
