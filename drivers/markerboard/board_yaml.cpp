#include "markerboard/board_yaml.h"

#include <yaml-cpp/yaml.h>

#include <Eigen/SVD>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <new>
#include <span>
#include <vector>

#include "common/bounded_file.h"
#include "common/file_messages.h"

namespace gw::board {

namespace {

constexpr double kPi = 3.14159265358979323846;

// The messages: common/file_messages.h (printf-checked).
using files::FileLineError;

std::size_t LineOf(const YAML::Node& n) {
  const YAML::Mark m = n.Mark();
  return m.line >= 0 ? static_cast<std::size_t>(m.line) + 1 : 0;
}

// A scalar's text for a message: clipped, control characters as '?'.
std::string Show(const YAML::Node& n) {
  if (!n.IsScalar()) return "a non-scalar";
  return files::QuoteField(n.Scalar(), 20);
}

// Every key of a mapping once and known (yaml-cpp keeps a repeated key and finds the first:
// the second would be silently ignored).
Status CheckKeys(const YAML::Node& map, std::span<const char* const> known, std::string_view file,
                 const char* where) {
  std::vector<std::pair<std::string, std::size_t>> seen;
  for (const auto& kv : map) {
    if (!kv.first.IsScalar()) return FileLineError(file, LineOf(kv.first), "%s: a key must be a name", where);
    const std::string& key = kv.first.Scalar();
    for (const auto& [k, line] : seen) {
      if (k == key) {
        return FileLineError(file, LineOf(kv.first), "%s: %s given twice (first at line %zu)", where,
                    Show(kv.first).c_str(), line);
      }
    }
    if (std::none_of(known.begin(), known.end(), [&](const char* k) { return key == k; })) {
      return FileLineError(file, LineOf(kv.first), "%s: unknown key %s", where, Show(kv.first).c_str());
    }
    seen.emplace_back(key, LineOf(kv.first));
  }
  return Status::Ok();
}

template <typename T>
Status ToNumber(const YAML::Node& n, std::string_view file, const char* key, T& out) {
  bool ok = n.IsScalar();
  if (ok) {
    std::string_view s = n.Scalar();
    if (s.size() > 1 && s[0] == '+' && s[1] != '-') s.remove_prefix(1);
    T v{};
    const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
    ok = !s.empty() && r.ec == std::errc() && r.ptr == s.data() + s.size();
    if constexpr (std::is_floating_point_v<T>) ok = ok && std::isfinite(v);
    if (ok) out = v;
  }
  if (!ok) {
    return FileLineError(file, LineOf(n), "%s: %s is not a finite %s", key, Show(n).c_str(),
                std::is_integral_v<T> ? "integer" : "number");
  }
  return Status::Ok();
}

Status ToNumbers(const YAML::Node& n, std::string_view file, const char* key, std::size_t count,
                 double* out) {
  if (!n.IsSequence() || n.size() != count) {
    return FileLineError(file, LineOf(n), "%s: expected a list of %zu numbers", key, count);
  }
  for (std::size_t i = 0; i < count; ++i) GW_RETURN_IF_ERROR(ToNumber(n[i], file, key, out[i]));
  return Status::Ok();
}

// {position: [x, y, z], rotation: [9] | rpy_deg: [3]} -> an isometry. `where` names the pose.
Status ToPose(const YAML::Node& map, std::string_view file, const char* where, bool allow_id,
              Eigen::Isometry3d& out) {
  static constexpr const char* kPoseKeys[] = {"position", "rotation", "rpy_deg"};
  static constexpr const char* kTagKeys[] = {"id", "position", "rotation", "rpy_deg"};
  if (allow_id) {
    GW_RETURN_IF_ERROR(CheckKeys(map, kTagKeys, file, where));
  } else {
    GW_RETURN_IF_ERROR(CheckKeys(map, kPoseKeys, file, where));
  }
  out.setIdentity();
  const YAML::Node pos = map["position"];
  if (!pos) return FileLineError(file, LineOf(map), "%s: position missing ([x, y, z], metres)", where);
  double p[3];
  GW_RETURN_IF_ERROR(ToNumbers(pos, file, "position", 3, p));
  for (const double v : p) {
    if (std::abs(v) > 10.0) return FileLineError(file, LineOf(pos), "%s: position %g m outside -10..10", where, v);
  }
  out.translation() << p[0], p[1], p[2];
  const YAML::Node rot = map["rotation"], rpy = map["rpy_deg"];
  if (rot && rpy) return FileLineError(file, LineOf(rpy), "%s: give rotation or rpy_deg, not both", where);
  if (rpy) {
    double a[3];
    GW_RETURN_IF_ERROR(ToNumbers(rpy, file, "rpy_deg", 3, a));
    for (const double v : a) {
      if (std::abs(v) > 360.0) return FileLineError(file, LineOf(rpy), "rpy_deg: %g outside -360..360", v);
    }
    const double k = kPi / 180.0;
    out.linear() = (Eigen::AngleAxisd(a[2] * k, Eigen::Vector3d::UnitZ()) *
                    Eigen::AngleAxisd(a[1] * k, Eigen::Vector3d::UnitY()) *
                    Eigen::AngleAxisd(a[0] * k, Eigen::Vector3d::UnitX()))
                       .toRotationMatrix();
  } else if (rot) {
    double m[9];
    GW_RETURN_IF_ERROR(ToNumbers(rot, file, "rotation", 9, m));
    Eigen::Matrix3d r;
    r << m[0], m[1], m[2], m[3], m[4], m[5], m[6], m[7], m[8];
    const double err = (r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
    if (!(err <= 1e-3)) {
      return FileLineError(file, LineOf(rot), "rotation: not a rotation matrix (max |R^T R - I| = %.3g > 1e-3)", err);
    }
    if (!(r.determinant() > 0.0)) {
      return FileLineError(file, LineOf(rot), "rotation: det %.3g: a reflection, not a rotation", r.determinant());
    }
    if (err > 1e-9) {  // printed with few digits: the nearest rotation (exact ones are kept as given)
      const Eigen::JacobiSVD<Eigen::Matrix3d> svd(r, Eigen::ComputeFullU | Eigen::ComputeFullV);
      r = svd.matrixU() * svd.matrixV().transpose();
    }
    out.linear() = r;
  }
  return Status::Ok();
}

Result<calib::MarkerBoard> ParseImpl(std::string_view text, std::string_view file) {
  const YAML::Node root = YAML::Load(std::string(text));
  if (!root.IsMap()) return FileLineError(file, 0, "expected a mapping of 'key: value' lines");
  static constexpr const char* kKnown[] = {"family", "tag_size", "tags", "MA_T_FA"};
  GW_RETURN_IF_ERROR(CheckKeys(root, kKnown, file, "board"));
  calib::MarkerBoard b;

  const YAML::Node fam = root["family"];
  if (!fam) return FileLineError(file, 0, "family missing (tag36h11 or tagStandard41h12)");
  if (fam.IsScalar() && fam.Scalar() == "tag36h11") {
    b.family = calib::TagFamily::kTag36h11;
  } else if (fam.IsScalar() && fam.Scalar() == "tagStandard41h12") {
    b.family = calib::TagFamily::kTagStandard41h12;
  } else {
    return FileLineError(file, LineOf(fam), "family: unknown %s (tag36h11 or tagStandard41h12)", Show(fam).c_str());
  }

  const YAML::Node size = root["tag_size"];
  if (!size) return FileLineError(file, 0, "tag_size missing (metres, outer edge of the black border)");
  GW_RETURN_IF_ERROR(ToNumber(size, file, "tag_size", b.tag_size));
  if (!(b.tag_size > 0.0) || b.tag_size > 10.0) {
    return FileLineError(file, LineOf(size), "tag_size: %g m must be > 0 and <= 10", b.tag_size);
  }

  const YAML::Node tags = root["tags"];
  if (!tags) return FileLineError(file, 0, "tags missing (a list of {id, position, rotation})");
  if (!tags.IsSequence() || tags.size() < 1 || tags.size() > calib::kMaxBoardTags) {
    return FileLineError(file, LineOf(tags), "tags: expected a list of 1..%zu tags", calib::kMaxBoardTags);
  }
  std::size_t id_line[calib::kMaxBoardTags] = {};
  for (std::size_t i = 0; i < tags.size(); ++i) {
    const YAML::Node t = tags[i];
    if (!t.IsMap()) return FileLineError(file, LineOf(t), "tags[%zu]: expected {id, position, rotation}", i);
    char where[24];
    std::snprintf(where, sizeof(where), "tags[%zu]", i);
    calib::BoardTag& tag = b.tags[i];
    GW_RETURN_IF_ERROR(ToPose(t, file, where, true, tag.board_T_tag));
    const YAML::Node id = t["id"];
    if (!id) return FileLineError(file, LineOf(t), "%s: id missing", where);
    GW_RETURN_IF_ERROR(ToNumber(id, file, "id", tag.id));
    const int max_id = calib::TagFamilyMaxId(b.family);
    if (tag.id < 0 || tag.id > max_id) {
      return FileLineError(file, LineOf(id), "id: %d outside %s's 0..%d", tag.id, calib::TagFamilyName(b.family), max_id);
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (b.tags[j].id == tag.id) {
        return FileLineError(file, LineOf(id), "id: tag %d listed twice (first at line %zu)", tag.id, id_line[j]);
      }
    }
    id_line[i] = LineOf(id);
    b.tag_count = i + 1;
  }

  const YAML::Node base = root["MA_T_FA"];
  if (!base) return FileLineError(file, 0, "MA_T_FA missing (the hand base's pose on the board: {position, rotation})");
  if (!base.IsMap()) return FileLineError(file, LineOf(base), "MA_T_FA: expected {position, rotation}");
  GW_RETURN_IF_ERROR(ToPose(base, file, "MA_T_FA", false, b.board_T_base));

  const Status valid = calib::ValidateBoard(b);
  if (!valid.ok()) return FileLineError(file, 0, "%s", valid.message());
  return b;
}

std::string Shortest(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof(buf), v);
  return std::string(buf, r.ptr);
}

std::string FormatPose(const Eigen::Isometry3d& t, const char* indent) {
  const Eigen::Vector3d p = t.translation();
  std::string o = std::string(indent) + "position: [" + Shortest(p.x()) + ", " + Shortest(p.y()) + ", " +
                  Shortest(p.z()) + "]\n" + indent + "rotation: [";
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) o += Shortest(t.linear()(r, c)) + (r == 2 && c == 2 ? "]\n" : ", ");
  }
  return o;
}

}  // namespace

