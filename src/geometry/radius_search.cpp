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

Status RadiusSearch::Build(std::span<const Point> points, float cell) {
  points_ = {};
  n_indexed_ = 0;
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

  // The bucket table in use is sized for this cloud (>= 2 buckets per point, power of two),
  // so Build costs O(points), not O(capacity).
  std::size_t table = 16;
  while (table < 2 * points.size()) table <<= 1;
  table = std::min(table, start_.size() - 1);
  mask_ = static_cast<std::uint32_t>(table - 1);
  const std::span<std::uint32_t> start = start_.first(table + 1);

  // Pass 1: cell of every point, bucket counts in start[b + 1], occupied cell box.
  for (std::uint32_t& s : start) s = 0;
  std::int32_t cmin[3] = {std::numeric_limits<std::int32_t>::max(),
                          std::numeric_limits<std::int32_t>::max(),
                          std::numeric_limits<std::int32_t>::max()};
  std::int32_t cmax[3] = {std::numeric_limits<std::int32_t>::min(),
                          std::numeric_limits<std::int32_t>::min(),
                          std::numeric_limits<std::int32_t>::min()};
  std::size_t n = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!Indexable(points[i])) {
      hash_[i] = kNotIndexed;
      continue;
    }
    std::int32_t c[3];
    for (int a = 0; a < 3; ++a) {
      const double v = std::floor(static_cast<double>(points[i].p(a)) * inv_cell_);
      if (!(std::abs(v) < kMaxCell)) {
        return InvalidArgument("RadiusSearch: point %zu at %g m is beyond 2^30 cells of %g m", i,
                               static_cast<double>(points[i].p(a)), static_cast<double>(cell));
      }
      c[a] = static_cast<std::int32_t>(v);
      cmin[a] = c[a] < cmin[a] ? c[a] : cmin[a];
      cmax[a] = c[a] > cmax[a] ? c[a] : cmax[a];
    }
    const std::uint32_t b = Bucket(c[0], c[1], c[2]);
    hash_[i] = b;
    ++start[b + 1];
    ++n;
  }
  for (std::size_t b = 1; b < start.size(); ++b) start[b] += start[b - 1];

  // Pass 2: scatter, using start_[b] as the write cursor of bucket b (it ends at the begin of
  // bucket b + 1), then shift the offsets back by one bucket.
  for (std::size_t i = 0; i < points.size(); ++i) {
    const std::uint32_t b = hash_[i];
    if (b == kNotIndexed) continue;
    Slot& s = slots_[start[b]++];
    s.cx = static_cast<std::int32_t>(std::floor(static_cast<double>(points[i].p.x()) * inv_cell_));
    s.cy = static_cast<std::int32_t>(std::floor(static_cast<double>(points[i].p.y()) * inv_cell_));
    s.cz = static_cast<std::int32_t>(std::floor(static_cast<double>(points[i].p.z()) * inv_cell_));
    s.index = static_cast<std::uint32_t>(i);
    s.p = points[i].p;
  }
  for (std::size_t b = start.size() - 1; b > 0; --b) start[b] = start[b - 1];
  start[0] = 0;

  for (int a = 0; a < 3; ++a) {
    cmin_[a] = cmin[a];
    cmax_[a] = cmax[a];
  }
  points_ = points;
  n_indexed_ = n;
  return Status::Ok();
}

}  // namespace gw
