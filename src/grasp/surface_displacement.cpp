#include "grasp/surface_displacement.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include <Eigen/Cholesky>

#include "geometry/sym_eigen3.h"
#include "kinematics/shape_distance.h"

namespace gw {

using Key = std::array<std::int16_t, 3>;

struct SurfaceDisplacement::RefCell {
  Key key{};
  std::uint16_t frames = 0;  // 0 = free slot
  std::uint32_t points = 0;
  std::uint32_t stamp = 0;   // frame whose displacement sums d_sum/d_n hold
  Eigen::Vector3f sum = Eigen::Vector3f::Zero();
  Eigen::Vector3f mean = Eigen::Vector3f::Zero();
  Eigen::Vector3f normal = Eigen::Vector3f::Zero();  // zero: no plane
  float d_sum = 0.0f;
  std::uint16_t d_n = 0;
  std::uint16_t frame_seen = 0;  // low bits of the last frame it was added in (once per frame)
};

struct SurfaceDisplacement::CurCell {
  Key key{};
  std::uint16_t n = 0;  // 0 = free slot
  bool near_hand = false;
  Eigen::Vector3f sum = Eigen::Vector3f::Zero();
  Eigen::Vector3f mean = Eigen::Vector3f::Zero();
  Eigen::Vector3f normal = Eigen::Vector3f::Zero();  // zero: too few neighbours
};

namespace {

std::uint32_t Hash(const Key& k) {
  return (static_cast<std::uint32_t>(static_cast<std::uint16_t>(k[0])) * 73856093u) ^
         (static_cast<std::uint32_t>(static_cast<std::uint16_t>(k[1])) * 19349663u) ^
         (static_cast<std::uint32_t>(static_cast<std::uint16_t>(k[2])) * 83492791u);
}

bool KeyOf(const Eigen::Vector3f& p, float cell, Key& key) {
  constexpr float kLimit = static_cast<float>(std::numeric_limits<std::int16_t>::max());
  for (int a = 0; a < 3; ++a) {
    const float i = std::floor(p[a] / cell);
    if (!(i >= -kLimit && i <= kLimit)) return false;
    key[static_cast<std::size_t>(a)] = static_cast<std::int16_t>(i);
  }
  return true;
}

// Slot of `key` in an open-addressing table (`used(slot)` says whether it is taken): the slot
// holding it, or the free slot where it goes; npos when the table is full.
template <typename Cell, typename Used>
std::size_t Find(std::span<Cell> table, const Key& key, Used used) {
  const std::size_t mask = table.size() - 1;
  std::size_t slot = Hash(key) & mask;
  for (std::size_t probe = 0; probe < table.size(); ++probe, slot = (slot + 1) & mask) {
    if (!used(table[slot]) || table[slot].key == key) return slot;
  }
  return static_cast<std::size_t>(-1);
}

constexpr std::size_t kNpos = static_cast<std::size_t>(-1);

// Calls fn(cell) for every used cell of `table` in the 3 x 3 x 3 block of keys around `key`
// (the key's own included).
template <typename Cell, typename Used, typename Fn>
void ForNeighbours(std::span<Cell> table, const Key& key, Used used, Fn fn) {
  for (int dx = -1; dx <= 1; ++dx)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dz = -1; dz <= 1; ++dz) {
        const Key k{static_cast<std::int16_t>(key[0] + dx), static_cast<std::int16_t>(key[1] + dy),
                    static_cast<std::int16_t>(key[2] + dz)};
        const std::size_t s = Find(table, k, used);
        if (s != kNpos && used(table[s])) fn(table[s]);
      }
}

// λ0/Σλ of a cell's 3 x 3 x 3 neighbourhood above which it has no plane. Reference cells are
// means over many frames: a flat patch reads ~1e-4, a 35 mm cup's wall ~0.004, a box's edge
// 0.05 or more. Current cells carry one frame's noise (up to ~0.01 at 1.2 m).
constexpr double kMaxReferenceCurvature = 0.015;
constexpr double kMaxCurrentCurvature = 0.03;
// m: a cell within this of its reference plane (or within the noise floor, if larger) agrees
// with it.
constexpr float kInlierBand = 0.001f;
// m: the palm moved this far since the latch: the hand (an arm) carries the object.
constexpr float kHandMotion = 0.002f;
// Before contact the noise floor is measured on every this-many-th frame.
constexpr int kFloorEvery = 4;

// PCA normal of the means of `n` cells (unit, towards `viewpoint` from `at`); zero if fewer
// than 4, a line, or curved beyond `max_curvature` (λ0/Σλ, the paper's curvature: an edge or a
// corner of a box has no plane a displacement could be measured against).
Eigen::Vector3f PlaneNormal(const Eigen::Vector3f* means, int n, const Eigen::Vector3f& at,
                            const Eigen::Vector3f& viewpoint, double max_curvature) {
  if (n < 4) return Eigen::Vector3f::Zero();
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (int i = 0; i < n; ++i) c += means[i].cast<double>();
  c /= n;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d d = means[i].cast<double>() - c;
    cov += d * d.transpose();
  }
  const SymEigen3 e = SymmetricEigen3(cov);
  // A line of cells (an edge seen edge-on) has no plane: the middle spread must be real.
  if (!(e.values(1) > 4.0 * e.values(0)) || !(e.values(1) > 0.0)) return Eigen::Vector3f::Zero();
  if (!(e.values(0) <= max_curvature * e.values.sum())) return Eigen::Vector3f::Zero();
  Eigen::Vector3f nrm = e.vectors.col(0).cast<float>();
  if (nrm.dot(viewpoint - at) < 0.0f) nrm = -nrm;
  return nrm;
}

