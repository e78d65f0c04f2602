#include "config/yaml_config.h"

#include <yaml-cpp/yaml.h>

#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

namespace gw {
namespace {

enum class Kind { kFloat, kInt, kSize, kBool, kU16, kU32 };
struct Field {
  const char* path;
  Kind kind;
  void* ptr;
  const char* doc;
};

// One table drives parsing, defaults and dumping, so the three cannot drift apart. The
// pipeline's keys, then the run settings' (protocol/run_settings.h).
std::vector<Field> Fields(DeploymentConfig& d) {
  PipelineConfig& c = d.pipeline;
  return {
      {"camera.width", Kind::kU16, &c.intrinsics.width, "image width, px"},
      {"camera.height", Kind::kU16, &c.intrinsics.height, "image height, px"},
      {"camera.fx", Kind::kFloat, &c.intrinsics.fx, "focal length x, px"},
      {"camera.fy", Kind::kFloat, &c.intrinsics.fy, "focal length y, px"},
      {"camera.cx", Kind::kFloat, &c.intrinsics.cx, "principal point x, px"},
      {"camera.cy", Kind::kFloat, &c.intrinsics.cy, "principal point y, px"},
      {"camera.depth_scale", Kind::kFloat, &c.depth_scale, "raw depth units per metre"},
      {"workspace.radius_factor", Kind::kFloat, &c.workspace.radius_factor, "crop radius / min fingertip-palm distance"},
      {"workspace.leaf_fraction", Kind::kFloat, &c.workspace.leaf_fraction, "voxel leaf / min fingertip-palm distance"},
      {"workspace.min_leaf", Kind::kFloat, &c.workspace.min_leaf, "m, floor on the voxel leaf"},
      {"crop.border_px", Kind::kInt, &c.crop.border_px, "px dropped at the image border"},
      {"crop.veil_abs", Kind::kFloat, &c.crop.veil_abs, "m, neighbour depth jump marking a veil"},
      {"crop.veil_rel", Kind::kFloat, &c.crop.veil_rel, "x z, relative veil threshold"},
      {"crop.min_z", Kind::kFloat, &c.crop.min_z, "m, nearest valid reading"},
      {"crop.max_z", Kind::kFloat, &c.crop.max_z, "m, farthest valid reading"},
      {"hand_filter.margin", Kind::kFloat, &c.hand_filter.margin, "m beyond the hand's collision surface: the hand's points"},
      {"hand_filter.bone_radius", Kind::kFloat, &c.hand_filter.bone_radius, "m, bone capsules for a URDF without collision geometry"},
      {"table.iterations", Kind::kInt, &c.table.ransac.iterations, "RANSAC iterations"},
      {"table.threshold", Kind::kFloat, &c.table.ransac.threshold, "m, RANSAC inlier distance"},
      {"table.seed", Kind::kU32, &c.table.ransac.seed, "RANSAC seed (deterministic)"},
      {"table.min_inliers", Kind::kSize, &c.table.ransac.min_inliers, "fewest inliers for a plane"},
      {"table.confidence", Kind::kFloat, &c.table.ransac.confidence, "adaptive RANSAC stop probability (0 = all iterations)"},
      {"table.max_score_points", Kind::kSize, &c.table.ransac.max_score_points, "RANSAC scores hypotheses on this many points (0 = all)"},
      {"table.min_fraction", Kind::kFloat, &c.table.min_fraction, "fraction of the crop a table must hold"},
      {"table.reuse_frames", Kind::kInt, &c.table.reuse_frames, "frames the fitted table is reused (cut in the crop); 0 = fit each frame"},
      {"table.keep_above", Kind::kFloat, &c.table.keep_above, "m, extra band above the table removed"},
      {"segmenter.tolerance", Kind::kFloat, &c.segmenter.tolerance, "m, linking distance (floor)"},
      {"segmenter.leaf_factor", Kind::kFloat, &c.segment_leaf_factor, "linking distance >= this x voxel leaf"},
      {"segmenter.min_points", Kind::kSize, &c.segmenter.min_points, "fewest points of an object"},
      {"segmenter.min_cluster", Kind::kSize, &c.segmenter.min_cluster, "smallest cluster merged into the object"},
      {"segmenter.touch_distance", Kind::kFloat, &c.segmenter.touch_distance, "m, a cluster this close to a hand link touches it"},
      {"segmenter.max_seed_distance", Kind::kFloat, &c.segmenter.max_seed_distance, "m, seed point to hand centroid"},
      {"curvature.radius", Kind::kFloat, &c.curvature.radius, "m, PCA neighbourhood radius r"},
      {"curvature.query_leaf_factor", Kind::kFloat, &c.curvature.query_leaf_factor, "curvature at a voxel grid of this x leaf over P^O (1 = every point)"},
      {"curvature.min_neighbors", Kind::kInt, &c.curvature.min_neighbors, "fewest neighbours for a curvature"},
      {"signature.bins", Kind::kInt, &c.signature.bins, "histogram bins"},
      {"signature.c_min", Kind::kFloat, &c.signature.c_min, "curvature of the first bin's lower edge"},
      {"signature.c_max", Kind::kFloat, &c.signature.c_max, "curvature of the last bin's upper edge"},
      {"signature.polynomial", Kind::kBool, &c.signature.polynomial, "fit a polynomial (paper) instead of raw bins"},
      {"signature.poly_degree", Kind::kInt, &c.signature.poly_degree, "polynomial degree"},
      {"signature.cumulative", Kind::kBool, &c.signature.cumulative, "use the cumulative histogram"},
      {"delta.delta", Kind::kFloat, &c.delta.delta, "delta-modulation step"},
      {"delta.alpha", Kind::kInt, &c.delta.alpha, "delta-modulation sampling interval"},
      {"delta.grid_offset", Kind::kFloat, &c.delta.grid_offset, "staircase grid phase in [0,1)"},
      {"detector.reference_frames", Kind::kInt, &c.detector.reference_frames, "frames averaged into the reference at t0"},
      {"detector.sigma_k", Kind::kFloat, &c.detector.sigma_k, "noise threshold = mean + k sigma"},
      {"detector.min_threshold", Kind::kFloat, &c.detector.min_threshold, "floor of the bit-difference threshold"},
      {"detector.smoothing", Kind::kInt, &c.detector.smoothing, "odd temporal median window, frames"},
      {"detector.phases", Kind::kInt, &c.detector.phases, "delta-modulation level grids pooled"},
      {"detector.reference_until_contact", Kind::kBool, &c.reference_until_contact, "reference follows the signature until fingertip contact (t0)"},
      {"detector.shape", Kind::kBool, &c.detector.shape, "whole-object shape channel (thickness of P^O along its normal axis) next to the histogram"},
      {"detector.shape_sigma_k", Kind::kFloat, &c.detector.shape_sigma_k, "shape pulse when the thickness is this many calibrated sigma from t0"},
      {"fsm.hold_frames", Kind::kInt, &c.fsm.hold_frames, "consecutive pulses from on-hold to deformed"},
      {"fsm.requires_contact", Kind::kBool, &c.deformation_requires_contact, "deformation pulses count only after fingertip contact"},
      {"fsm.ends_at_contact_loss", Kind::kBool, &c.deformation_ends_at_contact_loss, "no deformation pulses after the grasp lost contact"},
      {"fsm.release_frames", Kind::kInt, &c.fsm.release_frames, "frames without pulse to release (0 = latch)"},
      {"contact.touch_gap", Kind::kFloat, &c.contact.touch_gap, "m, fingertip sphere to object hull gap that counts as touching"},
      {"contact.fallback_radius", Kind::kFloat, &c.contact.fallback_radius, "m, fingertip radius if the URDF has no tip sphere"},
      {"contact.touch_frames", Kind::kInt, &c.contact.touch_frames, "consecutive touching frames that latch contact"},
      {"contact.indent_depth", Kind::kFloat, &c.contact.indent_depth, "m, a fingertip this far past the object's surface remembered before contact is a deformation pulse (0 = off)"},
      {"plate.bend", Kind::kFloat, &c.plate.threshold, "m, a plate-like object bent this far at its ends since contact is a deformation pulse; replaces the shape channel for plates (0 = off)"},
      {"evaluation.contact_on", Kind::kFloat, &c.evaluation.contact_on, "I/O above this: in contact"},
      {"evaluation.contact_off", Kind::kFloat, &c.evaluation.contact_off, "I/O below this after contact: lost"},
      {"evaluation.lost_frames", Kind::kInt, &c.evaluation.lost_frames, "frames below contact_off to report loss"},
      {"evaluation.fall_distance", Kind::kFloat, &c.evaluation.fall_distance, "m, object-hand distance for a fall"},
      {"evaluation.fall_missing_frames", Kind::kInt, &c.evaluation.fall_missing_frames, "frames without object after loss -> fell"},
      {"evaluation.tracking_lost_frames", Kind::kInt, &c.evaluation.tracking_lost_frames, "frames without object"},
      {"capacity.max_crop_points", Kind::kSize, &c.capacity.max_crop_points, "points in the workspace sphere"},
      {"capacity.max_voxels", Kind::kSize, &c.capacity.max_voxels, "voxels of the scene"},
      {"capacity.max_object_points", Kind::kSize, &c.capacity.max_object_points, "points of the object"},
      {"sensor.stall_ms", Kind::kInt, &d.run.sensor.stall_ms, "ms without a depth frame: heartbeat sensor-stalled bit; an OpenNI2 sensor's streams stopped, USB device reset, streams reopened (20..10000)"},
  };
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
    case Kind::kFloat: {
      double v;
      if (!As(n, &v) || !std::isfinite(v)) return Error(n, f.path, "expected a finite number");
      *static_cast<float*>(f.ptr) = static_cast<float>(v);
      return Status::Ok();
    }
    case Kind::kBool: {
      bool v;
      if (!As(n, &v)) return Error(n, f.path, "expected true or false");
      *static_cast<bool*>(f.ptr) = v;
      return Status::Ok();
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
    case Kind::kInt: GW_RETURN_IF_ERROR(range(-2147483647LL, 2147483647LL)); *static_cast<int*>(f.ptr) = static_cast<int>(v); break;
    case Kind::kU16: GW_RETURN_IF_ERROR(range(0, 65535)); *static_cast<std::uint16_t*>(f.ptr) = static_cast<std::uint16_t>(v); break;
    case Kind::kU32: GW_RETURN_IF_ERROR(range(0, 4294967295LL)); *static_cast<std::uint32_t*>(f.ptr) = static_cast<std::uint32_t>(v); break;
    case Kind::kSize: GW_RETURN_IF_ERROR(range(0, 1LL << 40)); *static_cast<std::size_t*>(f.ptr) = static_cast<std::size_t>(v); break;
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

Status ParseHand(const YAML::Node& hand, std::string_view base_dir, DeploymentConfig& out) {
  if (!hand.IsMap()) return Error(hand, "hand", "expected a map");
  for (const auto& kv : hand) {
    const std::string key = kv.first.as<std::string>();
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
  try {
    for (const auto& kv : root) {
      const std::string sec = kv.first.as<std::string>();
      if (sec == "hand") {
        GW_RETURN_IF_ERROR(ParseHand(kv.second, base_dir, out));
        continue;
      }
      if (!sections.count(sec)) return Error(kv.first, sec, "unknown section");
      if (!kv.second.IsMap()) return Error(kv.second, sec, "expected a map");
      for (const auto& f : kv.second) {
        const std::string path = sec + "." + f.first.as<std::string>();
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
  if (!s.ok()) return InvalidArgument("config: %s", s.message());
  if (out.fingertip_links.empty()) return InvalidArgument("config: hand.fingertips is empty");
  if (out.fingertip_links.size() > kMaxTips) return InvalidArgument("config: hand.fingertips has more than %zu links", kMaxTips);
  return out;
}

Result<DeploymentConfig> LoadConfigFile(const std::string& path, const DeploymentConfig& base) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return Unavailable("config: cannot read %s", path.c_str());
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string dir = path.find('/') == std::string::npos ? "." : path.substr(0, path.rfind('/'));
  return ParseConfig(ss.str(), dir, base);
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
  std::string section;
  o.precision(9);
  for (const Field& f : Fields(copy)) {
    std::string p = f.path;
    const std::string sec = p.substr(0, p.find('.'));
    if (sec != section) {
      o << sec << ":\n";
      section = sec;
    }
    o << "  " << p.substr(p.find('.') + 1) << ": ";
    switch (f.kind) {
      case Kind::kFloat: o << ShortestFloat(*static_cast<float*>(f.ptr)); break;
      case Kind::kBool: o << (*static_cast<bool*>(f.ptr) ? "true" : "false"); break;
      case Kind::kInt: o << *static_cast<int*>(f.ptr); break;
      case Kind::kU16: o << *static_cast<std::uint16_t*>(f.ptr); break;
      case Kind::kU32: o << *static_cast<std::uint32_t*>(f.ptr); break;
      case Kind::kSize: o << *static_cast<std::size_t*>(f.ptr); break;
    }
    o << "  # " << f.doc << "\n";
  }
  return o.str();
}

}  // namespace gw
