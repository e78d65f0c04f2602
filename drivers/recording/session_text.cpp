#include "recording/session_text.h"

#include "can/candump_line.h"
#include "common/file_messages.h"
#include "common/text_fields.h"

#include <yaml-cpp/yaml.h>

#include <Eigen/LU>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <new>
#include <set>
#include <type_traits>
#include <unordered_set>

namespace gw::rec {
namespace {

// ---- messages --------------------------------------------------------------------------------

// The messages: common/file_messages.h (printf-checked).
using files::FileLineError;

std::string Show(std::string_view s, std::size_t max = 24) { return files::QuoteField(s, max); }

bool HasControl(std::string_view s) {
  return std::any_of(s.begin(), s.end(), [](char ch) {
    const auto c = static_cast<unsigned char>(ch);
    return c < 0x20 || c == 0x7F;
  });
}

// ---- lines and fields ------------------------------------------------------------------------

class Lines {
 public:
  explicit Lines(std::string_view text) : text_(text) {}
  bool Next(std::string_view& line) {
    if (pos_ >= text_.size()) return false;
    std::size_t end = text_.find('\n', pos_);
    if (end == std::string_view::npos) end = text_.size();
    line = text_.substr(pos_, end - pos_);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    pos_ = end + 1;
    ++number_;
    return true;
  }
  std::size_t number() const { return number_; }