// The depth (camera z) of the middle of `points`, from at most 255 of them evenly spaced.
float MedianDepth(std::span<const Point> points) {
  std::array<float, 255> zs;
  const std::size_t step = points.size() / zs.size() + 1;
  std::size_t n = 0;
  for (std::size_t i = 0; i < points.size() && n < zs.size(); i += step) zs[n++] = points[i].p.z();
  const auto mid = zs.begin() + static_cast<std::ptrdiff_t>(n / 2);
  std::nth_element(zs.begin(), mid, zs.begin() + static_cast<std::ptrdiff_t>(n));
  return *mid;
}

}  // namespace

Status ValidateDisplacementConfig(const DisplacementConfig& c) {
  if (!(c.threshold_mm > 0.0f && c.threshold_mm <= 50.0f)) return InvalidArgument("deformation.threshold_mm must be in (0, 50] mm");
  if (!(c.cell >= 0.002f && c.cell <= 0.02f)) return InvalidArgument("displacement.cell must be in [0.002, 0.02] m");
  if (!(c.hand_margin >= 0.0f && c.hand_margin <= 0.05f)) return InvalidArgument("displacement.hand_margin must be in [0, 0.05] m");
  if (c.min_patch_cells < 1 || c.min_patch_cells > 27) return InvalidArgument("displacement.min_patch_cells must be in 1..27");
  if (!(c.robust_scale > 0.0f && c.robust_scale <= 0.02f)) return InvalidArgument("displacement.robust_scale must be in (0, 0.02] m");
  if (c.icp_iterations < 0 || c.icp_iterations > 20) return InvalidArgument("displacement.icp_iterations must be in 0..20");
  return Status::Ok();
}

Status SurfaceDisplacement::Init(Arena& arena, const DisplacementConfig& config, std::size_t max_cells) {
  GW_RETURN_IF_ERROR(ValidateDisplacementConfig(config));
  if (max_cells == 0) return InvalidArgument("displacement: max_cells must be > 0");
  std::size_t slots = 1;
  while (slots < 2 * max_cells) slots <<= 1;
  config_ = config;
  GW_RETURN_IF_ERROR(arena.Allocate(slots, ref_));
  GW_RETURN_IF_ERROR(arena.Allocate(slots, cur_));
  GW_RETURN_IF_ERROR(arena.Allocate(max_cells, ref_used_));
  GW_RETURN_IF_ERROR(arena.Allocate(max_cells, cur_used_));
  GW_RETURN_IF_ERROR(arena.Allocate(max_cells, pair_cur_));
  GW_RETURN_IF_ERROR(arena.Allocate(max_cells, pair_ref_));
  GW_RETURN_IF_ERROR(arena.Allocate(max_cells, pair_d_));
  if (!arena.sizing()) {
    for (RefCell& c : ref_) c = RefCell{};
    for (CurCell& c : cur_) c = CurCell{};
    ref_count_ = cur_count_ = 0;
  }
  Reset();
  return Status::Ok();
}

