#include "geometry/radius_search.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace gw {

namespace {

constexpr double kMaxCell = 1073741824.0;  // 2^30
constexpr std::uint32_t kNotIndexed = std::numeric_limits<std::uint32_t>::max();

bool Indexable(const Point& p) { return p.valid != 0 && p.p.allFinite(); }

}  // namespace

Status RadiusSearch::Init(Arena& arena, std::size_t max_points) {
  if (max_points >= (std::size_t{1} << 31)) {
    return InvalidArgument("RadiusSearch: max_points %zu too large (< 2^31)", max_points);
  }
  std::size_t table = 1;
  while (table < 2 * max_points) table <<= 1;
  auto start = arena.Allocate<std::uint32_t>(table + 1);
  if (!start.ok()) return start.status();
  auto slots = arena.Allocate<Slot>(max_points);
  if (!slots.ok()) return slots.status();
  auto hash = arena.Allocate<std::uint32_t>(max_points);
  if (!hash.ok()) return hash.status();
  start_ = *start;
  slots_ = *slots;
  hash_ = *hash;
  max_points_ = max_points;
  mask_ = static_cast<std::uint32_t>(table - 1);
  points_ = {};
  n_indexed_ = 0;
  initialized_ = true;
  return Status::Ok();
}

Status RadiusSearch::Build(std::span<const Point> points, float cell, std::uint8_t only) {
  points_ = {};
  n_indexed_ = 0;
  dense_ = false;
  if (!initialized_) return FailedPrecondition("RadiusSearch: Build before Init");
  if (!std::isfinite(cell) || cell <= 0.0f) {
    return InvalidArgument("RadiusSearch: cell must be finite and > 0, got %g",
                           static_cast<double>(cell));
  }
  if (points.size() > max_points_) {
    return ResourceExhausted("RadiusSearch: %zu points, capacity %zu (%zu dropped)",
                             points.size(), max_points_, points.size() - max_points_);
  }
  inv_cell_ = 1.0 / static_cast<double>(cell);
  cell_ = cell;
  const double inv_cell = inv_cell_;
  auto cell_of = [inv_cell](float v) {
    return static_cast<std::int32_t>(std::floor(static_cast<double>(v) * inv_cell));
  };

  // Pass 1: which points are indexed (hash_[i] != kNotIndexed), the occupied cell box.
  std::int32_t cmin[3] = {std::numeric_limits<std::int32_t>::max(),
                          std::numeric_limits<std::int32_t>::max(),
                          std::numeric_limits<std::int32_t>::max()};
  std::int32_t cmax[3] = {std::numeric_limits<std::int32_t>::min(),
                          std::numeric_limits<std::int32_t>::min(),
                          std::numeric_limits<std::int32_t>::min()};
  std::size_t n = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!Indexable(points[i]) || (only != 0 && points[i].valid != only)) {
      hash_[i] = kNotIndexed;
      continue;
    }
    for (int a = 0; a < 3; ++a) {
      const double v = std::floor(static_cast<double>(points[i].p(a)) * inv_cell);
      if (!(std::abs(v) < kMaxCell)) {
        return InvalidArgument("RadiusSearch: point %zu at %g m is beyond 2^30 cells of %g m", i,
                               static_cast<double>(points[i].p(a)), static_cast<double>(cell));
      }
      const auto c = static_cast<std::int32_t>(v);
      cmin[a] = c < cmin[a] ? c : cmin[a];
      cmax[a] = c > cmax[a] ? c : cmax[a];
    }
    hash_[i] = 0;
    ++n;
  }

  // Dense numbering when the occupied box is small enough (see the class comment), else the
  // bucket table in use, sized for this cloud (>= 2 buckets per point, power of two). Either
  // way Build costs O(points), not O(capacity).
  const std::size_t capacity = start_.size() - 1;
  std::size_t table = 0;
  if (n > 0) {
    const auto nx = static_cast<std::uint64_t>(static_cast<std::int64_t>(cmax[0]) - cmin[0] + 1);
    const auto ny = static_cast<std::uint64_t>(static_cast<std::int64_t>(cmax[1]) - cmin[1] + 1);
    const auto nz = static_cast<std::uint64_t>(static_cast<std::int64_t>(cmax[2]) - cmin[2] + 1);
    const std::uint64_t limit = std::min<std::uint64_t>(capacity, kDenseCellsPerPoint * n + kDenseMinCells);
    if (nx <= limit && ny <= limit / nx && nz <= limit / (nx * ny)) {
      dense_ = true;
      table = static_cast<std::size_t>(nx * ny * nz);
      nx_ = static_cast<std::uint32_t>(nx);
      nxy_ = static_cast<std::uint32_t>(nx * ny);
    }
  }
  if (!dense_) {
    table = 16;
    while (table < 2 * n) table <<= 1;
    table = std::min(table, capacity);
    mask_ = static_cast<std::uint32_t>(table - 1);
  }
  const std::span<std::uint32_t> start = start_.first(table + 1);
  for (int a = 0; a < 3; ++a) {
    cmin_[a] = cmin[a];
    cmax_[a] = cmax[a];
  }

  // Pass 2: the cell number / bucket of every indexed point, counts in start[b + 1].
  std::fill(start.begin(), start.end(), 0u);
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (hash_[i] == kNotIndexed) continue;
    const Eigen::Vector3f& p = points[i].p;
    const std::int32_t cx = cell_of(p.x()), cy = cell_of(p.y()), cz = cell_of(p.z());
    const std::uint32_t b =
        dense_ ? static_cast<std::uint32_t>(cz - cmin[2]) * nxy_ +
                     static_cast<std::uint32_t>(cy - cmin[1]) * nx_ + static_cast<std::uint32_t>(cx - cmin[0])
               : Bucket(cx, cy, cz);
    hash_[i] = b;
    ++start[b + 1];
  }
  for (std::size_t b = 1; b < start.size(); ++b) start[b] += start[b - 1];

  // Pass 3: scatter, using start[b] as the write cursor of bucket b (it ends at the begin of
  // bucket b + 1), then shift the offsets back by one bucket.
  for (std::size_t i = 0; i < points.size(); ++i) {
    const std::uint32_t b = hash_[i];
    if (b == kNotIndexed) continue;
    Slot& s = slots_[start[b]++];
    if (!dense_) {
      s.cx = cell_of(points[i].p.x());
      s.cy = cell_of(points[i].p.y());
      s.cz = cell_of(points[i].p.z());
    }
    s.index = static_cast<std::uint32_t>(i);
    s.p = points[i].p;
  }
  for (std::size_t b = start.size() - 1; b > 0; --b) start[b] = start[b - 1];
  start[0] = 0;

  points_ = points;
  n_indexed_ = n;
  return Status::Ok();
}

}  // namespace gw