 private:
  std::string_view text_;
  std::size_t pos_ = 0;
  std::size_t number_ = 0;
};

using text::IsBlank;
using text::SplitBlanks;

std::string_view Trim(std::string_view s) {
  while (!s.empty() && IsBlank(s.front())) s.remove_prefix(1);
  while (!s.empty() && IsBlank(s.back())) s.remove_suffix(1);
  return s;
}


void SplitCsv(std::string_view line, std::vector<std::string_view>& out) {
  out.clear();
  std::size_t b = 0;
  while (true) {
    const std::size_t e = line.find(',', b);
    out.push_back(Trim(line.substr(b, e == std::string_view::npos ? std::string_view::npos : e - b)));
    if (e == std::string_view::npos) break;
    b = e + 1;
  }
}

// ---- numbers ---------------------------------------------------------------------------------

template <typename T>
bool ParseNumber(std::string_view s, T& out) {
  if (s.size() > 1 && s[0] == '+' && s[1] != '-') s.remove_prefix(1);
  if (s.empty()) return false;
  T v{};
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (r.ec != std::errc() || r.ptr != s.data() + s.size()) return false;
  if constexpr (std::is_floating_point_v<T>) {
    if (!std::isfinite(v)) return false;
  }
  out = v;
  return true;
}

template <typename T>
std::string Shortest(T v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof(buf), v);
  return std::string(buf, r.ptr);
}

// ---- YAML ------------------------------------------------------------------------------------

std::size_t LineOf(const YAML::Node& n) {
  const YAML::Mark m = n.Mark();
  return m.line >= 0 ? static_cast<std::size_t>(m.line) + 1 : 0;
}

// yaml-cpp's Node::operator= writes through to the node already referenced, so every node here
// is a fresh const copy (a handle), never reassigned.
// A key given twice in a mapping (yaml-cpp keeps both and a lookup finds the first: the
// second would be silently ignored), at this level and in the mappings below it.
Status CheckKeysOnce(const YAML::Node& map, std::string_view file, int depth) {
  std::vector<std::pair<std::string, std::size_t>> seen;
  for (const auto& kv : map) {
    const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : std::string();
    for (const auto& [k, line] : seen) {
      if (!key.empty() && k == key) {
        return FileLineError(file, LineOf(kv.first), "%s given twice (first at line %zu)", Show(key).c_str(), line);
      }
    }
    seen.emplace_back(key, LineOf(kv.first));
    if (depth > 0 && kv.second.IsMap()) GW_RETURN_IF_ERROR(CheckKeysOnce(kv.second, file, depth - 1));
  }
  return Status::Ok();
}

Result<YAML::Node> LoadYamlMap(std::string_view text, std::string_view file) {
  const YAML::Node root = YAML::Load(std::string(text));
  if (!root.IsMap()) return FileLineError(file, 0, "expected a mapping of 'key: value' lines");
  GW_RETURN_IF_ERROR(CheckKeysOnce(root, file, 2));
  return root;
}

// Unknown keys of a mapping: one warning listing up to four of them.
void WarnUnknownKeys(const YAML::Node& map, std::span<const char* const> known,
                     std::string_view file, std::vector<std::string>& warnings) {
  std::size_t count = 0;
  std::string names;
  for (const auto& kv : map) {
    const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : std::string("<non-scalar>");
    if (std::find_if(known.begin(), known.end(), [&](const char* k) { return key == k; }) !=
        known.end()) {
      continue;
    }
    if (++count <= 4) names += (count > 1 ? ", " : "") + Show(key);
  }
  if (count > 0) {
    warnings.push_back(std::string(file) + ": " + std::to_string(count) + " unknown key" +
                       (count > 1 ? "s" : "") + " ignored (" + names + (count > 4 ? ", ..." : "") + ")");
  }
}

Status Missing(const char* key, std::string_view file, const char* what) {
  return FileLineError(file, 0, "%s missing (%s)", key, what);
}

template <typename T>
Status ToNumber(const YAML::Node& n, std::string_view file, const char* field, T& out) {
  if (!n.IsScalar() || !ParseNumber(n.Scalar(), out)) {
    return FileLineError(file, LineOf(n), "%s: %s is not a finite %s", field,
                n.IsScalar() ? Show(n.Scalar()).c_str() : "a non-scalar",
                std::is_integral_v<T> ? "integer" : "number");
  }
  return Status::Ok();
}

Status ToNumbers(const YAML::Node& n, std::string_view file, const char* field,
                 std::vector<double>& out) {
  if (!n.IsSequence()) return FileLineError(file, LineOf(n), "%s: expected a list of numbers [a, b, ...]", field);
  out.clear();
  for (std::size_t i = 0; i < n.size(); ++i) {
    double v = 0.0;
    GW_RETURN_IF_ERROR(ToNumber(n[i], file, field, v));
    out.push_back(v);
  }
  return Status::Ok();
}

Status ToName(const YAML::Node& n, std::string_view file, const char* field, std::string& out) {
  if (!n.IsScalar() || n.Scalar().empty()) {
    return FileLineError(file, LineOf(n), "%s: expected a non-empty name", field);
  }
  if (HasControl(n.Scalar())) {
    return FileLineError(file, LineOf(n), "%s: %s contains a control character", field, Show(n.Scalar()).c_str());
  }
  out = n.Scalar();
  return Status::Ok();
}

// A name as a YAML scalar: plain when that cannot be misread, else double-quoted.
std::string YamlString(std::string_view s) {
  const bool plain =
      !s.empty() && s != "null" && s != "Null" && s != "NULL" &&
      (std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_') &&
      std::all_of(s.begin(), s.end(), [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.' || c == '/';
      });
  if (plain) return std::string(s);
  std::string o = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') o += '\\';
    o += c;
  }
  return o + "\"";
}

// {rows: r, cols: c, data: [...]} with rows*cols == data size.
Status ToMatrix(const YAML::Node& n, std::string_view file, const char* field, std::vector<double>& data,
                long long& rows, long long& cols) {
  if (!n.IsMap()) return FileLineError(file, LineOf(n), "%s: expected {rows, cols, data}", field);
  const YAML::Node r = n["rows"], c = n["cols"], d = n["data"];
  if (!r || !c || !d) return FileLineError(file, LineOf(n), "%s: needs rows, cols and data", field);
  GW_RETURN_IF_ERROR(ToNumber(r, file, field, rows));
  GW_RETURN_IF_ERROR(ToNumber(c, file, field, cols));
  GW_RETURN_IF_ERROR(ToNumbers(d, file, field, data));
  if (rows < 0 || cols < 0 || rows > 64 || cols > 64 ||
      static_cast<std::size_t>(rows * cols) != data.size()) {
    return FileLineError(file, LineOf(d), "%s: rows x cols = %lld x %lld but data has %zu numbers", field, rows,
                cols, data.size());
  }
  return Status::Ok();
}

Result<CameraYaml> ParseCameraYamlImpl(std::string_view text, std::string_view file) {
  const Result<YAML::Node> loaded = LoadYamlMap(text, file);
  if (!loaded.ok()) return loaded.status();
  const YAML::Node root = *loaded;
  CameraYaml cam;
  static constexpr const char* kKnown[] = {
      "image_width", "image_height", "camera_name", "camera_matrix", "distortion_model",
      "distortion_coefficients", "rectification_matrix", "projection_matrix", "depth_scale"};
  WarnUnknownKeys(root, kKnown, file, cam.warnings);

  long long size[2] = {0, 0};
  const char* size_keys[2] = {"image_width", "image_height"};
  for (int i = 0; i < 2; ++i) {
    const YAML::Node n = root[size_keys[i]];
    if (!n) return Missing(size_keys[i], file, "image size, pixels");
    GW_RETURN_IF_ERROR(ToNumber(n, file, size_keys[i], size[i]));
    if (size[i] < 1 || size[i] > 8192) {
      return FileLineError(file, LineOf(n), "%s: %lld outside 1..8192", size_keys[i], size[i]);
    }
  }
  cam.intrinsics.width = static_cast<std::uint16_t>(size[0]);
  cam.intrinsics.height = static_cast<std::uint16_t>(size[1]);

  if (const YAML::Node n = root["camera_name"]) {
    GW_RETURN_IF_ERROR(ToName(n, file, "camera_name", cam.camera_name));
  }

  const YAML::Node n = root["camera_matrix"];
  if (!n) return Missing("camera_matrix", file, "3x3 intrinsic matrix K");
  std::vector<double> k;
  long long rows = 0, cols = 0;
  GW_RETURN_IF_ERROR(ToMatrix(n, file, "camera_matrix", k, rows, cols));
  if (rows != 3 || cols != 3) {
    return FileLineError(file, LineOf(n), "camera_matrix: expected rows: 3, cols: 3, got %lld x %lld", rows, cols);
  }
  const YAML::Node data = n["data"];
  if (k[3] != 0.0 || k[6] != 0.0 || k[7] != 0.0 || k[8] != 1.0) {
    return FileLineError(file, LineOf(data), "camera_matrix: not a pinhole K (expected [fx s cx 0 fy cy 0 0 1])");
  }
  // Floats read as floats: the round trip through FormatCameraYaml is then exact.
  float* dst[4] = {&cam.intrinsics.fx, &cam.intrinsics.cx, &cam.intrinsics.fy, &cam.intrinsics.cy};
  const int idx[4] = {0, 2, 4, 5};
  const char* names[4] = {"camera_matrix fx", "camera_matrix cx", "camera_matrix fy", "camera_matrix cy"};
  for (int i = 0; i < 4; ++i) GW_RETURN_IF_ERROR(ToNumber(data[idx[i]], file, names[i], *dst[i]));
  if (!(cam.intrinsics.fx > 0.0f) || !(cam.intrinsics.fy > 0.0f)) {
    return FileLineError(file, LineOf(data), "camera_matrix: focal lengths must be > 0, got fx %g fy %g",
                static_cast<double>(cam.intrinsics.fx), static_cast<double>(cam.intrinsics.fy));
  }
  if (k[1] != 0.0) {
    cam.warnings.push_back(std::string(file) + ": camera_matrix skew K[1] = " + Shortest(k[1]) +
                           " ignored (the pipeline's pinhole model has none)");
  }

  if (const YAML::Node d = root["distortion_model"]) {
    if (!d.IsScalar() || HasControl(d.Scalar())) {
      return FileLineError(file, LineOf(d), "distortion_model: expected a name");
    }
    cam.distortion_model = d.Scalar();
  }
  if (const YAML::Node d = root["distortion_coefficients"]) {
    GW_RETURN_IF_ERROR(ToMatrix(d, file, "distortion_coefficients", cam.distortion, rows, cols));
  }
  if (const YAML::Node d = root["depth_scale"]) {
    GW_RETURN_IF_ERROR(ToNumber(d, file, "depth_scale", cam.depth_scale));
    if (!(cam.depth_scale > 0.0f)) {
      return FileLineError(file, LineOf(d), "depth_scale: must be > 0 (raw units per metre), got %g",
                  static_cast<double>(cam.depth_scale));
    }
  }
  return cam;
}

Result<RigYaml> ParseRigYamlImpl(std::string_view text, std::string_view file) {
  const Result<YAML::Node> loaded = LoadYamlMap(text, file);
  if (!loaded.ok()) return loaded.status();
  const YAML::Node root = *loaded;
  RigYaml rig;
  static constexpr const char* kKnown[] = {"base_link", "fingertip_links", "palm_link", "camera_T_base"};
  WarnUnknownKeys(root, kKnown, file, rig.warnings);

  const YAML::Node base = root["base_link"];
  if (!base) return Missing("base_link", file, "URDF link of the hand's base");
  GW_RETURN_IF_ERROR(ToName(base, file, "base_link", rig.base_link));
  const YAML::Node palm = root["palm_link"];
  if (!palm) return Missing("palm_link", file, "URDF link of the palm");
  GW_RETURN_IF_ERROR(ToName(palm, file, "palm_link", rig.palm_link));

  const YAML::Node n = root["fingertip_links"];
  if (!n) return Missing("fingertip_links", file, "list of URDF fingertip links");
  if (!n.IsSequence() || n.size() < 1 || n.size() > 8) {
    return FileLineError(file, LineOf(n), "fingertip_links: expected a list of 1..8 link names");
  }
  for (std::size_t i = 0; i < n.size(); ++i) {
    std::string name;
    GW_RETURN_IF_ERROR(ToName(n[i], file, "fingertip_links", name));
    if (std::find(rig.fingertip_links.begin(), rig.fingertip_links.end(), name) !=
        rig.fingertip_links.end()) {
      return FileLineError(file, LineOf(n[i]), "fingertip_links: %s listed twice", Show(name).c_str());
    }
    rig.fingertip_links.push_back(name);
  }

  const YAML::Node t = root["camera_T_base"];
  if (!t) return Missing("camera_T_base", file, "16 numbers, row-major 4x4");
  std::vector<double> m;
  GW_RETURN_IF_ERROR(ToNumbers(t, file, "camera_T_base", m));
  const std::size_t tl = LineOf(t);
  if (m.size() != 16) {
    return FileLineError(file, tl, "camera_T_base: expected 16 numbers (row-major 4x4), got %zu", m.size());
  }
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) rig.camera_T_base(r, c) = m[static_cast<std::size_t>(4 * r + c)];
  }
  if (m[12] != 0.0 || m[13] != 0.0 || m[14] != 0.0 || m[15] != 1.0) {
    return FileLineError(file, tl, "camera_T_base: last row must be 0 0 0 1, got %g %g %g %g", m[12], m[13],
                m[14], m[15]);
  }
  const Eigen::Matrix3d rot = rig.camera_T_base.topLeftCorner<3, 3>();
  const double err = (rot.transpose() * rot - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (!(err <= 1e-3)) {
    return FileLineError(file, tl, "camera_T_base: 3x3 block not orthonormal (max |R^T R - I| = %.3g > 1e-3)", err);
  }
  const double det = rot.determinant();
  if (!(det > 0.0)) {
    return FileLineError(file, tl, "camera_T_base: 3x3 block has det %.3g: a reflection, not a rotation", det);
  }
  return rig;
}

