#include "config/yaml_config.h"

#include "common/bounded_file.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <map>
#include <sstream>

#include "service/config_fields.h"

namespace gw {
namespace {

using service::FieldKind;
struct Field {
  const char* path;
  FieldKind kind;
  void* ptr;
  const char* doc;
  const char* const* names;  // kEnum
  std::uint8_t name_count;
};

// The keys, their kinds and docs are the configuration's one field table
// (service/config_fields.h: the service channel's fields, in the same order), so the file,
// its defaults, its dump and the service channel cannot drift apart.
std::vector<Field> Fields(DeploymentConfig& d) {
  std::vector<Field> out;
  for (const service::ConfigFieldInfo& f : service::ConfigFields()) {
    out.push_back({f.path, f.kind, service::FieldAddress(f, d.pipeline, d.run), f.doc, f.names, f.name_count});
  }
  return out;
}

// The shortest text that reads back as the same float (0.02, not 0.0199999996).
std::string ShortestFloat(float v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof(buf), v);
  return std::string(buf, r.ptr);
}

std::string Where(const YAML::Node& n) {
  const YAML::Mark m = n.Mark();
  if (m.line < 0) return "config";
  return "config line " + std::to_string(m.line + 1);
}

Status Error(const YAML::Node& n, const std::string& path, const std::string& what) {
  return InvalidArgument("%s: %s: %s", Where(n).c_str(), path.c_str(), what.c_str());
}

template <typename T>
bool As(const YAML::Node& n, T* out) {
  try {
    *out = n.as<T>();
    return true;
  } catch (const YAML::Exception&) {
    return false;
  }
}

Status SetField(const Field& f, const YAML::Node& n) {
  if (!n.IsScalar()) return Error(n, f.path, "expected a scalar");
  switch (f.kind) {
    case FieldKind::kFloat: {
      double v;
      if (!As(n, &v) || !std::isfinite(v)) return Error(n, f.path, "expected a finite number");
      *static_cast<float*>(f.ptr) = static_cast<float>(v);
      return Status::Ok();
    }
    case FieldKind::kBool: {
      bool v;
      if (!As(n, &v)) return Error(n, f.path, "expected true or false");
      *static_cast<bool*>(f.ptr) = v;
      return Status::Ok();
    }
    case FieldKind::kEnum: {
      std::string v, all;
      if (As(n, &v)) {
        for (std::uint8_t i = 0; i < f.name_count; ++i) {
          if (v == f.names[i]) {
            std::memcpy(f.ptr, &i, 1);
            return Status::Ok();
          }
        }
      }
      for (std::uint8_t i = 0; i < f.name_count; ++i) all += (i ? ", " : "") + std::string(f.names[i]);
      return Error(n, f.path, "expected one of " + all);
    }
    default: break;
  }
  long long v;
  if (!As(n, &v)) return Error(n, f.path, "expected an integer");
  auto range = [&](long long lo, long long hi) {
    return v < lo || v > hi ? Error(n, f.path, "integer out of range [" + std::to_string(lo) + ", " + std::to_string(hi) + "]")
                            : Status::Ok();
  };
  switch (f.kind) {
    case FieldKind::kInt: GW_RETURN_IF_ERROR(range(-2147483647LL, 2147483647LL)); *static_cast<int*>(f.ptr) = static_cast<int>(v); break;
    case FieldKind::kU16: GW_RETURN_IF_ERROR(range(0, 65535)); *static_cast<std::uint16_t*>(f.ptr) = static_cast<std::uint16_t>(v); break;
    case FieldKind::kU32: GW_RETURN_IF_ERROR(range(0, 4294967295LL)); *static_cast<std::uint32_t*>(f.ptr) = static_cast<std::uint32_t>(v); break;
    case FieldKind::kSize: GW_RETURN_IF_ERROR(range(0, 1LL << 40)); *static_cast<std::size_t*>(f.ptr) = static_cast<std::size_t>(v); break;
    default: break;
  }
  return Status::Ok();
}

std::string Resolve(std::string_view base_dir, const std::string& p) {
  if (p.empty() || p[0] == '/' || base_dir.empty()) return p;
  return std::string(base_dir) + "/" + p;
}

// Link names and the URDF path are written back verbatim by DumpConfig, so only characters that
// a plain YAML scalar keeps as they are are accepted (found by fuzz_config: a tag `!x` in the
// fingertip list parsed as an empty name that did not survive the dump).
bool IsPlainName(const std::string& s) {
  if (s.empty()) return false;
  for (const char c : s) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '.' || c == '/' || c == '+' || c == '-';
    if (!ok) return false;
  }
  return s[0] != '-';
}

