#include "perception/supervoxel_segmenter.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "geometry/radix_sort.h"
#include "geometry/sym_eigen3.h"
#include "perception/link_touch.h"

namespace gw {
namespace {

constexpr std::uint32_t kEmpty = 0xFFFFFFFFu;
constexpr int kAxisBits = 21;
constexpr std::int64_t kAxisOffset = std::int64_t{1} << 20;
// Cells within kAxisLimit of the origin keep every field of a packed key, and of its ring-2
// neighbours' keys, inside [0, 2^21): adding a packed offset never carries into the next field.
constexpr std::int64_t kAxisLimit = kAxisOffset - 4;
constexpr float kPi = 3.14159265358979f;
// Keys after the last voxel that compare above every key: the neighbour pass reads three
// candidates per row without a bound check.
constexpr std::size_t kKeySentinels = 3;

std::uint64_t Pack(const std::int64_t c[3]) {
  return (static_cast<std::uint64_t>(c[0] + kAxisOffset) << (2 * kAxisBits)) |
         (static_cast<std::uint64_t>(c[1] + kAxisOffset) << kAxisBits) |
         static_cast<std::uint64_t>(c[2] + kAxisOffset);
}

constexpr std::int64_t Offset(int dx, int dy, int dz) {
  return dx * (std::int64_t{1} << (2 * kAxisBits)) + dy * (std::int64_t{1} << kAxisBits) + dz;
}

std::uint64_t Add(std::uint64_t key, std::int64_t off) {
  return static_cast<std::uint64_t>(static_cast<std::int64_t>(key) + off);
}

// Cell of p on a grid of edge 1/inv through the origin, in double so the float coordinate's
// cell is exact. False when not finite or beyond kAxisLimit cells. floor(x) in [-L, L] is
// x in [-L, L + 1); there the truncation, one less where it rounded up, is floor (no libm
// call and no rounding mode).
bool CellOf(const Eigen::Vector3f& p, double inv, std::int64_t c[3]) {
  for (int a = 0; a < 3; ++a) {
    const double x = static_cast<double>(p[a]) * inv;
    if (!(x >= -static_cast<double>(kAxisLimit) && x < static_cast<double>(kAxisLimit) + 1.0)) return false;
    const auto i = static_cast<std::int64_t>(x);
    c[a] = static_cast<double>(i) > x ? i - 1 : i;
  }
  return true;
}

std::uint32_t Hash(std::uint64_t key, std::uint32_t bits) {
  return static_cast<std::uint32_t>((key * 0x9E3779B97F4A7C15ull) >> (64 - bits));
}

}  // namespace

Status ValidateSupervoxelConfig(const SupervoxelConfig& c) {
  if (!(c.voxel_resolution > 0.0f) || c.voxel_resolution > 0.1f) {
    return InvalidArgument("supervoxel: voxel_resolution must be in (0, 0.1] m");
  }
  if (!(c.seed_resolution >= c.voxel_resolution) || c.seed_resolution > 1.0f) {
    return InvalidArgument("supervoxel: seed_resolution must be in [voxel_resolution, 1] m");
  }
  if (!(c.colour_weight >= 0.0f) || !std::isfinite(c.colour_weight)) return InvalidArgument("supervoxel: colour_weight must be finite and >= 0");
  if (!(c.spatial_weight >= 0.0f) || !std::isfinite(c.spatial_weight)) return InvalidArgument("supervoxel: spatial_weight must be finite and >= 0");
  if (!(c.normal_weight >= 0.0f) || !std::isfinite(c.normal_weight)) return InvalidArgument("supervoxel: normal_weight must be finite and >= 0");
  if (!(c.min_seed_support >= 0.0f) || c.min_seed_support > 4.0f) return InvalidArgument("supervoxel: min_seed_support must be in [0, 4]");
  if (c.normal_ring < 1 || c.normal_ring > 2) return InvalidArgument("supervoxel: normal_ring must be 1 or 2");
  if (!(c.owner_keep > 0.0f) || c.owner_keep > 1.0f) return InvalidArgument("supervoxel: owner_keep must be in (0, 1]");
  if (c.max_iterations < 1 || c.max_iterations > 100) return InvalidArgument("supervoxel: max_iterations must be in [1, 100]");
  if (c.min_points < 1) return InvalidArgument("supervoxel: min_points must be >= 1");
  if (!(c.max_seed_distance > 0.0f)) return InvalidArgument("supervoxel: max_seed_distance must be > 0");
  if (!(c.touch_distance >= 0.0f) || c.touch_distance > 0.2f) return InvalidArgument("supervoxel: touch_distance must be in [0, 0.2] m");
  return Status::Ok();
}

Status SupervoxelSegmenter::Init(Arena& arena, std::size_t max_points, std::size_t max_supervoxels) {
  if (max_points >= (std::size_t{1} << 30)) return InvalidArgument("supervoxel: max_points must be < 2^30");
  if (max_supervoxels == 0 || max_supervoxels > 65536) return InvalidArgument("supervoxel: max_supervoxels must be in [1, 65536]");
  max_supervoxels_ = max_supervoxels;
  words_ = (max_supervoxels + 63) / 64;
  std::size_t slots = 2;
  while (slots < 2 * max_points) slots *= 2;
  const std::size_t n = max_points;
  GW_RETURN_IF_ERROR(arena.Allocate(n, order_));
  GW_RETURN_IF_ERROR(arena.Allocate(n, order_tmp_));
  GW_RETURN_IF_ERROR(arena.Allocate(n, point_voxel_));
  // Three keys past the last voxel hold a sentinel for the neighbour pass (step 3).
  GW_RETURN_IF_ERROR(arena.Allocate(n + kKeySentinels, vkey_));
  GW_RETURN_IF_ERROR(arena.Allocate(n, vpos_));
  GW_RETURN_IF_ERROR(arena.Allocate(n, vrgb_));
  GW_RETURN_IF_ERROR(arena.Allocate(n, vnormal_));
  GW_RETURN_IF_ERROR(arena.Allocate(n + 1, nbr_start_));
  // The neighbour pass checks the capacity after each voxel and writes three entries a row
  // before it counts them: 26 + 1 of slack.
  GW_RETURN_IF_ERROR(arena.Allocate(n * kMeanNeighbours + 27, nbr_));
  nbr_capacity_ = n * kMeanNeighbours;
  GW_RETURN_IF_ERROR(arena.Allocate(n, vlabel_));
  GW_RETURN_IF_ERROR(arena.Allocate(n, vtent_));
  GW_RETURN_IF_ERROR(arena.Allocate(n, vheap_pos_));
  GW_RETURN_IF_ERROR(arena.Allocate(n, vstamp_));
  GW_RETURN_IF_ERROR(arena.Allocate(n + 1, queue_));  // + 1: the hand BFS's branch-free push
  GW_RETURN_IF_ERROR(arena.Allocate(n, heap_));
  GW_RETURN_IF_ERROR(arena.Allocate(n, vdist_));
  GW_RETURN_IF_ERROR(arena.Allocate(n, vhand_));
  GW_RETURN_IF_ERROR(arena.Allocate(n, vdone_));
  GW_RETURN_IF_ERROR(arena.Allocate(slots, slots_));
  GW_RETURN_IF_ERROR(arena.Allocate(slots, cell_slots_));
  GW_RETURN_IF_ERROR(arena.Allocate(n, cell_key_));
  GW_RETURN_IF_ERROR(arena.Allocate(n, cell_best_));
  GW_RETURN_IF_ERROR(arena.Allocate(n, cell_dist_));
  GW_RETURN_IF_ERROR(arena.Allocate(max_supervoxels, seed_));
  GW_RETURN_IF_ERROR(arena.Allocate(max_supervoxels, sv_stamp_));
  GW_RETURN_IF_ERROR(arena.Allocate(max_supervoxels, sv_queue_));
  GW_RETURN_IF_ERROR(arena.Allocate(max_supervoxels, centroid_));
  GW_RETURN_IF_ERROR(arena.Allocate(max_supervoxels, accum_));
  GW_RETURN_IF_ERROR(arena.Allocate(max_supervoxels * words_, adjacency_));
  GW_RETURN_IF_ERROR(arena.Allocate(max_supervoxels, in_object_));
  GW_RETURN_IF_ERROR(arena.Allocate(2 * max_supervoxels, touch_));
  stamp_ = 0;
  points_ = voxels_ = supervoxels_ = 0;
  return Status::Ok();
}

SupervoxelSegmenter::VoxelKey SupervoxelSegmenter::voxel_key(std::size_t i) const {
  const std::uint64_t k = vkey_[i];
  const std::uint64_t m = (std::uint64_t{1} << kAxisBits) - 1;
  return VoxelKey{static_cast<std::int32_t>(static_cast<std::int64_t>((k >> (2 * kAxisBits)) & m) - kAxisOffset),
                  static_cast<std::int32_t>(static_cast<std::int64_t>((k >> kAxisBits) & m) - kAxisOffset),
                  static_cast<std::int32_t>(static_cast<std::int64_t>(k & m) - kAxisOffset)};
}

std::uint32_t SupervoxelSegmenter::point_label(std::size_t i) const {
  if (i >= points_) return kNoLabel;
  const std::uint32_t v = point_voxel_[i];
  if (v == kEmpty || vhand_[v]) return kNoLabel;
  return vlabel_[v];
}

bool SupervoxelSegmenter::adjacent(std::uint32_t a, std::uint32_t b) const {
  if (a >= supervoxels_ || b >= supervoxels_) return false;
  return (adjacency_[a * words_ + b / 64] >> (b % 64)) & 1u;
}

void SupervoxelSegmenter::SetAdjacent(std::uint32_t a, std::uint32_t b) {
  adjacency_[a * words_ + b / 64] |= std::uint64_t{1} << (b % 64);
  adjacency_[b * words_ + a / 64] |= std::uint64_t{1} << (a % 64);
}

std::uint32_t SupervoxelSegmenter::Find(std::uint64_t key) const {
  const std::uint32_t mask = (std::uint32_t{1} << slot_bits_) - 1;
  for (std::uint32_t h = Hash(key, slot_bits_);; h = (h + 1) & mask) {
    const std::uint32_t v = slots_[h];
    if (v == kEmpty || vkey_[v] == key) return v;
  }
}

std::uint32_t SupervoxelSegmenter::FindCell(std::uint64_t key, std::uint32_t cells, bool& inserted) {
  const std::uint32_t mask = (std::uint32_t{1} << slot_bits_) - 1;
  for (std::uint32_t h = Hash(key, slot_bits_);; h = (h + 1) & mask) {
    const std::uint32_t e = cell_slots_[h];
    if (e == kEmpty) {
      cell_slots_[h] = cells;
      cell_key_[cells] = key;
      inserted = true;
      return cells;
    }
    if (cell_key_[e] == key) {
      inserted = false;
      return e;
    }
  }
}

inline float SupervoxelSegmenter::Distance2(std::uint32_t v, const Centroid& c) const {
  constexpr float kInv255Sq = 1.0f / (255.0f * 255.0f);
  const float dc2 = (vrgb_[v] - c.rgb).squaredNorm() * kInv255Sq;
  const float ds2 = (vpos_[v] - c.p).squaredNorm();
  float dn = 0.0f;
  if (vnormal_[v].squaredNorm() > 0.0f && c.n.squaredNorm() > 0.0f) dn = 1.0f - std::fabs(vnormal_[v].dot(c.n));
  return cfg_.colour_weight * dc2 + cfg_.spatial_weight * ds2 * inv_3r2_ + cfg_.normal_weight * dn * dn;
}

// Frontier entries in a binary min-heap with positions (decrease-key). The order is total:
// (D² bits, supervoxel) packed in `key` (D² >= 0, so its float bits order as integers), then the
// voxel index.
namespace {
bool EntryLess(std::uint64_t ka, std::uint32_t va, std::uint64_t kb, std::uint32_t vb) {
  return ka != kb ? ka < kb : va < vb;
}
std::uint64_t EntryKey(float d2, std::uint32_t s) {
  std::uint32_t bits;
  std::memcpy(&bits, &d2, sizeof bits);
  return (std::uint64_t{bits} << 32) | s;
}
}  // namespace

void SupervoxelSegmenter::HeapUp(std::uint32_t pos) {
  const HeapEntry e = heap_[pos];
  while (pos > 0) {
    const std::uint32_t parent = (pos - 1) / 2;
    if (!EntryLess(e.key, e.voxel, heap_[parent].key, heap_[parent].voxel)) break;
    heap_[pos] = heap_[parent];
    vheap_pos_[heap_[pos].voxel] = pos;
    pos = parent;
  }
  heap_[pos] = e;
  vheap_pos_[e.voxel] = pos;
}

void SupervoxelSegmenter::HeapPush(std::uint32_t v) {
  heap_[heap_size_] = HeapEntry{EntryKey(vdist_[v], vtent_[v]), v};
  HeapUp(static_cast<std::uint32_t>(heap_size_++));
}

std::uint32_t SupervoxelSegmenter::HeapPop() {
  const std::uint32_t top = heap_[0].voxel;
  vheap_pos_[top] = kEmpty;
  const HeapEntry last = heap_[--heap_size_];
  if (heap_size_ > 0) {
    std::uint32_t pos = 0;
    const auto n = static_cast<std::uint32_t>(heap_size_);
    for (;;) {
      std::uint32_t child = 2 * pos + 1;
      if (child >= n) break;
      if (child + 1 < n && EntryLess(heap_[child + 1].key, heap_[child + 1].voxel, heap_[child].key, heap_[child].voxel)) ++child;
      if (!EntryLess(heap_[child].key, heap_[child].voxel, last.key, last.voxel)) break;
      heap_[pos] = heap_[child];
      vheap_pos_[heap_[pos].voxel] = pos;
      pos = child;
    }
    heap_[pos] = last;
    vheap_pos_[last.voxel] = pos;
  }
  return top;
}

std::size_t SupervoxelSegmenter::Expand() {
  const std::size_t nv = voxels_;
  // Hand voxels start done: never scored, never owned (one test per neighbour below).
  std::copy_n(vhand_.begin(), nv, vdone_.begin());
  std::fill_n(vdist_.begin(), nv, INFINITY);
  std::fill_n(vtent_.begin(), nv, kNoLabel);
  std::fill_n(vheap_pos_.begin(), nv, kEmpty);
  heap_size_ = 0;
  // A seed voxel starts at D² = 0 and is never re-scored: no other supervoxel can take it.
  for (std::uint32_t s = 0; s < supervoxels_; ++s) {
    vdist_[seed_[s]] = 0.0f;
    vdone_[seed_[s]] = 2;
    vtent_[seed_[s]] = s;
    HeapPush(seed_[s]);
  }
  std::size_t changed = 0;
  while (heap_size_ > 0) {
    const std::uint32_t v = HeapPop();
    vdone_[v] = 1;
    const std::uint32_t s = vtent_[v];
    if (vlabel_[v] != s) {
      vlabel_[v] = s;
      ++changed;
    }
    const Centroid& c = centroid_[s];
    for (std::uint32_t j = nbr_start_[v]; j < nbr_start_[v + 1]; ++j) {
      const std::uint32_t u = nbr_[j];
      // D² of (u, s) is fixed within a round: when s is u's best already, it was scored.
      if (vdone_[u] != 0 || vtent_[u] == s) continue;
      float d = Distance2(u, c);
      if (vlabel_[u] == s) d *= cfg_.owner_keep;  // hysteresis against boundary oscillation
      if (d < vdist_[u] || (d == vdist_[u] && s < vtent_[u])) {
        vdist_[u] = d;
        vtent_[u] = s;
        if (vheap_pos_[u] == kEmpty) {
          HeapPush(u);
        } else {
          heap_[vheap_pos_[u]].key = EntryKey(d, s);
          HeapUp(vheap_pos_[u]);
        }
      }
    }
  }
  return changed;
}

void SupervoxelSegmenter::UpdateCentroids() {
  std::fill_n(accum_.begin(), supervoxels_, Accum{});
  for (std::uint32_t v = 0; v < voxels_; ++v) {
    const std::uint32_t s = vlabel_[v];
    if (s == kNoLabel) continue;
    Accum& a = accum_[s];
    for (int k = 0; k < 3; ++k) {
      a.p[k] += vpos_[v][k];
      a.rgb[k] += vrgb_[v][k];
      a.n[k] += vnormal_[v][k];
    }
    ++a.count;
  }
  for (std::uint32_t s = 0; s < supervoxels_; ++s) {
    const Accum& a = accum_[s];
    if (a.count == 0) continue;  // cannot happen: the seed voxel is always owned
    const double inv = 1.0 / a.count;
    Centroid& c = centroid_[s];
    c.p = Eigen::Vector3f(static_cast<float>(a.p[0] * inv), static_cast<float>(a.p[1] * inv), static_cast<float>(a.p[2] * inv));
    c.rgb = Eigen::Vector3f(static_cast<float>(a.rgb[0] * inv), static_cast<float>(a.rgb[1] * inv), static_cast<float>(a.rgb[2] * inv));
    const Eigen::Vector3f n(a.n[0], a.n[1], a.n[2]);
    const float len = n.norm();
    c.n = len > 1e-6f ? Eigen::Vector3f(n / len) : Eigen::Vector3f::Zero();
  }
  // Reseed: each supervoxel grows next round from its own voxel nearest its centroid (tie: the
  // lower voxel index). A voxel has one owner, so seeds stay distinct.
  std::fill_n(cell_dist_.begin(), supervoxels_, INFINITY);
  for (std::uint32_t v = 0; v < voxels_; ++v) {
    const std::uint32_t s = vlabel_[v];
    if (s == kNoLabel) continue;
    const float d = (vpos_[v] - centroid_[s].p).squaredNorm();
    if (d < cell_dist_[s]) {
      cell_dist_[s] = d;
      seed_[s] = v;
    }
  }
}

void SupervoxelSegmenter::SortOrder(std::span<const Point> scene, std::size_t m, const std::int64_t lo[3],
                                    const std::int64_t hi[3]) {
  const auto by_bytes = [&](const Order& a, const Order& b) {
    return std::memcmp(&scene[a.point], &scene[b.point], sizeof(Point)) < 0;
  };
  if (m < 2) return;
  // The rank packs the cell relative to the scene's box, as many bits per axis as its extent
  // needs, x above y above z: it orders as the key does. Beyond 32 bits, a comparison sort.
  int bits[3];
  for (int a = 0; a < 3; ++a) {
    bits[a] = 0;
    while ((std::int64_t{1} << bits[a]) <= hi[a] - lo[a]) ++bits[a];
  }
  if (bits[0] + bits[1] + bits[2] > 32) {
    std::sort(order_.begin(), order_.begin() + static_cast<std::ptrdiff_t>(m), [&](const Order& a, const Order& b) {
      return a.key != b.key ? a.key < b.key : by_bytes(a, b);
    });
    return;
  }
  const std::uint64_t field = (std::uint64_t{1} << kAxisBits) - 1;
  for (std::size_t j = 0; j < m; ++j) {
    const std::uint64_t k = order_[j].key;
    const auto x = static_cast<std::uint32_t>(static_cast<std::int64_t>((k >> (2 * kAxisBits)) & field) - kAxisOffset - lo[0]);
    const auto y = static_cast<std::uint32_t>(static_cast<std::int64_t>((k >> kAxisBits) & field) - kAxisOffset - lo[1]);
    const auto z = static_cast<std::uint32_t>(static_cast<std::int64_t>(k & field) - kAxisOffset - lo[2]);
    order_[j].rank = (x << (bits[1] + bits[2])) | (y << bits[2]) | z;
  }
  const std::span<Order> sorted = RadixSort(order_.first(m), order_tmp_.first(m), bits[0] + bits[1] + bits[2],
                                            [](const Order& o) { return std::uint64_t{o.rank}; });
  if (sorted.data() != order_.data()) std::copy_n(sorted.data(), m, order_.data());
  // The points of one voxel by their bytes (insertion sort: a voxel holds a few points).
  for (std::size_t j = 1; j < m; ++j) {
    if (order_[j].key != order_[j - 1].key) continue;
    const Order e = order_[j];
    std::size_t i = j;
    while (i > 0 && order_[i - 1].key == e.key && by_bytes(e, order_[i - 1])) {
      order_[i] = order_[i - 1];
      --i;
    }
    order_[i] = e;
  }
}

Status SupervoxelSegmenter::Segment(std::span<const Point> scene, const SegmentationHints& hints,
                                    Vector<Point>& object) {
  object.clear();
  points_ = voxels_ = supervoxels_ = rounds_ = dropped_seeds_ = unlabelled_ = object_supervoxels_ = touch_merged_ = 0;
  converged_ = false;
  if (scene.empty()) return Unavailable("supervoxel: no points left after table removal");
  if (scene.size() > order_.size()) {
    return ResourceExhausted("supervoxel: %zu points, capacity %zu", scene.size(), order_.size());
  }
  GW_RETURN_IF_ERROR(ValidateSupervoxelConfig(cfg_));
  const std::size_t n = scene.size();
  points_ = n;
  if (stamp_ > 0x7FFFFFFFu) {
    std::fill(vstamp_.begin(), vstamp_.end(), 0u);
    std::fill(sv_stamp_.begin(), sv_stamp_.end(), 0u);
    stamp_ = 0;
  }

  // 1. Voxel keys, points sorted by (key, bytes): the voxel order and every sum below depend on
  // the set of points only.
  const double inv_r = 1.0 / static_cast<double>(cfg_.voxel_resolution);
  std::size_t m = 0;
  std::int64_t lo[3] = {kAxisLimit, kAxisLimit, kAxisLimit}, hi[3] = {-kAxisLimit, -kAxisLimit, -kAxisLimit};
  for (std::uint32_t i = 0; i < n; ++i) {
    point_voxel_[i] = kEmpty;
    const Point& q = scene[i];
    if (q.valid == kPointInvalid || !q.p.allFinite()) continue;
    std::int64_t c[3];
    if (!CellOf(q.p, inv_r, c)) {
      points_ = 0;
      return InvalidArgument("supervoxel: point %u lies beyond 2^20 voxels of the origin", i);
    }
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], c[a]);
      hi[a] = std::max(hi[a], c[a]);
    }
    order_[m++] = Order{Pack(c), i, 0};
  }
  SortOrder(scene, m, lo, hi);
  std::size_t nv = 0;
  for (std::size_t j = 0; j < m;) {
    const std::uint64_t key = order_[j].key;
    double sp[3] = {0, 0, 0}, sc[3] = {0, 0, 0};
    std::uint8_t hand = 0;
    std::size_t k = j;
    for (; k < m && order_[k].key == key; ++k) {
      const Point& q = scene[order_[k].point];
      for (int a = 0; a < 3; ++a) sp[a] += q.p[a];
      sc[0] += q.r;
      sc[1] += q.g;
      sc[2] += q.b;
      if (q.valid == kPointHand) hand = 1;
      point_voxel_[order_[k].point] = static_cast<std::uint32_t>(nv);
    }
    const double inv = 1.0 / static_cast<double>(k - j);
    vkey_[nv] = key;
    vpos_[nv] = Eigen::Vector3f(static_cast<float>(sp[0] * inv), static_cast<float>(sp[1] * inv), static_cast<float>(sp[2] * inv));
    vrgb_[nv] = Eigen::Vector3f(static_cast<float>(sc[0] * inv), static_cast<float>(sc[1] * inv), static_cast<float>(sc[2] * inv));
    vhand_[nv] = hand;
    vlabel_[nv] = kNoLabel;
    ++nv;
    j = k;
  }
  voxels_ = nv;
  if (nv == 0) return Unavailable("supervoxel: no valid point");

  // 2. The key hash (load <= 1/2): the seed cells always; the voxels for normal_ring 2 only.
  const int ring = static_cast<int>(cfg_.normal_ring);
  slot_bits_ = 1;
  while ((std::size_t{1} << slot_bits_) < 2 * nv) ++slot_bits_;
  const std::size_t slots = std::size_t{1} << slot_bits_;
  std::fill_n(cell_slots_.begin(), slots, kEmpty);
  if (ring == 2) {
    std::fill_n(slots_.begin(), slots, kEmpty);
    const std::uint32_t mask = static_cast<std::uint32_t>(slots - 1);
    for (std::uint32_t v = 0; v < nv; ++v) {
      std::uint32_t h = Hash(vkey_[v], slot_bits_);
      while (slots_[h] != kEmpty) h = (h + 1) & mask;
      slots_[h] = v;
    }
  }

  // 3. Neighbour lists (CSR, ascending offset order) and normals. The 26-neighbours come from
  // nine cursors over the key-sorted voxels, one per (dx, dy) row: a row's three keys
  // (dz = -1, 0, 1) are consecutive integers, and as v's key grows so does every row's, so each
  // cursor only moves forward (sequential reads, no hashing; rows in ascending (dx, dy) and dz
  // ascending within a row: ascending offset order).
  std::uint32_t cursor[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
  static constexpr std::int64_t kRowOffset[9] = {Offset(-1, -1, 0), Offset(-1, 0, 0), Offset(-1, 1, 0),
                                                 Offset(0, -1, 0),  Offset(0, 0, 0),  Offset(0, 1, 0),
                                                 Offset(1, -1, 0),  Offset(1, 0, 0),  Offset(1, 1, 0)};
  // The keys are unique, so a row holds at most three voxels: the cursor's and the next two.
  // Those three are tested and written without a branch (a written entry that fails its test
  // is overwritten by the next), and the cursor takes its usual step of 0-2 voxels the same
  // way: data-dependent branches here mispredicted about twice a row, and this pass took a
  // third of Segment. The sentinel keys past the last voxel end every scan.
  std::fill_n(vkey_.begin() + static_cast<std::ptrdiff_t>(nv), kKeySentinels, ~std::uint64_t{0});
  std::uint32_t edges = 0;
  for (std::uint32_t v = 0; v < nv; ++v) {
    nbr_start_[v] = edges;
    for (int row = 0; row < 9; ++row) {
      const std::uint64_t mid = Add(vkey_[v], kRowOffset[row]);
      const std::uint64_t row_lo = mid - 1, row_hi = mid + 1;
      std::uint32_t c = cursor[row];
      c += vkey_[c] < row_lo ? 1u : 0u;
      c += vkey_[c] < row_lo ? 1u : 0u;
      while (vkey_[c] < row_lo) ++c;
      cursor[row] = c;
      const std::uint32_t in0 = vkey_[c] <= row_hi ? 1u : 0u;
      const std::uint32_t in1 = in0 & (vkey_[c + 1] <= row_hi ? 1u : 0u);
      const std::uint32_t in2 = in1 & (vkey_[c + 2] <= row_hi ? 1u : 0u);
      nbr_[edges] = c;
      edges += in0 & (c != v ? 1u : 0u);
      nbr_[edges] = c + 1;
      edges += in1 & (c + 1 != v ? 1u : 0u);
      nbr_[edges] = c + 2;
      edges += in2 & (c + 2 != v ? 1u : 0u);
    }
    if (edges > nbr_capacity_) {
      return ResourceExhausted("supervoxel: more than %zu voxel adjacencies (%zu per point)", nbr_capacity_, kMeanNeighbours);
    }
    Eigen::Vector3d s1 = Eigen::Vector3d::Zero();
    Eigen::Matrix3d s2 = Eigen::Matrix3d::Zero();
    int count = 1;  // v itself, at offset 0
    const bool object_voxel = !vhand_[v];
    auto accumulate = [&](std::uint32_t u) {
      const Eigen::Vector3d d = (vpos_[u] - vpos_[v]).cast<double>();
      s1 += d;
      s2 += d * d.transpose();
      ++count;
    };
    if (object_voxel && ring == 1) {
      for (std::uint32_t j = nbr_start_[v]; j < edges; ++j) {
        if (!vhand_[nbr_[j]]) accumulate(nbr_[j]);
      }
    }
    if (object_voxel && ring == 2) {
      for (int dx = -2; dx <= 2; ++dx)
        for (int dy = -2; dy <= 2; ++dy)
          for (int dz = -2; dz <= 2; ++dz) {
            if (dx == 0 && dy == 0 && dz == 0) continue;
            const std::uint32_t u = Find(Add(vkey_[v], Offset(dx, dy, dz)));
            if (u != kEmpty && !vhand_[u]) accumulate(u);
          }
    }
    Eigen::Vector3f normal = Eigen::Vector3f::Zero();
    if (object_voxel && count >= 3) {
      const Eigen::Vector3d mean = s1 / count;
      const Eigen::Matrix3d cov = s2 / count - mean * mean.transpose();
      normal = SmallestEigenvector3(cov).cast<float>();
      if (normal.dot(vpos_[v]) > 0.0f) normal = -normal;  // towards the camera
    }
    vnormal_[v] = normal;
  }
  nbr_start_[nv] = edges;

  // 4. Seeds: per seed cell the object voxel nearest its centre, kept when supported.
  const double inv_seed = 1.0 / static_cast<double>(cfg_.seed_resolution);
  const float rs = cfg_.seed_resolution;
  std::uint32_t cells = 0;
  for (std::uint32_t v = 0; v < nv; ++v) {
    if (vhand_[v]) continue;
    std::int64_t c[3];
    if (!CellOf(vpos_[v], inv_seed, c)) continue;  // cannot happen: the voxel grid is finer
    const Eigen::Vector3f centre((static_cast<float>(c[0]) + 0.5f) * rs, (static_cast<float>(c[1]) + 0.5f) * rs,
                                 (static_cast<float>(c[2]) + 0.5f) * rs);
    const float d2 = (vpos_[v] - centre).squaredNorm();
    bool inserted = false;
    const std::uint32_t e = FindCell(Pack(c), cells, inserted);
    if (inserted) {
      ++cells;
      cell_best_[e] = v;
      cell_dist_[e] = d2;
    } else if (d2 < cell_dist_[e]) {  // strict: on a tie the lower key (visited first) stays
      cell_best_[e] = v;
      cell_dist_[e] = d2;
    }
  }
  const float half = 0.5f * rs;
  const float half2 = half * half;
  const float required = cfg_.min_seed_support * kPi * half2 / (cfg_.voxel_resolution * cfg_.voxel_resolution);
  for (std::uint32_t e = 0; e < cells; ++e) {
    const std::uint32_t s = cell_best_[e];
    const std::uint32_t stamp = ++stamp_;
    std::size_t head = 0, tail = 0, support = 0;
    queue_[tail++] = s;
    vstamp_[s] = stamp;
    while (head < tail && static_cast<float>(support) < required) {
      const std::uint32_t v = queue_[head++];
      ++support;
      for (std::uint32_t j = nbr_start_[v]; j < nbr_start_[v + 1]; ++j) {
        const std::uint32_t u = nbr_[j];
        if (vhand_[u] || vstamp_[u] == stamp) continue;
        vstamp_[u] = stamp;
        if ((vpos_[u] - vpos_[s]).squaredNorm() <= half2) queue_[tail++] = u;
      }
    }
    if (static_cast<float>(support) < required) continue;
    if (supervoxels_ < max_supervoxels_) {
      seed_[supervoxels_++] = s;
    } else {
      ++dropped_seeds_;
    }
  }
  if (supervoxels_ == 0) return Unavailable("supervoxel: no seed with enough support (%u cells)", cells);

  // 5. Expansion rounds. Round 0 scores against each seed voxel's own features.
  inv_3r2_ = 1.0f / (3.0f * rs * rs);
  for (std::uint32_t s = 0; s < supervoxels_; ++s) {
    const std::uint32_t v = seed_[s];
    centroid_[s] = Centroid{vpos_[v], vrgb_[v], vnormal_[v]};
  }
  for (std::uint32_t round = 0; round < cfg_.max_iterations; ++round) {
    const std::size_t changed = Expand();
    ++rounds_;
    UpdateCentroids();
    if (round > 0 && changed == 0) {
      converged_ = true;
      break;
    }
  }
  for (std::uint32_t v = 0; v < nv; ++v) {
    if (!vhand_[v] && vlabel_[v] == kNoLabel) ++unlabelled_;
  }

  // 6. Supervoxel adjacency, then hand bridges.
  std::fill_n(adjacency_.begin(), supervoxels_ * words_, std::uint64_t{0});
  for (std::uint32_t v = 0; v < nv; ++v) {
    const std::uint32_t a = vlabel_[v];
    if (a == kNoLabel) continue;
    for (std::uint32_t j = nbr_start_[v]; j < nbr_start_[v + 1]; ++j) {
      const std::uint32_t u = nbr_[j];
      const std::uint32_t b = vlabel_[u];  // kNoLabel for hand voxels
      if (b != kNoLabel && b != a) SetAdjacent(a, b);
    }
  }
  if (cfg_.bridge_hand) {
    const std::uint32_t visit = ++stamp_;
    for (std::uint32_t h = 0; h < nv; ++h) {
      if (!vhand_[h] || vstamp_[h] == visit) continue;
      const std::uint32_t comp = ++stamp_;
      std::size_t head = 0, tail = 0, touched = 0;
      queue_[tail++] = h;
      vstamp_[h] = visit;
      while (head < tail) {
        const std::uint32_t v = queue_[head++];
        for (std::uint32_t j = nbr_start_[v]; j < nbr_start_[v + 1]; ++j) {
          const std::uint32_t u = nbr_[j];
          if (vhand_[u]) {
            // Half of a hand voxel's hand neighbours are queued already: pushed without a branch
            // (an entry not counted is overwritten by the next).
            const std::size_t fresh = vstamp_[u] != visit ? 1 : 0;
            vstamp_[u] = visit;
            queue_[tail] = u;
            tail += fresh;
          } else if (const std::uint32_t b = vlabel_[u]; b != kNoLabel && sv_stamp_[b] != comp) {
            sv_stamp_[b] = comp;
            sv_queue_[touched++] = b;
          }
        }
      }
      for (std::size_t i = 0; i < touched; ++i) {
        for (std::size_t j = i + 1; j < touched; ++j) SetAdjacent(sv_queue_[i], sv_queue_[j]);
      }
    }
  }

  // 7. P^O: the supervoxel at the object voxel nearest the workspace centroid, and every
  // supervoxel connected to it.
  std::uint32_t start = kEmpty;
  float best = INFINITY;
  for (std::uint32_t v = 0; v < nv; ++v) {
    if (vlabel_[v] == kNoLabel) continue;
    const float d = (vpos_[v] - hints.seed).squaredNorm();
    if (d < best) {
      best = d;
      start = v;
    }
  }
  if (start == kEmpty || !(std::sqrt(best) <= cfg_.max_seed_distance)) {
    return Unavailable("supervoxel: nearest labelled voxel is %.3f m from the hand centroid", std::sqrt(best));
  }
  // Hand-link touch sets per supervoxel.
  std::fill_n(touch_.begin(), 2 * supervoxels_, std::uint64_t{0});
  LinkTouch link;
  link.Prepare(hints, cfg_.touch_distance);
  if (link.active()) {
    for (std::uint32_t v = 0; v < nv; ++v) {
      if (vlabel_[v] != kNoLabel) link.Touch(vpos_[v], &touch_[2 * vlabel_[v]]);
    }
  }
  // Merge: BFS over adjacency; then every supervoxel sharing a touched link with the object
  // joins, and the BFS goes on from it; until neither adds one.
  std::fill_n(in_object_.begin(), supervoxels_, std::uint8_t{0});
  {
    std::size_t head = 0, tail = 0;
    const std::uint32_t s0 = vlabel_[start];
    sv_queue_[tail++] = s0;
    in_object_[s0] = 1;
    std::uint64_t mask[2] = {0, 0};
    for (;;) {
      while (head < tail) {
        const std::uint32_t a = sv_queue_[head++];
        mask[0] |= touch_[2 * a];
        mask[1] |= touch_[2 * a + 1];
        const std::uint64_t* row = &adjacency_[a * words_];
        for (std::size_t w = 0; w < words_; ++w) {
          for (std::uint64_t bits = row[w]; bits != 0; bits &= bits - 1) {
            const auto b = static_cast<std::uint32_t>(w * 64 + static_cast<std::size_t>(__builtin_ctzll(bits)));
            if (!in_object_[b]) {
              in_object_[b] = 1;
              sv_queue_[tail++] = b;
            }
          }
        }
      }
      const std::size_t before = tail;
      for (std::uint32_t b = 0; b < supervoxels_; ++b) {
        if (in_object_[b] || ((touch_[2 * b] & mask[0]) == 0 && (touch_[2 * b + 1] & mask[1]) == 0)) continue;
        in_object_[b] = 1;
        sv_queue_[tail++] = b;
      }
      if (tail == before) break;
      touch_merged_ += tail - before;
    }
    object_supervoxels_ = tail;
  }

  std::size_t members = 0;
  for (std::uint32_t i = 0; i < n; ++i) {
    const std::uint32_t v = point_voxel_[i];
    if (v == kEmpty || vhand_[v] || scene[i].valid != kPointValid) continue;
    const std::uint32_t s = vlabel_[v];
    if (s != kNoLabel && in_object_[s]) {
      ++members;
      object.push_back(scene[i]);
    }
  }
  if (members < cfg_.min_points) {
    object.clear();
    return Unavailable("supervoxel: object at the hand has %zu points (< %zu)", members, cfg_.min_points);
  }
  if (object.dropped() > 0) {
    return ResourceExhausted("supervoxel: object has %zu points, capacity %zu", members, object.capacity());
  }
  return Status::Ok();
}

}  // namespace gw