// Every decoder runs under this guard: yaml-cpp reports errors (and its nesting limit) by
// throwing, and any decoder can run out of memory on a huge input.
template <typename T, typename F>
Result<T> Guarded(std::string_view file, F&& parse) {
  try {
    return parse();
  } catch (const YAML::Exception& e) {
    return FileLineError(file, e.mark.line >= 0 ? static_cast<std::size_t>(e.mark.line) + 1 : 0, "YAML: %s",
                e.msg.c_str());
  } catch (const std::bad_alloc&) {
    return ResourceExhausted("%s: out of memory", std::string(file).c_str());
  } catch (const std::exception& e) {
    return FileLineError(file, 0, "%s", e.what());
  }
}

// ---- CSV -------------------------------------------------------------------------------------

// The first non-blank line, split into fields.
bool CsvHeader(Lines& lines, std::vector<std::string_view>& fields) {
  std::string_view line;
  while (lines.Next(line)) {
    if (Trim(line).empty()) continue;
    SplitCsv(line, fields);
    return true;
  }
  return false;
}

}  // namespace

std::string FormatTimestamp(double seconds) {
  // to_chars, not printf: the text must not depend on the process's LC_NUMERIC.
  char buf[400];
  const auto r = std::to_chars(buf, buf + sizeof(buf), seconds, std::chars_format::fixed, 6);
  if (r.ec != std::errc()) return "nan";  // not reached: a double has at most 309 integer digits
  return std::string(buf, r.ptr);
}