// A key given twice in one map (yaml-cpp keeps both; the last would silently win): an error at
// the second, naming the line of the first. `seen` maps the map's keys so far to their lines.
Status CheckOnce(std::map<std::string, int>& seen, const YAML::Node& key, const std::string& path) {
  const int line = key.Mark().line + 1;
  const auto [it, fresh] = seen.emplace(path, line);
  if (fresh) return Status::Ok();
  return Error(key, path, "given twice (first at line " + std::to_string(it->second) + ")");
}

Status ParseHand(const YAML::Node& hand, std::string_view base_dir, DeploymentConfig& out) {
  if (!hand.IsMap()) return Error(hand, "hand", "expected a map");
  std::map<std::string, int> seen;
  for (const auto& kv : hand) {
    const std::string key = kv.first.as<std::string>();
    GW_RETURN_IF_ERROR(CheckOnce(seen, kv.first, "hand." + key));
    const YAML::Node& v = kv.second;
    if (key == "urdf") {
      if (!v.IsScalar() || !IsPlainName(v.as<std::string>()))
        return Error(v, "hand.urdf", "expected a path (letters, digits, _ . / + -)");
      out.urdf_path = Resolve(base_dir, v.as<std::string>());
    } else if (key == "palm") {
      if (!v.IsScalar() || !IsPlainName(v.as<std::string>()))
        return Error(v, "hand.palm", "expected a link name (letters, digits, _ . / + -)");
      out.palm_link = v.as<std::string>();
    } else if (key == "fingertips") {
      if (!v.IsSequence() || v.size() == 0) return Error(v, "hand.fingertips", "expected a list of link names");
      out.fingertip_links.clear();
      for (const auto& e : v) {
        if (!e.IsScalar() || !IsPlainName(e.as<std::string>()))
          return Error(e, "hand.fingertips", "expected a link name (letters, digits, _ . / + -)");
        out.fingertip_links.push_back(e.as<std::string>());
      }
    } else if (key == "camera_T_base") {
      if (!v.IsSequence() || v.size() != 16) return Error(v, "hand.camera_T_base", "expected 16 numbers (row-major 4x4)");
      Eigen::Matrix4f m;
      for (int i = 0; i < 16; ++i) {
        double d;
        if (!As(v[i], &d) || !std::isfinite(d)) return Error(v[i], "hand.camera_T_base", "expected a finite number");
        m(i / 4, i % 4) = static_cast<float>(d);
      }
      const Eigen::Matrix3f r = m.topLeftCorner<3, 3>();
      if ((r * r.transpose() - Eigen::Matrix3f::Identity()).cwiseAbs().maxCoeff() > 1e-4f ||
          r.determinant() < 0.0f || m.row(3) != Eigen::RowVector4f(0, 0, 0, 1)) {
        return Error(v, "hand.camera_T_base", "not a rigid transform (rotation must be orthonormal, last row 0 0 0 1)");
      }
      out.pipeline.camera_T_base.matrix() = m;
    } else {
      return Error(kv.first, "hand." + key, "unknown key");
    }
  }
  return Status::Ok();
}

}  // namespace

DeploymentConfig DefaultDeploymentConfig(std::string_view share_dir) {
  DeploymentConfig c;
  c.urdf_path = Resolve(share_dir, "hands/allegro_hand_v4_right.urdf");
  c.fingertip_links = {"link_15.0_tip", "link_3.0_tip", "link_7.0_tip", "link_11.0_tip"};
  c.palm_link = "palm";
  return c;
}