void SurfaceDisplacement::Reset() {
  for (std::size_t i = 0; i < ref_count_; ++i) ref_[ref_used_[i]] = RefCell{};
  for (std::size_t i = 0; i < cur_count_; ++i) cur_[cur_used_[i]] = CurCell{};
  ref_count_ = cur_count_ = pairs_ = 0;
  counted_ = covisible_ = hand_cells_ = dropped_ = 0;
  stamp_ = 0;
  frames_ = 0;
  cell_ = config_.cell;
  measuring_ = false;
  moved_ = false;
  fit_explained_ = false;
  normals_current_ = false;
  motion_ = Eigen::Isometry3f::Identity();
  last_motion_ = Eigen::Isometry3f::Identity();
  step_ = Eigen::Isometry3f::Identity();
  displacement_ = 0.0f;
  floor_ = 0.0f;
}

float SurfaceDisplacement::CellAt(float depth) const {
  const float sigma = kAxialNoisePerM2 * depth * depth;
  if (!std::isfinite(sigma)) return config_.cell;
  return std::min(kMaxCell, std::max(config_.cell, kCellPerSigma * sigma));
}

float SurfaceDisplacement::threshold_m() const {
  return std::max(config_.threshold_mm * 0.001f, kFloorMargin * floor_);
}

void SurfaceDisplacement::NoObject() {
  displacement_ = 0.0f;
  covisible_ = 0;
}

void SurfaceDisplacement::BuildCurrent(std::span<const Point> points, const HandPose& pose,
                                       const Eigen::Vector3f& viewpoint) {
  for (std::size_t i = 0; i < cur_count_; ++i) cur_[cur_used_[i]] = CurCell{};
  cur_count_ = 0;
  auto used = [](const CurCell& c) { return c.n != 0; };
  for (const Point& q : points) {
    if (q.valid == 0) continue;
    Key key;
    if (!KeyOf(q.p, cell_, key)) {
      ++dropped_;
      continue;
    }
    const std::size_t slot = Find(cur_, key, used);
    if (slot == kNpos) {
      ++dropped_;
      continue;
    }
    CurCell& c = cur_[slot];
    if (c.n == 0) {
      if (cur_count_ == cur_used_.size()) {
        ++dropped_;
        continue;
      }
      c.key = key;
      cur_used_[cur_count_++] = static_cast<std::uint32_t>(slot);
    }
    if (c.n < std::numeric_limits<std::uint16_t>::max()) ++c.n;
    c.sum += q.p;
  }
  hand_cells_ = 0;
  // The shapes' bounds grown by the margin, and 0.1 mm more (far above DistanceToShape's float
  // rounding): a cell outside them is not near that shape, the exact test would say the same.
  const std::size_t shapes = pose.shapes.size();
  std::array<Eigen::Vector3f, kMaxShapes> lo, hi;
  for (std::size_t k = 0; k < shapes; ++k) ShapeBounds(pose.shapes[k], config_.hand_margin + 1e-4f, &lo[k], &hi[k]);
  for (std::size_t i = 0; i < cur_count_; ++i) {
    CurCell& c = cur_[cur_used_[i]];
    c.mean = c.sum / static_cast<float>(c.n);
    for (std::size_t k = 0; k < shapes; ++k) {
      const PosedShape& s = pose.shapes[k];
      if ((c.mean.array() < lo[k].array()).any() || (c.mean.array() > hi[k].array()).any()) continue;
      if (DistanceToShape(s, c.mean) < config_.hand_margin) {
        c.near_hand = true;
        ++hand_cells_;
        break;
      }
    }
  }
  // Each current cell's own plane, from the cells around it (the hand's included: geometry).
  std::array<Eigen::Vector3f, 27> nb;
  for (std::size_t i = 0; i < cur_count_; ++i) {
    CurCell& c = cur_[cur_used_[i]];
    if (c.near_hand) continue;
    int n = 0;
    ForNeighbours(cur_, c.key, used, [&](const CurCell& o) {
      if (!o.near_hand) nb[static_cast<std::size_t>(n++)] = o.mean;
    });
    c.normal = PlaneNormal(nb.data(), n, c.mean, viewpoint, kMaxCurrentCurvature);
  }
}