// ---- TUM lists -------------------------------------------------------------------------------

namespace {

Result<std::vector<TumEntry>> ParseTumListImpl(std::string_view text, std::string_view name) {
  std::vector<TumEntry> out;
  Lines lines(text);
  std::string_view line;
  while (lines.Next(line)) {
    const std::string_view t = Trim(line);
    if (t.empty() || t[0] == '#') continue;
    const std::size_t ln = lines.number();
    std::string_view f[2];
    const std::size_t n = SplitBlanks(t, f, 2);
    if (n != 2) {
      return FileLineError(name, ln, "expected 'timestamp filename', got %zu field%s", n, n == 1 ? "" : "s");
    }
    TumEntry e;
    e.line = ln;
    if (!ParseNumber(f[0], e.timestamp)) {
      return FileLineError(name, ln, "timestamp: %s is not a finite number", Show(f[0]).c_str());
    }
    if (!out.empty() && e.timestamp < out.back().timestamp) {
      return FileLineError(name, ln, "timestamp %.6f is before the previous line's %.6f", e.timestamp,
                  out.back().timestamp);
    }
    if (f[1][0] == '/') return FileLineError(name, ln, "filename: %s is absolute", Show(f[1]).c_str());
    if (HasControl(f[1])) return FileLineError(name, ln, "filename: %s has a control character", Show(f[1]).c_str());
    for (std::size_t b = 0; b <= f[1].size();) {
      std::size_t slash = f[1].find('/', b);
      if (slash == std::string_view::npos) slash = f[1].size();
      if (f[1].substr(b, slash - b) == "..") {
        return FileLineError(name, ln, "filename: %s leaves the session folder ('..')", Show(f[1]).c_str());
      }
      b = slash + 1;
    }
    e.file = std::string(f[1]);
    out.push_back(std::move(e));
  }
  return out;
}

}  // namespace

