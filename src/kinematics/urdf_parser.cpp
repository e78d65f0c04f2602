#include "kinematics/urdf_parser.h"

#include <tinyxml2.h>

#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <system_error>

namespace gw {
namespace {

using tinyxml2::XMLElement;

// Context of an error message: "joint 'rh_FFJ3' (line 42)".
struct Where {
  const char* kind;
  const char* name;
  int line;
};

bool IsSpace(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

bool ParseNumber(std::string_view tok, double& v) {
  if (!tok.empty() && tok.front() == '+') tok.remove_prefix(1);
  if (tok.empty()) return false;
  const char* end = tok.data() + tok.size();
  const auto [ptr, ec] = std::from_chars(tok.data(), end, v);
  return ec == std::errc() && ptr == end && std::isfinite(v) &&
         std::isfinite(static_cast<float>(v));
}

// Parses exactly out.size() whitespace-separated numbers from `text`.
Status ParseNumbers(const char* text, std::span<double> out, const Where& w, const char* elem,
                    const char* attr) {
  std::string_view s(text);
  std::size_t count = 0;
  std::size_t i = 0;
  while (true) {
    while (i < s.size() && IsSpace(s[i])) ++i;
    if (i == s.size()) break;
    std::size_t j = i;
    while (j < s.size() && !IsSpace(s[j])) ++j;
    double v = 0.0;
    if (count == out.size() || !ParseNumber(s.substr(i, j - i), v)) {
      return InvalidArgument("%s '%s' (line %d): bad number in <%s %s=\"%.24s\">", w.kind,
                             w.name, w.line, elem, attr, text);
    }
    out[count++] = v;
    i = j;
  }
  if (count != out.size()) {
    return InvalidArgument("%s '%s' (line %d): <%s %s=\"%.24s\"> needs %zu numbers", w.kind,
                           w.name, w.line, elem, attr, text, out.size());
  }
  return Status::Ok();
}

// Reads an optional attribute of N numbers; leaves `out` (the default) untouched if absent.
Status ReadOptional(const XMLElement* e, const char* attr, std::span<double> out, const Where& w) {
  if (e == nullptr) return Status::Ok();
  const char* text = e->Attribute(attr);
  if (text == nullptr) return Status::Ok();
  return ParseNumbers(text, out, w, e->Name(), attr);
}

Eigen::Isometry3f OriginFromXyzRpy(const double xyz[3], const double rpy[3]) {
  // URDF fixed-axis roll-pitch-yaw: R = Rz(yaw) * Ry(pitch) * Rx(roll).
  const Eigen::Matrix3d r = (Eigen::AngleAxisd(rpy[2], Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(rpy[1], Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(rpy[0], Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  Eigen::Isometry3f t = Eigen::Isometry3f::Identity();
  t.linear() = r.cast<float>();
  t.translation() = Eigen::Vector3d(xyz[0], xyz[1], xyz[2]).cast<float>();
  return t;
}

// Reads a required attribute of N numbers of `e`; `w` is the context (the link, the line of `e`).
Status ReadRequired(const XMLElement* e, const char* attr, std::span<double> out, const Where& w) {
  const char* text = e->Attribute(attr);
  if (text == nullptr) {
    return InvalidArgument("%s '%s' (line %d): <%s> needs %s=", w.kind, w.name, w.line, e->Name(),
                           attr);
  }
  return ParseNumbers(text, out, w, e->Name(), attr);
}

// One <collision> of link `link`: appends a shape to `shapes` (or counts a skipped mesh).
Status ParseCollision(const XMLElement* c, std::int16_t link, const char* link_name,
                      std::span<LinkShape> shapes, std::size_t& num_shapes,
                      std::size_t& skipped_meshes) {
  const Where wc{"link", link_name, c->GetLineNum()};
  const XMLElement* geometry = c->FirstChildElement("geometry");
  if (geometry == nullptr) {
    return InvalidArgument("link '%s' (line %d): <collision> without <geometry>", link_name,
                           wc.line);
  }
  const XMLElement* g = geometry->FirstChildElement();
  if (g == nullptr) {
    return InvalidArgument("link '%s' (line %d): empty <geometry>", link_name,
                           geometry->GetLineNum());
  }
  if (g->NextSiblingElement() != nullptr) {
    return InvalidArgument("link '%s' (line %d): <geometry> holds more than one shape", link_name,
                           g->NextSiblingElement()->GetLineNum());
  }
  const Where w{"link", link_name, g->GetLineNum()};
  const std::string_view kind(g->Name());
  if (kind == "mesh") {
    ++skipped_meshes;
    return Status::Ok();
  }

  LinkShape shape;
  shape.link = link;
  if (kind == "cylinder") {
    double radius = 0.0;
    double length = 0.0;
    GW_RETURN_IF_ERROR(ReadRequired(g, "radius", std::span<double>(&radius, 1), w));
    GW_RETURN_IF_ERROR(ReadRequired(g, "length", std::span<double>(&length, 1), w));
    if (!(radius > 0.0) || !(length >= 0.0)) {
      return InvalidArgument("link '%s' (line %d): <cylinder radius=%g length=%g> needs radius > 0"
                             " and length >= 0", link_name, w.line, radius, length);
    }
    // Modelled as a capsule with the same axis segment (see LinkShape).
    shape.type = ShapeType::kCapsule;
    shape.size = Eigen::Vector3d(radius, 0.5 * length, 0.0).cast<float>();
  } else if (kind == "sphere") {
    double radius = 0.0;
    GW_RETURN_IF_ERROR(ReadRequired(g, "radius", std::span<double>(&radius, 1), w));
    if (!(radius > 0.0)) {
      return InvalidArgument("link '%s' (line %d): <sphere radius=%g> needs radius > 0", link_name,
                             w.line, radius);
    }
    shape.type = ShapeType::kSphere;
    shape.size = Eigen::Vector3d(radius, 0.0, 0.0).cast<float>();
  } else if (kind == "box") {
    double size[3] = {0, 0, 0};
    GW_RETURN_IF_ERROR(ReadRequired(g, "size", size, w));
    if (!(size[0] >= 0.0) || !(size[1] >= 0.0) || !(size[2] >= 0.0)) {
      return InvalidArgument("link '%s' (line %d): <box size=\"%g %g %g\"> has a negative size",
                             link_name, w.line, size[0], size[1], size[2]);
    }
    shape.type = ShapeType::kBox;
    shape.size = (0.5 * Eigen::Vector3d(size[0], size[1], size[2])).cast<float>();
  } else {
    return InvalidArgument("link '%s' (line %d): unknown geometry <%.24s> (box, cylinder, sphere, "
                           "mesh)", link_name, w.line, g->Name());
  }

  double xyz[3] = {0, 0, 0};
  double rpy[3] = {0, 0, 0};
  const XMLElement* origin = c->FirstChildElement("origin");
  GW_RETURN_IF_ERROR(ReadOptional(origin, "xyz", xyz, wc));
  GW_RETURN_IF_ERROR(ReadOptional(origin, "rpy", rpy, wc));
  shape.origin = OriginFromXyzRpy(xyz, rpy);

  if (num_shapes == shapes.size()) {
    return ResourceExhausted("more than %zu collision shapes (link '%s', line %d)", shapes.size(),
                             link_name, w.line);
  }
  shapes[num_shapes++] = shape;
  return Status::Ok();
}

// Resolves <tag link="..."/> of a joint to a link index.
Status ReadLinkRef(const XMLElement* joint, const char* tag, const HandModel& m, const Where& w,
                   int& out) {
  const XMLElement* e = joint->FirstChildElement(tag);
  const char* link = e != nullptr ? e->Attribute("link") : nullptr;
  if (link == nullptr) {
    return InvalidArgument("%s '%s' (line %d): missing <%s link=...>", w.kind, w.name, w.line, tag);
  }
  out = m.FindLink(link);
  if (out < 0) {
    return InvalidArgument("%s '%s' (line %d): unknown %s link '%s'", w.kind, w.name, w.line, tag,
                           link);
  }
  return Status::Ok();
}

Status ParseJointType(const char* type, const Where& w, JointType& out) {
  if (type == nullptr) {
    return InvalidArgument("%s '%s' (line %d): missing type", w.kind, w.name, w.line);
  }
  const std::string_view t(type);
  if (t == "fixed") {
    out = JointType::kFixed;
  } else if (t == "revolute") {
    out = JointType::kRevolute;
  } else if (t == "continuous") {
    out = JointType::kContinuous;
  } else if (t == "prismatic") {
    out = JointType::kPrismatic;
  } else if (t == "floating" || t == "planar") {
    return InvalidArgument("%s '%s' (line %d): unsupported joint type '%s'", w.kind, w.name,
                           w.line, type);
  } else {
    return InvalidArgument("%s '%s' (line %d): unknown joint type '%.20s'", w.kind, w.name,
                           w.line, type);
  }
  return Status::Ok();
}

// One <joint> element in document order, before topological sorting.
struct DocJoint {
  Joint joint;
  const char* mimic_master = nullptr;  // points into the tinyxml2 document
  int line = 0;
};

Status ParseJoint(const XMLElement* e, const HandModel& m, DocJoint& out) {
  const int line = e->GetLineNum();
  const char* name = e->Attribute("name");
  if (name == nullptr) return InvalidArgument("<joint> (line %d): missing name", line);
  const Where w{"joint", name, line};
  if (!out.joint.name.Assign(name)) {
    return InvalidArgument("joint (line %d): name longer than %zu chars: '%.40s...'", line,
                           kMaxNameLen - 1, name);
  }
  out.line = line;
  Joint& j = out.joint;
  GW_RETURN_IF_ERROR(ParseJointType(e->Attribute("type"), w, j.type));

  int parent = -1;
  int child = -1;
  GW_RETURN_IF_ERROR(ReadLinkRef(e, "parent", m, w, parent));
  GW_RETURN_IF_ERROR(ReadLinkRef(e, "child", m, w, child));
  j.parent_link = static_cast<std::int16_t>(parent);
  j.child_link = static_cast<std::int16_t>(child);

  double xyz[3] = {0, 0, 0};
  double rpy[3] = {0, 0, 0};
  const XMLElement* origin = e->FirstChildElement("origin");
  GW_RETURN_IF_ERROR(ReadOptional(origin, "xyz", xyz, w));
  GW_RETURN_IF_ERROR(ReadOptional(origin, "rpy", rpy, w));
  j.origin = OriginFromXyzRpy(xyz, rpy);

  double axis[3] = {1, 0, 0};
  GW_RETURN_IF_ERROR(ReadOptional(e->FirstChildElement("axis"), "xyz", axis, w));
  const Eigen::Vector3d a(axis[0], axis[1], axis[2]);
  if (j.type != JointType::kFixed && a.norm() < 1e-9) {
    return InvalidArgument("joint '%s' (line %d): zero <axis xyz>", name, line);
  }
  j.axis = Eigen::Vector3f::UnitX();
  if (j.type != JointType::kFixed) j.axis = a.normalized().cast<float>();

  const XMLElement* limit = e->FirstChildElement("limit");
  double lower = 0.0;
  double upper = 0.0;
  switch (j.type) {
    case JointType::kFixed:
      break;
    case JointType::kContinuous:
      lower = -std::numeric_limits<double>::infinity();
      upper = std::numeric_limits<double>::infinity();
      break;
    case JointType::kRevolute:
    case JointType::kPrismatic:
      if (limit == nullptr) {
        return InvalidArgument("joint '%s' (line %d): %s joint needs <limit>", name, line,
                               JointTypeName(j.type));
      }
      GW_RETURN_IF_ERROR(ReadOptional(limit, "lower", std::span<double>(&lower, 1), w));
      GW_RETURN_IF_ERROR(ReadOptional(limit, "upper", std::span<double>(&upper, 1), w));
      if (lower > upper) {
        return InvalidArgument("joint '%s' (line %d): <limit> lower %g > upper %g", name, line,
                               lower, upper);
      }
      break;
  }
  j.lower = static_cast<float>(lower);
  j.upper = static_cast<float>(upper);

  if (const XMLElement* mimic = e->FirstChildElement("mimic")) {
    out.mimic_master = mimic->Attribute("joint");
    if (out.mimic_master == nullptr) {
      return InvalidArgument("joint '%s' (line %d): <mimic> needs joint=", name, line);
    }
    if (j.type == JointType::kFixed) {
      return InvalidArgument("joint '%s' (line %d): a fixed joint cannot <mimic>", name, line);
    }
    double mult = 1.0;
    double offset = 0.0;
    GW_RETURN_IF_ERROR(ReadOptional(mimic, "multiplier", std::span<double>(&mult, 1), w));
    GW_RETURN_IF_ERROR(ReadOptional(mimic, "offset", std::span<double>(&offset, 1), w));
    j.mimic_multiplier = static_cast<float>(mult);
    j.mimic_offset = static_cast<float>(offset);
  }
  return Status::Ok();
}

}  // namespace

Status HandModel::Parse(std::string_view urdf_xml, HandModel& out) {
  return ParseUrdf(urdf_xml, out);
}

Status ParseUrdf(std::string_view urdf_xml, HandModel& out) {
  out = HandModel{};
  HandModel m;

  tinyxml2::XMLDocument doc;
  if (doc.Parse(urdf_xml.data(), urdf_xml.size()) != tinyxml2::XML_SUCCESS) {
    return InvalidArgument("malformed XML (line %d): %s", doc.ErrorLineNum(), doc.ErrorStr());
  }
  const XMLElement* robot = doc.RootElement();
  if (robot == nullptr || std::strcmp(robot->Name(), "robot") != 0) {
    return InvalidArgument("root element (line %d) is <%s>, expected <robot>",
                           robot != nullptr ? robot->GetLineNum() : 0,
                           robot != nullptr ? robot->Name() : "");
  }
  if (const char* robot_name = robot->Attribute("name")) {
    if (!m.name_.Assign(robot_name)) {
      return InvalidArgument("<robot> (line %d): name longer than %zu chars", robot->GetLineNum(),
                             kMaxNameLen - 1);
    }
  }

  // Pass 1: links (URDF allows joints to reference links declared later).
  for (const XMLElement* e = robot->FirstChildElement("link"); e != nullptr;
       e = e->NextSiblingElement("link")) {
    const int line = e->GetLineNum();
    const char* name = e->Attribute("name");
    if (name == nullptr) return InvalidArgument("<link> (line %d): missing name", line);
    if (m.num_links_ == kMaxLinks) {
      return ResourceExhausted("more than %zu links (link '%s', line %d)", kMaxLinks, name, line);
    }
    if (m.FindLink(name) >= 0) {
      return InvalidArgument("link '%s' (line %d): duplicate link name", name, line);
    }
    Link& link = m.links_[m.num_links_];
    if (!link.name.Assign(name)) {
      return InvalidArgument("link (line %d): name longer than %zu chars: '%.40s...'", line,
                             kMaxNameLen - 1, name);
    }
    link.parent_joint = -1;
    const auto link_index = static_cast<std::int16_t>(m.num_links_);
    ++m.num_links_;
    for (const XMLElement* c = e->FirstChildElement("collision"); c != nullptr;
         c = c->NextSiblingElement("collision")) {
      GW_RETURN_IF_ERROR(ParseCollision(c, link_index, name, m.shapes_, m.num_shapes_,
                                        m.skipped_meshes_));
    }
  }
  if (m.num_links_ == 0) return InvalidArgument("<robot> has no <link>");

  // Pass 2: joints in document order. link.parent_joint temporarily holds a document index.
  DocJoint doc_joints[kMaxJoints];
  std::size_t nj = 0;
  for (const XMLElement* e = robot->FirstChildElement("joint"); e != nullptr;
       e = e->NextSiblingElement("joint")) {
    if (nj == kMaxJoints) {
      return ResourceExhausted("more than %zu joints (line %d)", kMaxJoints, e->GetLineNum());
    }
    DocJoint& dj = doc_joints[nj];
    GW_RETURN_IF_ERROR(ParseJoint(e, m, dj));
    for (std::size_t k = 0; k < nj; ++k) {
      if (doc_joints[k].joint.name.view() == dj.joint.name.view()) {
        return InvalidArgument("joint '%s' (line %d): duplicate joint name", dj.joint.name.s,
                               dj.line);
      }
    }
    Link& child = m.links_[static_cast<std::size_t>(dj.joint.child_link)];
    if (child.parent_joint >= 0) {
      return InvalidArgument("link '%s' has two parents: joints '%s' and '%s' (line %d)",
                             child.name.s,
                             doc_joints[static_cast<std::size_t>(child.parent_joint)].joint.name.s,
                             dj.joint.name.s, dj.line);
    }
    child.parent_joint = static_cast<std::int16_t>(nj);
    ++nj;
  }

  // Exactly one root: the link no joint points to.
  int root = -1;
  for (std::size_t l = 0; l < m.num_links_; ++l) {
    if (m.links_[l].parent_joint >= 0) continue;
    if (root >= 0) {
      return InvalidArgument("more than one root link: '%s' and '%s' have no parent joint",
                             m.links_[static_cast<std::size_t>(root)].name.s, m.links_[l].name.s);
    }
    root = static_cast<int>(l);
  }
  if (root < 0) {
    return InvalidArgument("kinematic cycle: every link has a parent (e.g. joint '%s', line %d)",
                           doc_joints[0].joint.name.s, doc_joints[0].line);
  }

  // Breadth-first from the root: each joint comes after the joint of its parent link. Since every
  // link has at most one parent, the part reached from the root is a tree; anything left over
  // hangs off a cycle.
  std::int16_t order[kMaxJoints];      // stored position -> document index
  std::int16_t position[kMaxJoints];   // document index -> stored position
  std::int16_t queue[kMaxLinks];
  std::size_t no = 0;
  std::size_t qn = 0;
  queue[qn++] = static_cast<std::int16_t>(root);
  for (std::size_t qi = 0; qi < qn; ++qi) {
    for (std::size_t d = 0; d < nj; ++d) {
      if (doc_joints[d].joint.parent_link != queue[qi]) continue;
      position[d] = static_cast<std::int16_t>(no);
      order[no++] = static_cast<std::int16_t>(d);
      queue[qn++] = doc_joints[d].joint.child_link;
    }
  }
  if (no != nj) {
    for (std::size_t d = 0; d < nj; ++d) {
      bool reached = false;
      for (std::size_t k = 0; k < no; ++k) reached = reached || order[k] == static_cast<int>(d);
      if (!reached) {
        return InvalidArgument("kinematic cycle through joint '%s' (line %d): not reachable from "
                               "root link '%s'", doc_joints[d].joint.name.s, doc_joints[d].line,
                               m.links_[static_cast<std::size_t>(root)].name.s);
      }
    }
  }

  for (std::size_t k = 0; k < nj; ++k) {
    m.joints_[k] = doc_joints[static_cast<std::size_t>(order[k])].joint;
    m.links_[static_cast<std::size_t>(m.joints_[k].child_link)].parent_joint =
        static_cast<std::int16_t>(k);
  }
  m.num_joints_ = nj;

  // Actuated order = document order of non-fixed, non-mimic joints.
  for (std::size_t d = 0; d < nj; ++d) {
    const DocJoint& dj = doc_joints[d];
    if (dj.joint.type == JointType::kFixed || dj.mimic_master != nullptr) continue;
    const std::size_t k = static_cast<std::size_t>(position[d]);
    m.joints_[k].actuated_index = static_cast<std::int16_t>(m.num_actuated_);
    m.actuated_[m.num_actuated_++] = static_cast<std::int16_t>(k);
  }

  for (std::size_t d = 0; d < nj; ++d) {
    const DocJoint& dj = doc_joints[d];
    if (dj.mimic_master == nullptr) continue;
    const int master = m.FindJoint(dj.mimic_master);
    if (master < 0) {
      return InvalidArgument("joint '%s' (line %d): <mimic> of unknown joint '%s'",
                             dj.joint.name.s, dj.line, dj.mimic_master);
    }
    if (m.joints_[static_cast<std::size_t>(master)].actuated_index < 0) {
      return InvalidArgument("joint '%s' (line %d): <mimic> master '%s' is fixed or a mimic",
                             dj.joint.name.s, dj.line, dj.mimic_master);
    }
    m.joints_[static_cast<std::size_t>(position[d])].mimic_of = static_cast<std::int16_t>(master);
  }

  m.root_ = root;
  m.palm_ = root;
  out = m;
  return Status::Ok();
}

}  // namespace gw
