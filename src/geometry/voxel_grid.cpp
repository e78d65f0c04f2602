#include "geometry/voxel_grid.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

#include "geometry/radix_sort.h"

namespace gw {

namespace {

bool Usable(const Point& p) { return p.valid != 0 && p.p.allFinite(); }

std::uint8_t MeanChannel(std::uint64_t sum, std::uint64_t n) {
  return static_cast<std::uint8_t>((sum + n / 2) / n);
}

}  // namespace

Status VoxelGrid::Init(Arena& arena, std::size_t max_points) {
  if (max_points >= std::numeric_limits<std::uint32_t>::max()) {
    return InvalidArgument("VoxelGrid: max_points %zu does not fit 32-bit indices", max_points);
  }
  auto e = arena.Allocate<Entry>(max_points);
  if (!e.ok()) return e.status();
  auto s = arena.Allocate<Entry>(max_points);
  if (!s.ok()) return s.status();
  entries_ = *e;
  scratch_ = *s;
  max_points_ = max_points;
  initialized_ = true;
  return Status::Ok();
}


Status VoxelGrid::Filter(std::span<const Point> in, float leaf, Vector<Point>& out) {
  out.clear();
  dropped_ = 0;
  if (!initialized_) return FailedPrecondition("VoxelGrid: Filter before Init");
  if (!std::isfinite(leaf) || leaf <= 0.0f) {
    return InvalidArgument("VoxelGrid: leaf must be finite and > 0, got %g",
                           static_cast<double>(leaf));
  }

  if (in.size() >= std::numeric_limits<std::uint32_t>::max()) {
    return InvalidArgument("VoxelGrid: %zu input points do not fit 32-bit indices", in.size());
  }

  // Bounding box of the first max_points usable points, whose indices go to entries_.
  std::size_t n = 0;
  std::size_t excess = 0;
  // The box in scalars: as Eigen vectors it lived on the stack (one load and store per
  // coordinate and point). Coordinates are finite, so only a +0/-0 choice could differ, and the
  // keys and cell counts do not see it.
  constexpr float kInf = std::numeric_limits<float>::infinity();
  float lo_x = kInf, lo_y = kInf, lo_z = kInf, hi_x = -kInf, hi_y = -kInf, hi_z = -kInf;
  Entry* const entries = entries_.data();
  const std::size_t cap = max_points_;
  for (std::size_t i = 0; i < in.size(); ++i) {
    if (!Usable(in[i])) continue;
    if (n == cap) {
      ++excess;
      continue;
    }
    const float x = in[i].p.x(), y = in[i].p.y(), z = in[i].p.z();
    lo_x = x < lo_x ? x : lo_x;
    lo_y = y < lo_y ? y : lo_y;
    lo_z = z < lo_z ? z : lo_z;
    hi_x = x > hi_x ? x : hi_x;
    hi_y = y > hi_y ? y : hi_y;
    hi_z = z > hi_z ? z : hi_z;
    entries[n].index = static_cast<std::uint32_t>(i);
    ++n;
  }
  const Eigen::Vector3f lo(lo_x, lo_y, lo_z), hi(hi_x, hi_y, hi_z);
  if (n == 0) {
    dropped_ = excess;
    if (excess != 0) {
      return ResourceExhausted("VoxelGrid: capacity 0, %zu points dropped", excess);
    }
    return Status::Ok();
  }

  const double dleaf = static_cast<double>(leaf);
  int bits[3];
  for (int a = 0; a < 3; ++a) {
    const double cells =
        std::floor((static_cast<double>(hi(a)) - static_cast<double>(lo(a))) / dleaf);
    if (cells >= static_cast<double>(kMaxCellsPerAxis)) {
      return InvalidArgument(
          "VoxelGrid: extent/leaf > 2^21 on axis %d (extent %g m, leaf %g m): leaf too small", a,
          static_cast<double>(hi(a) - lo(a)), dleaf);
    }
    // Rounding is monotonic, so no point's voxel index exceeds `cells`: this many bits hold it.
    bits[a] = static_cast<int>(std::bit_width(static_cast<std::uint64_t>(cells)));
  }

  // Key = ix, iy, iz side by side in just the bits they need: the same order as the 21-bit
  // fields of the class comment, in fewer radix passes.
  const int shift_y = bits[2], shift_x = bits[1] + bits[2];
  const double lx = lo.x(), ly = lo.y(), lz = lo.z();
  for (std::size_t m = 0; m < n; ++m) {
    const Point& p = in[entries_[m].index];
    const auto ix = static_cast<std::uint64_t>(std::floor((double{p.p.x()} - lx) / dleaf));
    const auto iy = static_cast<std::uint64_t>(std::floor((double{p.p.y()} - ly) / dleaf));
    const auto iz = static_cast<std::uint64_t>(std::floor((double{p.p.z()} - lz) / dleaf));
    entries_[m].key = (ix << shift_x) | (iy << shift_y) | iz;
  }
  const std::size_t m = n;

  const std::span<Entry> sorted = RadixSort(entries_.first(m), scratch_.first(m), shift_x + bits[0],
                                            [](const Entry& e) { return e.key; });
  std::size_t lost = 0;  // points in voxels that did not fit `out`
  std::size_t i = 0;
  while (i < m) {
    const std::uint64_t key = sorted[i].key;
    double sx = 0, sy = 0, sz = 0;
    std::uint64_t sr = 0, sg = 0, sb = 0;
    std::size_t j = i;
    for (; j < m && sorted[j].key == key; ++j) {
      const Point& p = in[sorted[j].index];
      sx += p.p.x();
      sy += p.p.y();
      sz += p.p.z();
      sr += p.r;
      sg += p.g;
      sb += p.b;
    }
    const std::size_t count = j - i;
    Point* o = out.emplace_back();
    if (o == nullptr) {
      lost += count;
    } else {
      const auto dn = static_cast<double>(count);
      o->p = Eigen::Vector3f(static_cast<float>(sx / dn), static_cast<float>(sy / dn),
                             static_cast<float>(sz / dn));
      o->r = MeanChannel(sr, count);
      o->g = MeanChannel(sg, count);
      o->b = MeanChannel(sb, count);
      o->valid = 1;
    }
    i = j;
  }

  dropped_ = excess + lost;
  if (excess != 0 || lost != 0) {
    return ResourceExhausted(
        "VoxelGrid: %zu points dropped (%zu over max_points %zu, %zu in %zu voxels over out "
        "capacity %zu)",
        dropped_, excess, max_points_, lost, out.dropped(), out.capacity());
  }
  return Status::Ok();
}

}  // namespace gw