Result<std::vector<TumEntry>> ParseTumList(std::string_view text, std::string_view name) {
  return Guarded<std::vector<TumEntry>>(name, [&] { return ParseTumListImpl(text, name); });
}

std::string FormatTumListHeader(std::string_view what) {
  return "# " + std::string(what) + "\n# file: 'graspwatch session'\n# timestamp filename\n";
}

std::string FormatTumLine(const TumEntry& entry) {
  return FormatTimestamp(entry.timestamp) + " " + entry.file + "\n";
}

// ---- camera.yaml -----------------------------------------------------------------------------

Result<CameraYaml> ParseCameraYaml(std::string_view text, std::string_view name) {
  return Guarded<CameraYaml>(name, [&] { return ParseCameraYamlImpl(text, name); });
}

std::string FormatCameraYaml(const CameraYaml& c) {
  const Intrinsics& k = c.intrinsics;
  const std::string fx = Shortest(k.fx), fy = Shortest(k.fy), cx = Shortest(k.cx), cy = Shortest(k.cy);
  std::string o;
  o += "image_width: " + std::to_string(k.width) + "\n";
  o += "image_height: " + std::to_string(k.height) + "\n";
  if (!c.camera_name.empty()) o += "camera_name: " + YamlString(c.camera_name) + "\n";
  o += "camera_matrix:\n  rows: 3\n  cols: 3\n";
  o += "  data: [" + fx + ", 0, " + cx + ", 0, " + fy + ", " + cy + ", 0, 0, 1]\n";
  o += "distortion_model: " + YamlString(c.distortion_model) + "\n";
  o += "distortion_coefficients:\n  rows: 1\n  cols: " + std::to_string(c.distortion.size()) + "\n  data: [";
  for (std::size_t i = 0; i < c.distortion.size(); ++i) o += (i ? ", " : "") + Shortest(c.distortion[i]);
  o += "]\n";
  o += "rectification_matrix:\n  rows: 3\n  cols: 3\n  data: [1, 0, 0, 0, 1, 0, 0, 0, 1]\n";
  o += "projection_matrix:\n  rows: 3\n  cols: 4\n";
  o += "  data: [" + fx + ", 0, " + cx + ", 0, 0, " + fy + ", " + cy + ", 0, 0, 0, 1, 0]\n";
  o += "depth_scale: " + Shortest(c.depth_scale) + "\n";
  return o;
}