void SurfaceDisplacement::Remember() {
  auto used = [](const RefCell& c) { return c.frames != 0; };
  const std::uint16_t tag = static_cast<std::uint16_t>(frames_ + 1);
  for (std::size_t i = 0; i < cur_count_; ++i) {
    const CurCell& c = cur_[cur_used_[i]];
    if (c.near_hand) continue;
    const std::size_t slot = Find(ref_, c.key, used);
    if (slot == kNpos) {
      dropped_ += c.n;
      continue;
    }
    RefCell& r = ref_[slot];
    if (r.frames == 0) {
      if (ref_count_ == ref_used_.size()) {
        dropped_ += c.n;
        continue;
      }
      r.key = c.key;
      ref_used_[ref_count_++] = static_cast<std::uint32_t>(slot);
    }
    if (r.frame_seen != tag && r.frames < std::numeric_limits<std::uint16_t>::max()) ++r.frames;
    r.frame_seen = tag;
    r.points += c.n;
    r.sum += c.sum;
  }
  normals_current_ = false;
}

void SurfaceDisplacement::ReferenceNormals(const Eigen::Vector3f& viewpoint) {
  auto used = [](const RefCell& c) { return c.frames != 0; };
  counted_ = 0;
  for (std::size_t i = 0; i < ref_count_; ++i) {
    RefCell& r = ref_[ref_used_[i]];
    r.mean = r.sum / static_cast<float>(std::max<std::uint32_t>(r.points, 1));
    if (r.frames >= kMinReferenceFrames) ++counted_;
  }
  std::array<Eigen::Vector3f, 27> nb;
  for (std::size_t i = 0; i < ref_count_; ++i) {
    RefCell& r = ref_[ref_used_[i]];
    r.normal = Eigen::Vector3f::Zero();
    if (r.frames < kMinReferenceFrames) continue;
    int n = 0;
    ForNeighbours(ref_, r.key, used, [&](const RefCell& o) {
      if (o.frames >= kMinReferenceFrames) nb[static_cast<std::size_t>(n++)] = o.mean;
    });
    r.normal = PlaneNormal(nb.data(), n, r.mean, viewpoint, kMaxReferenceCurvature);
  }
  normals_current_ = true;
}

std::size_t SurfaceDisplacement::Correspond(const Eigen::Isometry3f& t) {
  auto used = [](const RefCell& c) { return c.frames != 0; };
  const float cos_max = std::cos(kMaxNormalAngleDeg * 3.14159265f / 180.0f);
  const float gate2 = 3.0f * cell_ * cell_;  // within the 26-neighbourhood
  pairs_ = 0;
  for (std::size_t i = 0; i < cur_count_; ++i) {
    const CurCell& c = cur_[cur_used_[i]];
    if (c.near_hand || c.normal.isZero()) continue;
    const Eigen::Vector3f q = t * c.mean;
    Key key;
    if (!KeyOf(q, cell_, key)) continue;
    std::size_t best = kNpos;
    float best_d2 = gate2;
    ForNeighbours(ref_, key, used, [&](const RefCell& o) {
      if (o.normal.isZero()) return;
      const float d2 = (q - o.mean).squaredNorm();
      if (d2 < best_d2) {
        best_d2 = d2;
        best = static_cast<std::size_t>(&o - ref_.data());
      }
    });
    if (best == kNpos) continue;
    const RefCell& r = ref_[best];
    const Eigen::Vector3f n_cur = t.linear() * c.normal;
    if (std::fabs(n_cur.dot(r.normal)) < cos_max) continue;
    pair_cur_[pairs_] = cur_used_[i];
    pair_ref_[pairs_] = static_cast<std::uint32_t>(best);
    pair_d_[pairs_] = r.normal.dot(q - r.mean);
    ++pairs_;
  }
  return pairs_;
}

void SurfaceDisplacement::Align() {
  const double s2 = static_cast<double>(config_.robust_scale) * config_.robust_scale;
  for (int it = 0; it < config_.icp_iterations; ++it) {
    if (Correspond(motion_) < 6) return;
    // Centre of the correspondences (current cells moved by the motion so far).
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < pairs_; ++i) centre += (motion_ * cur_[pair_cur_[i]].mean).cast<double>();
    centre /= static_cast<double>(pairs_);
    Eigen::Matrix<double, 6, 6> h = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 1> g = Eigen::Matrix<double, 6, 1>::Zero();
    for (std::size_t i = 0; i < pairs_; ++i) {
      const RefCell& r = ref_[pair_ref_[i]];
      const Eigen::Vector3d q = (motion_ * cur_[pair_cur_[i]].mean).cast<double>();
      const Eigen::Vector3d n = r.normal.cast<double>();
      const double res = pair_d_[i];
      const double k = s2 / (s2 + res * res);
      const double w = k * k;  // Geman–McClure
      Eigen::Matrix<double, 6, 1> j;
      j.head<3>() = (q - centre).cross(n);
      j.tail<3>() = n;
      h += w * j * j.transpose();
      g += w * res * j;
    }
    // Damping: directions the surface does not constrain (a plane's slide) stay put.
    const double lambda = 1e-3 * h.trace() / 6.0 + 1e-12;
    h += lambda * Eigen::Matrix<double, 6, 6>::Identity();
    const Eigen::Matrix<double, 6, 1> xi = h.ldlt().solve(-g);
    if (!xi.allFinite()) return;
    const Eigen::Vector3d w = xi.head<3>();
    const double angle = w.norm();
    Eigen::Matrix3d rot = Eigen::Matrix3d::Identity();
    if (angle > 1e-12) rot = Eigen::AngleAxisd(angle, w / angle).toRotationMatrix();
    Eigen::Isometry3d step = Eigen::Isometry3d::Identity();
    step.linear() = rot;
    step.translation() = centre + xi.tail<3>() - rot * centre;
    motion_ = step.cast<float>() * motion_;
    if (xi.tail<3>().norm() < 1e-5 && angle < 1e-4) break;
  }
}