Result<calib::MarkerBoard> ParseBoardYaml(std::string_view text, std::string_view name) {
  try {
    return ParseImpl(text, name);
  } catch (const YAML::Exception& e) {
    return FileLineError(name, e.mark.line >= 0 ? static_cast<std::size_t>(e.mark.line) + 1 : 0, "YAML: %s",
                e.msg.c_str());
  } catch (const std::bad_alloc&) {
    return ResourceExhausted("%s: out of memory", std::string(name).c_str());
  } catch (const std::exception& e) {
    return FileLineError(name, 0, "%s", e.what());
  }
}

Result<calib::MarkerBoard> LoadBoardYaml(const std::string& path) {
  const Result<std::string> text = files::ReadBoundedFile(path, "board file", kMaxBoardYamlBytes);
  if (!text.ok()) return text.status();
  return ParseBoardYaml(*text, path);
}

std::string FormatBoardYaml(const calib::MarkerBoard& b) {
  std::string o = "# marker board (paper Eq. 3): tags in the board frame MA, metres\nfamily: ";
  o += calib::TagFamilyName(b.family);
  o += "\ntag_size: " + Shortest(b.tag_size) + "\ntags:\n";
  for (std::size_t i = 0; i < b.tag_count && i < calib::kMaxBoardTags; ++i) {
    o += "  - id: " + std::to_string(b.tags[i].id) + "\n" + FormatPose(b.tags[i].board_T_tag, "    ");
  }
  o += "MA_T_FA:\n" + FormatPose(b.board_T_base, "  ");
  return o;
}

}  // namespace gw::board