// ---- rig.yaml --------------------------------------------------------------------------------

Result<RigYaml> ParseRigYaml(std::string_view text, std::string_view name) {
  return Guarded<RigYaml>(name, [&] { return ParseRigYamlImpl(text, name); });
}

std::string FormatRigYaml(const RigYaml& rig) {
  std::string o = "base_link: " + YamlString(rig.base_link) + "\nfingertip_links: [";
  for (std::size_t i = 0; i < rig.fingertip_links.size(); ++i) {
    o += (i ? ", " : "") + YamlString(rig.fingertip_links[i]);
  }
  o += "]\npalm_link: " + YamlString(rig.palm_link) + "\n";
  o += "# camera <- hand base, row-major 4x4 (metres)\ncamera_T_base: [";
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) {
      o += Shortest(rig.camera_T_base(r, c));
      if (c < 3) o += ", ";
    }
    o += r < 3 ? ",\n                " : "]\n";
  }
  return o;
}

// ---- session.yaml ----------------------------------------------------------------------------

namespace {

Result<SessionYaml> ParseSessionYamlImpl(std::string_view text, std::string_view file) {
  const Result<YAML::Node> loaded = LoadYamlMap(text, file);
  if (!loaded.ok()) return loaded.status();
  const YAML::Node root = *loaded;
  SessionYaml out;
  static constexpr const char* kKnown[] = {"object", "scenario"};
  WarnUnknownKeys(root, kKnown, file, out.warnings);
  if (const YAML::Node o = root["object"]) GW_RETURN_IF_ERROR(ToName(o, file, "object", out.object));
  if (const YAML::Node c = root["scenario"]) GW_RETURN_IF_ERROR(ToName(c, file, "scenario", out.scenario));
  return out;
}

}  // namespace

Result<SessionYaml> ParseSessionYaml(std::string_view text, std::string_view name) {
  return Guarded<SessionYaml>(name, [&] { return ParseSessionYamlImpl(text, name); });
}

std::string FormatSessionYaml(const SessionYaml& s) {
  std::string o;
  if (!s.object.empty()) o += "object: " + YamlString(s.object) + "\n";
  if (!s.scenario.empty()) o += "scenario: " + YamlString(s.scenario) + "\n";
  return o.empty() ? "{}\n" : o;
}

// ---- joints.csv ------------------------------------------------------------------------------