float SurfaceDisplacement::MotionSize() const {
  float m = 0.0f;
  for (std::size_t i = 0; i < pairs_; ++i) {
    const Eigen::Vector3f& c = cur_[pair_cur_[i]].mean;
    m = std::max(m, (motion_ * c - c).norm());
  }
  return m;
}

std::size_t SurfaceDisplacement::InBand(const Eigen::Isometry3f& t) {
  const float band = std::max(kInlierBand, floor_);
  Correspond(t);
  std::size_t n = 0;
  for (std::size_t i = 0; i < pairs_; ++i) n += std::fabs(pair_d_[i]) < band ? 1u : 0u;
  return n;
}

bool SurfaceDisplacement::RigidMotionExplains() {
  const float band = std::max(kInlierBand, floor_);
  const std::size_t fitted = InBand(motion_);
  const std::size_t fitted_pairs = pairs_;
  const float size = MotionSize();
  const std::size_t still = InBand(Eigen::Isometry3f::Identity());
  const std::size_t still_pairs = pairs_;
  fit_explained_ = fitted_pairs >= 6 && 10 * fitted >= 7 * fitted_pairs;
  if (fitted_pairs < 6 || size < band) return false;
  // Half of the surface the fit pairs, not only of what the still pose pairs: an object that
  // slid away overlaps its old place with a shrinking part, and that part, still on its old
  // planes, is what the still pose pairs and explains.
  return 10 * fitted >= 7 * fitted_pairs && 2 * still < std::max(still_pairs, fitted_pairs);
}

float SurfaceDisplacement::Measure(const Eigen::Isometry3f& t) {
  Correspond(t);
  return MeasurePairs();
}

float SurfaceDisplacement::MeasurePairs() {
  auto used = [](const RefCell& c) { return c.frames != 0; };
  ++stamp_;
  covisible_ = pairs_;
  for (std::size_t i = 0; i < pairs_; ++i) {
    RefCell& r = ref_[pair_ref_[i]];
    if (r.stamp != stamp_) {
      r.stamp = stamp_;
      r.d_sum = 0.0f;
      r.d_n = 0;
    }
    r.d_sum += pair_d_[i];
    ++r.d_n;
  }
  float best = 0.0f;
  for (std::size_t i = 0; i < pairs_; ++i) {
    const RefCell& r = ref_[pair_ref_[i]];
    float sum = 0.0f;
    int n = 0;
    ForNeighbours(ref_, r.key, used, [&](const RefCell& o) {
      if (o.stamp != stamp_ || o.d_n == 0) return;
      sum += o.d_sum / o.d_n;
      ++n;
    });
    if (n >= config_.min_patch_cells) best = std::max(best, std::fabs(sum / static_cast<float>(n)));
  }
  return best;
}

