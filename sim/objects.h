#pragma once
/// \file
/// The paper's four test objects (Mateo, Gil, Torres, Sensors 2016) as ray-traceable solids
/// with their own deformation mode, driven by fingertip contacts, and two rigid controls that
/// never deform (a detector must not report them deformed).
///
/// Object frame: origin at the centre of the object's footprint on the table, z up (the same
/// orientation as the world frame when the pose is identity). `SetPose` places it in the
/// parent frame, which is whatever frame the rays and fingertip probes are given in (the Scene
/// uses the camera frame). Shapes (undeformed):
///  - sponge: soft box 10 x 7 x 4 cm (x, y, z), lying on the table;
///  - brick:  juice carton 6 x 4 x 10 cm, standing;
///  - glass:  thin-walled plastic cup, r = 3.5 cm, h = 10 cm, open top, wall 1.5 mm;
///  - insole: plate 25 x 0.5 x 9 cm standing on its long edge (held by a slot in the table
///            that is not rendered) so that a top grasp pinches it across its thickness;
///  - block:  rigid wooden block 8 x 5 x 5 cm, lying on the table (control);
///  - can:    rigid steel can, a closed cylinder r = 3.3 cm, h = 11.5 cm, standing (control).
/// `size_scale` multiplies every dimension above (the deformation widths below stay).
///
/// Deformation: each object has an inward displacement field d(p, n) on its undeformed surface
/// (p point, n outward normal, both object frame; d > 0 moves the surface into the material,
/// d < 0 bulges it out), built from the current contacts (SurfaceContact: where a fingertip
/// sphere penetrates the undeformed solid and how deep):
///  - sponge: sum of Gaussian dents exp(-|p-c|^2 / 2w^2) with w = 1.2 cm + 0.5 depth, each as
///            deep as its contact's penetration; elsewhere a bulge that returns about half the
///            dented volume, spread over the free surface and fading to 0 at the table;
///  - brick:  a dent only on the contacted face, shaped by a Gaussian (sigma 1.8 cm) times the
///            panel profile sqrt((1-(u/A)^2)(1-(v/B)^2)) so edges stay rigid (a contact near an
///            edge dents less than its penetration);
///  - glass:  radial buckling: per contact a Gaussian dent in angle (sigma 0.45 rad) and height
///            (sigma 2.5 cm) plus 3 angular lobes (orders 3, 4, 5) with seeded phases and
///            amplitudes that grow in once the penetration exceeds ~4 mm; lobes go both in and
///            out; stiff bottom and rim; walls move together (inner wall follows the outer);
///  - insole: local foam compression (Gaussian sigma 1.2 cm, depth = penetration) plus a
///            U-shaped bend of the plate along its length, amplitude = sum of penetrations,
///            towards the side the outermost contacts push;
///  - block, can: none (d = 0 everywhere, MaxDisplacement() = 0 whatever the contacts).
/// Rendering a deformed surface (approximation, see Intersect): the undeformed surface is hit
/// first; the hit point is moved by d along the inward normal and re-expressed as a distance
/// along the same pixel ray by intersecting the ray with the displaced tangent plane
/// (t' = t + d / cos(incidence), cos clamped >= 0.2), with two fixed-point refinements that
/// re-sample d where the ray meets that plane. Silhouettes are those of the undeformed solid
/// (a bulge does not widen the outline). The shading normal is tilted by the gradient of d.
/// Memory: a fixed list of ~1500 surface samples per object (std::vector, built in the
/// constructor) to evaluate MaxDisplacement; SetContacts is O(samples x contacts).

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "core/status.h"
#include "sim/primitives.h"

namespace gw::sim {

enum class ObjectKind : std::uint8_t {
  kSponge = 0, kBrick = 1, kGlass = 2, kInsole = 3, kBlock = 4, kCan = 5
};
/// Every kind, in enum order (for parsing, listing and tests).
inline constexpr ObjectKind kAllObjectKinds[] = {ObjectKind::kSponge, ObjectKind::kBrick, ObjectKind::kGlass,
                                                 ObjectKind::kInsole, ObjectKind::kBlock, ObjectKind::kCan};

/// "sponge", "brick", "glass", "insole", "block", "can".
const char* ObjectKindName(ObjectKind kind);
/// True for the rigid controls (block, can): their displacement field is identically 0.
bool IsRigid(ObjectKind kind);
/// Inverse of ObjectKindName; kInvalidArgument for anything else.
Result<ObjectKind> ParseObjectKind(std::string_view name);

/// A fingertip pressing into the undeformed object, in the OBJECT frame.
struct SurfaceContact {
  Eigen::Vector3f point = Eigen::Vector3f::Zero();   ///< Closest undeformed surface point.
  Eigen::Vector3f normal = Eigen::Vector3f::UnitZ(); ///< Outward normal there.
  float depth = 0.0f;                                ///< Penetration (m), > 0.
  int part = 0;                                      ///< Surface part (face) of `point`.
  int id = 0;  ///< Stable identity (fingertip index): seeds the glass's lobes per finger.
};

class DeformableObject {
 public:
  static constexpr std::size_t kMaxContacts = 8;