namespace {

Result<JointsCsv> ParseJointsCsvImpl(std::string_view text, std::string_view name) {
  JointsCsv out;
  Lines lines(text);
  std::vector<std::string_view> f;
  if (!CsvHeader(lines, f)) return FileLineError(name, 0, "empty: expected a header 'timestamp,<joint names>'");
  const std::size_t hl = lines.number();
  if (f[0] != "timestamp") {
    return FileLineError(name, hl, "header: first column must be 'timestamp', got %s", Show(f[0]).c_str());
  }
  std::unordered_set<std::string_view> seen;
  for (std::size_t c = 1; c < f.size(); ++c) {
    if (f[c].empty() || HasControl(f[c])) {
      return FileLineError(name, hl, "header column %zu: expected a joint name, got %s", c + 1, Show(f[c]).c_str());
    }
    if (!seen.insert(f[c]).second) {
      return FileLineError(name, hl, "header column %zu: joint %s listed twice", c + 1, Show(f[c]).c_str());
    }
    out.names.emplace_back(f[c]);
  }
  const std::size_t columns = f.size();
  std::string_view line;
  while (lines.Next(line)) {
    if (Trim(line).empty()) continue;
    const std::size_t ln = lines.number();
    SplitCsv(line, f);
    if (f.size() != columns) {
      return FileLineError(name, ln, "expected %zu columns (as the header), got %zu", columns, f.size());
    }
    JointRow row;
    if (!ParseNumber(f[0], row.timestamp)) {
      return FileLineError(name, ln, "timestamp: %s is not a finite number", Show(f[0]).c_str());
    }
    if (!out.rows.empty() && row.timestamp < out.rows.back().timestamp) {
      return FileLineError(name, ln, "timestamp %.6f is before the previous row's %.6f", row.timestamp,
                  out.rows.back().timestamp);
    }
    row.values.resize(columns - 1);
    for (std::size_t c = 1; c < columns; ++c) {
      if (!ParseNumber(f[c], row.values[c - 1])) {
        return FileLineError(name, ln, "column %zu (%s): %s is not a finite float", c + 1,
                    Show(out.names[c - 1], 20).c_str(), Show(f[c]).c_str());
      }
    }
    out.rows.push_back(std::move(row));
  }
  return out;
}

}  // namespace

Result<JointsCsv> ParseJointsCsv(std::string_view text, std::string_view name) {
  return Guarded<JointsCsv>(name, [&] { return ParseJointsCsvImpl(text, name); });
}

std::string FormatJointsHeader(std::span<const std::string> names) {
  std::string o = "timestamp";
  for (const std::string& n : names) o += "," + n;
  return o + "\n";
}

std::string FormatJointsRow(double timestamp, std::span<const float> values) {
  std::string o = FormatTimestamp(timestamp);
  for (const float v : values) o += "," + Shortest(v);
  return o + "\n";
}

// ---- truth.csv -------------------------------------------------------------------------------

namespace {

Result<TruthCsv> ParseTruthCsvImpl(std::string_view text, std::string_view name) {
  TruthCsv out;
  Lines lines(text);
  std::vector<std::string_view> f;
  if (!CsvHeader(lines, f)) {
    return FileLineError(name, 0, "empty: expected a header 'timestamp,deformed,contact,in_hand'");
  }
  const std::size_t hl = lines.number();
  static constexpr const char* kColumns[4] = {"timestamp", "deformed", "contact", "in_hand"};
  std::size_t at[4] = {0, 0, 0, 0};
  bool found[4] = {false, false, false, false};
  std::set<std::string_view> seen;
  for (std::size_t c = 0; c < f.size(); ++c) {
    if (!seen.insert(f[c]).second) {
      return FileLineError(name, hl, "header column %zu: %s listed twice", c + 1, Show(f[c]).c_str());
    }
    bool known = false;
    for (int k = 0; k < 4; ++k) {
      if (f[c] == kColumns[k]) {
        at[k] = c;
        found[k] = known = true;
      }
    }
    if (!known) out.ignored_columns.emplace_back(f[c]);
  }
  for (int k = 0; k < 4; ++k) {
    if (!found[k]) return FileLineError(name, hl, "header: column '%s' missing", kColumns[k]);
  }
  const std::size_t columns = f.size();
  std::string_view line;
  while (lines.Next(line)) {
    if (Trim(line).empty()) continue;
    const std::size_t ln = lines.number();
    SplitCsv(line, f);
    if (f.size() != columns) {
      return FileLineError(name, ln, "expected %zu columns (as the header), got %zu", columns, f.size());
    }
    TruthRow row;
    if (!ParseNumber(f[at[0]], row.timestamp)) {
      return FileLineError(name, ln, "timestamp: %s is not a finite number", Show(f[at[0]]).c_str());
    }
    if (!out.rows.empty() && row.timestamp < out.rows.back().timestamp) {
      return FileLineError(name, ln, "timestamp %.6f is before the previous row's %.6f", row.timestamp,
                  out.rows.back().timestamp);
    }
    bool* flags[3] = {&row.truth.deformed, &row.truth.contact, &row.truth.in_hand};
    for (int k = 1; k < 4; ++k) {
      const std::string_view v = f[at[k]];
      if (v != "0" && v != "1") {
        return FileLineError(name, ln, "%s: expected 0 or 1, got %s", kColumns[k], Show(v).c_str());
      }
      *flags[k - 1] = v == "1";
    }
    out.rows.push_back(row);
  }
  return out;
}

}  // namespace