void SurfaceDisplacement::Update(std::span<const Point> points, const HandPose& pose, bool remember,
                                 const Eigen::Vector3f& viewpoint) {
  if (remember && frames_ == 0 && !points.empty()) cell_ = CellAt(MedianDepth(points));
  BuildCurrent(points, pose, viewpoint);
  if (remember) {
    measuring_ = false;
    motion_ = Eigen::Isometry3f::Identity();
    ++frames_;
    Remember();
    displacement_ = 0.0f;
    covisible_ = 0;
    // From kMinReferenceFrames frames on the reference has planes: what this frame reads
    // against it is the noise floor, sampled every kFloorEvery-th frame (its planes are the
    // costly part of a frame before contact).
    if (frames_ > kMinReferenceFrames && frames_ % kFloorEvery == 0) {
      ReferenceNormals(viewpoint);
      displacement_ = Measure(Eigen::Isometry3f::Identity());
      floor_ = std::max(floor_, displacement_);
    }
    return;
  }
  if (!measuring_) {
    measuring_ = true;
    moved_ = false;
    fit_explained_ = false;
    motion_ = Eigen::Isometry3f::Identity();
    last_motion_ = Eigen::Isometry3f::Identity();
    step_ = Eigen::Isometry3f::Identity();
    palm_at_latch_ = pose.palm;
  }
  if (!normals_current_) ReferenceNormals(viewpoint);
  // Until the object is known to move the fit starts from rest every frame (a surface that
  // constrains the motion poorly, one face of a box and its in-plane slide, cannot drift the
  // estimate frame after frame), and from the last fit only where that explains clearly more.
  // Once it moves, from the last frame's pose and its prediction.
  if (!moved_) {
    // And from the last frame's fit moved on by its step, kept only where it puts clearly more
    // cells in band (9/8): a face sliding along itself reads as still (the still pose explains
    // it), so the object is not yet known to move while it gathers speed; once it turns, the
    // fit from rest would have to find centimetres and degrees at once and fails, and the
    // surface it no longer explains reads as displacement (a block slipping out of a hand:
    // 2-8 mm over four frames).
    // Only where the last fit was a rigid motion (it explained the surface: a squeezed
    // sponge's fits, which take up part of the squeeze, are not tracked) and lies farther
    // than a cell from rest somewhere on the surface (within a cell the fit from rest finds it
    // by itself: its correspondences reach one cell).
    const Eigen::Isometry3f warm = last_motion_ * step_;
    motion_ = Eigen::Isometry3f::Identity();
    Align();
    if (fit_explained_) {
      float warm_size = 0.0f;
      for (std::size_t i = 0; i < cur_count_; ++i) {
        const Eigen::Vector3f& c = cur_[cur_used_[i]].mean;
        warm_size = std::max(warm_size, (warm * c - c).norm());
      }
      if (warm_size >= cell_) {
        const Eigen::Isometry3f rest = motion_;
        const std::size_t n_rest = InBand(rest);
        motion_ = warm;
        Align();
        if (8 * InBand(motion_) < 9 * n_rest) motion_ = rest;
      }
    }
  } else {
    // Two starts: the last frame's pose, and that pose moved on by the last frame's step
    // (constant velocity). An object sliding out of the hand moves centimetres in a few frames;
    // from the last pose alone the fit lags it by about one step, and that lag reads as a
    // displacement of the whole surface. The prediction is kept only if it puts clearly more
    // cells in band (9/8), so a still or decelerating object keeps the plain warm start.
    const Eigen::Isometry3f last = motion_;
    Align();
    const Eigen::Isometry3f from_last = motion_;
    const std::size_t n_last = InBand(from_last);
    motion_ = last * step_;
    Align();
    if (8 * InBand(motion_) < 9 * n_last) motion_ = from_last;
  }
  // This frame's step, in the reference frame of the motion (M_t = M_{t-1} · step).
  step_ = last_motion_.inverse() * motion_;
  last_motion_ = motion_;
  // The fit of a rigid motion also takes up part of any smooth deformation (a plate's bend is
  // partly a tilt): the object counts as still until the fitted motion explains the surface
  // and standing still does not (RigidMotionExplains), and either the hand holding it has
  // moved or the motion is too large for a deformation the hand could have made without
  // moving (twice the threshold); from then on the motion is taken out.
  if (!moved_) {
    const bool hand_moved = (pose.palm - palm_at_latch_).norm() >= kHandMotion;
    // The fitted motion where the fingers hold the object: a bend leaves the held part in
    // place, an object slipping through a still hand moves there too.
    float at_tips = 0.0f;
    for (const Eigen::Vector3f& tip : pose.fingertips) at_tips = std::max(at_tips, (motion_ * tip - tip).norm());
    moved_ = RigidMotionExplains() && (hand_moved || at_tips >= threshold_m());
    // Still: RigidMotionExplains has just paired the cells under the still pose.
    if (!moved_) {
      displacement_ = MeasurePairs();
      return;
    }
  }
  displacement_ = Measure(motion_);  // moved_ here: a still object returned above
}

}  // namespace gw