Result<DeploymentConfig> ParseConfig(std::string_view yaml, std::string_view base_dir,
                                     const DeploymentConfig& base) {
  DeploymentConfig out = base;
  YAML::Node root;
  try {
    root = YAML::Load(std::string(yaml));
  } catch (const YAML::Exception& e) {
    return InvalidArgument("config line %d: %s", e.mark.line + 1, e.msg.c_str());
  }
  if (root.IsNull()) return out;
  if (!root.IsMap()) return InvalidArgument("config: top level must be a map");
  std::vector<Field> fields = Fields(out);
  std::map<std::string, const Field*> by_path;
  std::map<std::string, bool> sections;
  for (const Field& f : fields) {
    by_path[f.path] = &f;
    std::string p = f.path;
    sections[p.substr(0, p.find('.'))] = true;
  }
  std::map<std::string, int> seen_sections, seen_keys;  // path -> line given at
  try {
    for (const auto& kv : root) {
      const std::string sec = kv.first.as<std::string>();
      GW_RETURN_IF_ERROR(CheckOnce(seen_sections, kv.first, sec));
      if (sec == "hand") {
        GW_RETURN_IF_ERROR(ParseHand(kv.second, base_dir, out));
        continue;
      }
      if (!sections.count(sec)) return Error(kv.first, sec, "unknown section");
      if (!kv.second.IsMap()) return Error(kv.second, sec, "expected a map");
      for (const auto& f : kv.second) {
        const std::string path = sec + "." + f.first.as<std::string>();
        GW_RETURN_IF_ERROR(CheckOnce(seen_keys, f.first, path));
        auto it = by_path.find(path);
        if (it == by_path.end()) return Error(f.first, path, "unknown key");
        GW_RETURN_IF_ERROR(SetField(*it->second, f.second));
      }
    }
  } catch (const YAML::Exception& e) {
    return InvalidArgument("config line %d: %s", e.mark.line + 1, e.msg.c_str());
  }
  Status s = ValidatePipelineConfig(out.pipeline);
  if (s.ok()) s = ValidateRunSettings(out.run);
  if (!s.ok()) {
    // The line of the key the message names (the longest such key given in the text); a value
    // out of range because of another key's (or the base's) has no line of its own.
    const std::pair<const std::string, int>* named = nullptr;
    const std::string m = s.message();
    for (const auto& kv : seen_keys) {
      if (m.find(kv.first) != std::string::npos && (named == nullptr || kv.first.size() > named->first.size())) named = &kv;
    }
    if (named != nullptr) return InvalidArgument("config line %d: %s", named->second, m.c_str());
    return InvalidArgument("config: %s", m.c_str());
  }
  if (out.fingertip_links.empty()) return InvalidArgument("config: hand.fingertips is empty");
  if (out.fingertip_links.size() > kMaxTips) return InvalidArgument("config: hand.fingertips has more than %zu links", kMaxTips);
  return out;
}

Result<DeploymentConfig> LoadConfigFile(const std::string& path, const DeploymentConfig& base) {
  Result<std::string> text = files::ReadBoundedFile(path, "config file", kMaxConfigFileBytes);
  if (!text.ok()) return text.status();
  const std::string dir = path.find('/') == std::string::npos ? "." : path.substr(0, path.rfind('/'));
  Result<DeploymentConfig> cfg = ParseConfig(*text, dir, base);
  if (!cfg.ok()) {
    // "config line 12: …" -> "FILE line 12: …": the message names the file.
    std::string m = cfg.status().message();
    if (m.rfind("config", 0) == 0) m = path + m.substr(6);
    return Status(cfg.status().code(), "%s", m.c_str());
  }
  return cfg;
}

std::string DumpConfig(const DeploymentConfig& cfg) {
  DeploymentConfig copy = cfg;
  std::ostringstream o;
  o << "# graspwatch configuration. Every key is optional; shown values are in force.\n";
  o << "hand:\n  urdf: " << copy.urdf_path << "\n  fingertips: [";
  for (std::size_t i = 0; i < copy.fingertip_links.size(); ++i) o << (i ? ", " : "") << copy.fingertip_links[i];
  o << "]\n  palm: " << copy.palm_link << "\n  camera_T_base: [";
  const Eigen::Matrix4f m = copy.pipeline.camera_T_base.matrix();
  for (int i = 0; i < 16; ++i) o << (i ? ", " : "") << ShortestFloat(m(i / 4, i % 4));
  o << "]  # row-major 4x4, camera <- hand base (Eq. 3)\n";
  o.precision(9);
  // One block per section, in the order sections first appear in the table (a section's later
  // fields, e.g. segmenter.kind after the run settings, join its block).
  const std::vector<Field> fields = Fields(copy);
  std::vector<std::string> order;
  for (const Field& f : fields) {
    const std::string p = f.path;
    const std::string sec = p.substr(0, p.find('.'));
    if (std::find(order.begin(), order.end(), sec) == order.end()) order.push_back(sec);
  }
  for (const std::string& section : order) {
    o << section << ":\n";
    for (const Field& f : fields) {
      std::string p = f.path;
      if (p.substr(0, p.find('.')) != section) continue;
      o << "  " << p.substr(p.find('.') + 1) << ": ";
      switch (f.kind) {
        case FieldKind::kFloat: o << ShortestFloat(*static_cast<float*>(f.ptr)); break;
        case FieldKind::kBool: o << (*static_cast<bool*>(f.ptr) ? "true" : "false"); break;
        case FieldKind::kInt: o << *static_cast<int*>(f.ptr); break;
        case FieldKind::kU16: o << *static_cast<std::uint16_t*>(f.ptr); break;
        case FieldKind::kU32: o << *static_cast<std::uint32_t*>(f.ptr); break;
        case FieldKind::kSize: o << *static_cast<std::size_t*>(f.ptr); break;
        case FieldKind::kEnum: {
          std::uint8_t v;
          std::memcpy(&v, f.ptr, 1);
          o << (v < f.name_count ? f.names[v] : "?");
          break;
        }
      }
      o << "  # " << f.doc << "\n";
    }
  }
  return o.str();
}

}  // namespace gw