Result<TruthCsv> ParseTruthCsv(std::string_view text, std::string_view name) {
  return Guarded<TruthCsv>(name, [&] { return ParseTruthCsvImpl(text, name); });
}

std::string FormatTruthHeader() { return "timestamp,deformed,contact,in_hand\n"; }

std::string FormatTruthRow(double timestamp, const FrameTruth& t) {
  return FormatTimestamp(timestamp) + (t.deformed ? ",1" : ",0") + (t.contact ? ",1" : ",0") +
         (t.in_hand ? ",1\n" : ",0\n");
}

// ---- can.log ---------------------------------------------------------------------------------

namespace {

Result<CanLog> ParseCandumpImpl(std::string_view text, std::string_view name) {
  CanLog out;
  Lines lines(text);
  std::string_view line;
  while (lines.Next(line)) {
    if (Trim(line).empty()) continue;
    can::CandumpLine parsed;
    GW_RETURN_IF_ERROR(can::ParseCandumpLine(line, parsed, lines.number(), name));
    const can::BusFrame& f = parsed.frame;
    if (f.rtr) {
      ++out.remote_frames;
      continue;
    }
    if (f.error) {
      ++out.error_frames;
      continue;
    }
    CanRecord r;
    r.timestamp = static_cast<double>(f.t_us) / 1e6;
    r.id = f.id;
    r.extended = f.extended;
    r.fd = f.fd;
    r.fd_flags = static_cast<std::uint8_t>((f.brs ? 1u : 0u) | (f.esi ? 2u : 0u));
    r.len = f.len;
    std::copy(f.data, f.data + f.len, r.data);
    r.interface = std::string(parsed.interface);
    out.records.push_back(std::move(r));
  }
  return out;
}

}  // namespace

Result<CanLog> ParseCandump(std::string_view text, std::string_view name) {
  return Guarded<CanLog>(name, [&] { return ParseCandumpImpl(text, name); });
}

std::string FormatCandumpLine(const CanRecord& r) {
  can::BusFrame f;
  // 1e12 s: the codec's 12 second digits; llround turns the double back into exact microseconds.
  const bool time_ok = std::isfinite(r.timestamp) && r.timestamp >= 0.0 && r.timestamp < 1e12;
  if (!time_ok) return "(invalid) CanRecord timestamp " + FormatTimestamp(r.timestamp) + " s outside 0 .. 1e12\n";
  f.t_us = std::llround(r.timestamp * 1e6);
  f.id = r.id;
  f.extended = r.extended;
  f.fd = r.fd;
  f.brs = r.fd && (r.fd_flags & 1u) != 0;
  f.esi = r.fd && (r.fd_flags & 2u) != 0;
  f.len = r.len;
  std::copy(r.data, r.data + std::min<std::size_t>(r.len, sizeof(r.data)), f.data);
  char buf[can::kCandumpLineMax];
  const Result<std::size_t> n = can::FormatCandumpLine(f, r.interface, buf);
  // Not representable: a line ParseCandump rejects (as documented, callers decode to validate).
  if (!n.ok()) return std::string("(invalid) ") + n.status().message() + "\n";
  return std::string(buf, *n);
}

}  // namespace gw::rec