  DeformableObject() : DeformableObject(ObjectKind::kSponge, 0) {}
  /// `seed` drives the glass's buckling phases (other kinds ignore it). `size_scale`
  /// multiplies the object's dimensions (precondition: > 0; 1 = the sizes above).
  DeformableObject(ObjectKind kind, std::uint32_t seed, float size_scale = 1.0f);

  [[nodiscard]] ObjectKind kind() const { return kind_; }
  [[nodiscard]] float size_scale() const { return scale_; }
  /// Object-frame axis-aligned bounding box of the undeformed solid (min, max corners).
  [[nodiscard]] Eigen::AlignedBox3f LocalBox() const;
  [[nodiscard]] Rgb colour() const { return colour_; }
  /// Rigid placement: parent_T_object (rest pose: object frame = world frame).
  void SetPose(const Eigen::Isometry3f& parent_T_object);
  [[nodiscard]] const Eigen::Isometry3f& pose() const { return pose_; }

  /// Signed distance (m, < 0 inside) from a parent-frame point to the UNDEFORMED solid (the
  /// glass counts as a closed solid cylinder); optionally the closest surface point, its
  /// outward normal (parent frame) and its surface part.
  [[nodiscard]] float SignedDistance(const Eigen::Vector3f& p_parent, Eigen::Vector3f* closest,
                                     Eigen::Vector3f* normal, int* part = nullptr) const;
  /// Contact of a fingertip sphere (parent frame) with the undeformed solid: true and *c filled
  /// (object frame) when radius - SignedDistance(centre) > 0.
  [[nodiscard]] bool Probe(const Eigen::Vector3f& centre_parent, float radius,
                           SurfaceContact* c) const;

  /// Contact measured against one surface part only (the face a fingertip first touched):
  /// depth = radius - (height of the centre above that face's plane / the glass's side
  /// cylinder), contact point = the centre projected onto the face. False when the projection
  /// leaves the face (by more than `radius`) or depth <= 0. Keeps a pressing fingertip on the
  /// face it pushes even when its centre gets closer to another face (deep sponge dents).
  [[nodiscard]] bool ProbeFace(const Eigen::Vector3f& centre_parent, float radius, int part,
                               SurfaceContact* c) const;

  /// Replaces the contacts driving the deformation (object frame) and updates
  /// MaxDisplacement(). Errors: kResourceExhausted if more than kMaxContacts (none applied),
  /// kInvalidArgument for a negative or non-finite depth.
  [[nodiscard]] Status SetContacts(std::span<const SurfaceContact> contacts);
  [[nodiscard]] std::span<const SurfaceContact> contacts() const {
    return {contacts_.data(), num_contacts_};
  }

  /// Largest |surface displacement| currently applied (m), over the contact points and a
  /// fixed set of surface samples. 0 without contacts.
  [[nodiscard]] float MaxDisplacement() const { return max_displacement_; }

  /// Inward displacement (m) of the undeformed surface point p with outward normal n on
  /// `part`, object frame (the field described in the file comment).
  [[nodiscard]] float InwardDisplacement(const Eigen::Vector3f& p, const Eigen::Vector3f& n,
                                         int part) const;

  /// Nearest hit of a parent-frame ray with the DEFORMED surface (see the file comment for the
  /// approximation). Same contract as the primitives' Intersect.
  bool Intersect(const Ray& ray_parent, float t_min, Hit& hit) const;

  /// Bounding sphere in the parent frame (with a margin for bulges).
  [[nodiscard]] Sphere Bound() const;

 private:
  struct Sample {
    Eigen::Vector3f p, n;
    int part;
  };
  bool IntersectUndeformed(const Ray& ray_local, float t_min, Hit& hit) const;
  [[nodiscard]] bool Cylindrical() const;  // glass, can: CylinderDistance, radius_/height_
  void BuildSamples();
  void UpdateDerived();

  ObjectKind kind_ = ObjectKind::kSponge;
  Rgb colour_;
  Eigen::Isometry3f pose_ = Eigen::Isometry3f::Identity();
  float scale_ = 1.0f;
  float radius_ = 0.0f, height_ = 0.0f;  // glass, can
  Box box_;            // sponge, brick, insole, block (object frame)
  OpenCylinder cup_;   // glass (object frame)
  Cylinder tin_;       // can (object frame)
  std::array<SurfaceContact, kMaxContacts> contacts_{};
  std::size_t num_contacts_ = 0;
  // Derived per SetContacts.
  std::array<float, kMaxContacts> width_{};   // sponge dent widths
  float bulge_ = 0.0f;                        // sponge bulge amplitude
  float bend_amp_ = 0.0f, bend_x0_ = 0.0f;    // insole bend (signed amplitude, centre)
  std::array<std::array<float, 3>, kMaxContacts> lobe_amp_{}, lobe_phase_{};  // glass
  std::uint32_t seed_ = 0;
  float max_displacement_ = 0.0f;
  std::vector<Sample> samples_;
};

}  // namespace gw::sim
