#include "geometry/voxel_grid.h"

#include <doctest/doctest.h>

#include <cmath>
#include <cstring>
#include <map>
#include <random>
#include <tuple>
#include <vector>

#include "core/alloc_counter.h"

namespace {

// Owns the arena buffer of one VoxelGrid (sizing pass, then the real Init).
struct Grid {
  explicit Grid(std::size_t max_points) {
    gw::Arena sizing;
    REQUIRE(grid.Init(sizing, max_points).ok());
    buffer.resize(sizing.used() + gw::Arena::kSlack);
    gw::Arena arena(buffer);
    REQUIRE(grid.Init(arena, max_points).ok());
  }
  std::vector<std::byte> buffer;
  gw::VoxelGrid grid;
};

struct Accum {
  double x = 0, y = 0, z = 0;
  std::uint64_t r = 0, g = 0, b = 0, n = 0;
};

// Independent slow reference: std::map keyed by the (ix, iy, iz) tuple, over the first
// `max_points` usable points.
std::vector<std::pair<gw::Point, std::uint64_t>> Reference(const std::vector<gw::Point>& in,
                                                          float leaf, std::size_t max_points) {
  std::vector<gw::Point> used;
  for (const gw::Point& p : in) {
    if (p.valid && p.p.allFinite() && used.size() < max_points) used.push_back(p);
  }
  std::vector<std::pair<gw::Point, std::uint64_t>> result;
  if (used.empty()) return result;
  double lo[3] = {INFINITY, INFINITY, INFINITY};
  for (const gw::Point& p : used) {
    for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], double(p.p(a)));
  }
  std::map<std::tuple<std::int64_t, std::int64_t, std::int64_t>, Accum> voxels;
  for (const gw::Point& p : used) {
    std::int64_t idx[3];
    for (int a = 0; a < 3; ++a) {
      idx[a] = static_cast<std::int64_t>(std::floor((double(p.p(a)) - lo[a]) / double(leaf)));
    }
    Accum& acc = voxels[{idx[0], idx[1], idx[2]}];
    acc.x += p.p.x();
    acc.y += p.p.y();
    acc.z += p.p.z();
    acc.r += p.r;
    acc.g += p.g;
    acc.b += p.b;
    ++acc.n;
  }
  for (const auto& [key, acc] : voxels) {
    gw::Point o;
    const double n = double(acc.n);
    o.p = Eigen::Vector3f(float(acc.x / n), float(acc.y / n), float(acc.z / n));
    o.r = std::uint8_t((acc.r + acc.n / 2) / acc.n);
    o.g = std::uint8_t((acc.g + acc.n / 2) / acc.n);
    o.b = std::uint8_t((acc.b + acc.n / 2) / acc.n);
    o.valid = 1;
    result.push_back({o, acc.n});
  }
  return result;
}

std::vector<gw::Point> RandomCloud(std::mt19937& rng, std::size_t n, float extent,
                                   float invalid_fraction) {
  std::uniform_real_distribution<float> u(-0.5f * extent, 0.5f * extent);
  std::uniform_real_distribution<float> f01(0.0f, 1.0f);
  std::uniform_int_distribution<int> c(0, 255);
  std::vector<gw::Point> cloud(n);
  for (gw::Point& p : cloud) {
    p.p = Eigen::Vector3f(u(rng) + 1.0f, u(rng), u(rng) + 2.0f);
    p.r = std::uint8_t(c(rng));
    p.g = std::uint8_t(c(rng));
    p.b = std::uint8_t(c(rng));
    p.valid = f01(rng) < invalid_fraction ? 0 : 1;
  }
  return cloud;
}

void CheckSame(const gw::Vector<gw::Point>& out,
               const std::vector<std::pair<gw::Point, std::uint64_t>>& ref, std::size_t count) {
  REQUIRE(out.size() == count);
  for (std::size_t i = 0; i < count; ++i) {
    // Bit-exact: same formula, same summation order (input order within a voxel).
    CHECK(out[i].p.x() == ref[i].first.p.x());
    CHECK(out[i].p.y() == ref[i].first.p.y());
    CHECK(out[i].p.z() == ref[i].first.p.z());
    CHECK(out[i].r == ref[i].first.r);
    CHECK(out[i].g == ref[i].first.g);
    CHECK(out[i].b == ref[i].first.b);
    CHECK(out[i].valid == 1);
  }
}

}  // namespace

TEST_CASE("VoxelGrid hand-computed voxels") {
  Grid g(16);
  // leaf 1 m, min corner (0,0,0): voxels (0,0,0) holds two points, (1,0,0) one, (0,0,2) one.
  std::vector<gw::Point> in(5);
  auto set = [&](int i, float x, float y, float z, std::uint8_t r) {
    in[i].p = Eigen::Vector3f(x, y, z);
    in[i].r = r;
    in[i].valid = 1;
  };
  set(0, 0.0f, 0.0f, 0.0f, 10);
  set(1, 0.5f, 0.5f, 0.5f, 21);  // mean r = 15.5 -> rounds to 16
  set(2, 1.5f, 0.25f, 0.25f, 7);
  set(3, 0.25f, 0.75f, 2.5f, 3);
  set(4, 100.0f, 100.0f, 100.0f, 99);
  in[4].valid = 0;  // ignored, does not enlarge the box
  gw::FixedVector<gw::Point, 8> out;
  REQUIRE(g.grid.Filter(in, 1.0f, out).ok());
  REQUIRE(out.size() == 3);
  // Ascending (ix, iy, iz): (0,0,0), (0,0,2), (1,0,0).
  CHECK(out[0].p.isApprox(Eigen::Vector3f(0.25f, 0.25f, 0.25f)));
  CHECK(out[0].r == 16);
  CHECK(out[1].p.isApprox(Eigen::Vector3f(0.25f, 0.75f, 2.5f)));
  CHECK(out[2].p.isApprox(Eigen::Vector3f(1.5f, 0.25f, 0.25f)));
  CHECK(g.grid.dropped() == 0);
}

TEST_CASE("VoxelGrid matches a std::map reference on random clouds") {
  std::mt19937 rng(42);
  struct Case {
    std::size_t n;
    float extent, leaf, invalid;
  };
  const Case cases[] = {
      {2000, 0.3f, 0.01f, 0.2f},
      {5000, 0.3f, 0.05f, 0.0f},
      {3000, 1.0f, 0.003f, 0.5f},
      // 0.5 mm over 5 m: 10^4 cells per axis, 10^12 voxels (a 32-bit index overflows).
      {20000, 5.0f, 0.0005f, 0.1f},
      {100, 0.01f, 1.0f, 0.0f},  // everything in one voxel
  };
  for (const Case& c : cases) {
    CAPTURE(c.leaf);
    std::vector<gw::Point> in = RandomCloud(rng, c.n, c.extent, c.invalid);
    if (c.extent == 5.0f) {
      // Make sure the 5 m extent is really there on every axis, and add dense clusters so
      // 0.5 mm voxels with several points exist.
      in[0].p = Eigen::Vector3f(-1.5f, -2.5f, -0.5f);
      in[1].p = Eigen::Vector3f(3.5f, 2.5f, 4.5f);
      in[0].valid = in[1].valid = 1;
      std::normal_distribution<float> tiny(0.0f, 0.0003f);
      for (std::size_t i = 2; i < 2000; ++i) {
        in[i].p = Eigen::Vector3f(0.1f + tiny(rng), 0.2f + tiny(rng), 0.3f + tiny(rng));
      }
    }
    Grid g(c.n);
    std::vector<gw::Point> storage(c.n);
    gw::SpanVector<gw::Point> out(storage);
    REQUIRE(g.grid.Filter(in, c.leaf, out).ok());
    const auto ref = Reference(in, c.leaf, c.n);
    CheckSame(out, ref, ref.size());
    CHECK(g.grid.dropped() == 0);
    if (c.extent == 5.0f) {
      std::uint64_t max_count = 0;
      for (const auto& r : ref) max_count = std::max(max_count, r.second);
      CHECK(max_count > 3);  // the cluster produced shared voxels
      CHECK(ref.size() > 10000);
    }
    if (c.leaf == 1.0f) CHECK(out.size() == 1);
  }
}

TEST_CASE("VoxelGrid matches the reference when the axes need very different key widths") {
  // Keys pack ix, iy, iz in as many bits as each axis needs: flat, thin and lopsided clouds give
  // widths of 0..21 bits per axis and key lengths that do not end on a byte.
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  const Eigen::Vector3f extents[] = {{0.3f, 0.3f, 0.0f},   {0.0f, 0.0f, 0.5f},  {1.0f, 0.001f, 0.05f},
                                     {0.002f, 0.7f, 0.2f}, {1000.0f, 0.0f, 0.0f}, {0.0f, 0.0f, 0.0f}};
  const float leaves[] = {0.003f, 0.0005f, 0.002f, 0.001f, 0.0005f, 0.01f};
  for (int c = 0; c < 6; ++c) {
    CAPTURE(c);
    std::vector<gw::Point> in(4000);
    for (gw::Point& p : in) {
      p.p = Eigen::Vector3f(u(rng) * extents[c].x() - 0.2f, u(rng) * extents[c].y() + 0.1f, u(rng) * extents[c].z() + 1.0f);
      p.r = static_cast<std::uint8_t>(rng());
      p.valid = 1;
    }
    Grid g(in.size());
    std::vector<gw::Point> storage(in.size());
    gw::SpanVector<gw::Point> out(storage);
    REQUIRE(g.grid.Filter(in, leaves[c], out).ok());
    const auto ref = Reference(in, leaves[c], in.size());
    CheckSame(out, ref, ref.size());
  }
}

TEST_CASE("VoxelGrid capacity: excess inputs and a full output are reported") {
  std::mt19937 rng(3);
  std::vector<gw::Point> in = RandomCloud(rng, 3000, 0.2f, 0.3f);
  std::size_t n_valid = 0;
  for (const auto& p : in) n_valid += p.valid;
  const std::size_t cap = 1000;
  REQUIRE(n_valid > cap);

  SUBCASE("more valid inputs than max_points") {
    Grid g(cap);
    std::vector<gw::Point> storage(cap);
    gw::SpanVector<gw::Point> out(storage);
    const gw::Status s = g.grid.Filter(in, 0.01f, out);
    CHECK(s.code() == gw::StatusCode::kResourceExhausted);
    CHECK(g.grid.dropped() == n_valid - cap);
    const auto ref = Reference(in, 0.01f, cap);  // the first `cap` valid points
    CheckSame(out, ref, ref.size());
  }
  SUBCASE("output full") {
    Grid g(3000);
    gw::FixedVector<gw::Point, 50> out;
    const gw::Status s = g.grid.Filter(in, 0.01f, out);
    CHECK(s.code() == gw::StatusCode::kResourceExhausted);
    const auto ref = Reference(in, 0.01f, 3000);
    REQUIRE(ref.size() > 50);
    CheckSame(out, ref, 50);
    std::uint64_t lost = 0;
    for (std::size_t i = 50; i < ref.size(); ++i) lost += ref[i].second;
    CHECK(g.grid.dropped() == lost);
    CHECK(out.dropped() == ref.size() - 50);
    // The next call with enough room succeeds and resets the counters.
    std::vector<gw::Point> storage(3000);
    gw::SpanVector<gw::Point> big(storage);
    CHECK(g.grid.Filter(in, 0.01f, big).ok());
    CHECK(g.grid.dropped() == 0);
    CHECK(big.size() == ref.size());
  }
}

TEST_CASE("VoxelGrid rejects invalid arguments") {
  Grid g(100);
  std::vector<gw::Point> in(4);
  for (int i = 0; i < 4; ++i) {
    in[i].p = Eigen::Vector3f(float(i), 0.0f, 1.0f);
    in[i].valid = 1;
  }
  gw::FixedVector<gw::Point, 100> out;
  for (float leaf : {0.0f, -0.01f, NAN, INFINITY}) {
    CHECK(g.grid.Filter(in, leaf, out).code() == gw::StatusCode::kInvalidArgument);
    CHECK(out.empty());
  }
  // 3 m / 1 um = 3e6 cells > 2^21.
  const gw::Status s = g.grid.Filter(in, 1e-6f, out);
  CHECK(s.code() == gw::StatusCode::kInvalidArgument);
  CHECK(std::strstr(s.message(), "2^21") != nullptr);
  // Just below the limit works: 3 m / (3 m / (2^21 - 2)) cells.
  CHECK(g.grid.Filter(in, 3.0f / float((1 << 21) - 4), out).ok());
  CHECK(out.size() == 4);
  // Non-finite points are ignored rather than poisoning the box.
  in[2].p.x() = NAN;
  CHECK(g.grid.Filter(in, 0.5f, out).ok());
  CHECK(out.size() == 3);
  // No usable point: OK and empty.
  for (auto& p : in) p.valid = 0;
  CHECK(g.grid.Filter(in, 0.5f, out).ok());
  CHECK(out.empty());
  gw::VoxelGrid uninit;
  CHECK(uninit.Filter(in, 0.5f, out).code() == gw::StatusCode::kFailedPrecondition);
}

TEST_CASE("VoxelGrid steady state allocates nothing") {
  std::mt19937 rng(11);
  std::vector<gw::Point> in = RandomCloud(rng, 20000, 1.0f, 0.2f);
  Grid g(20000);
  std::vector<gw::Point> storage(20000);
  gw::SpanVector<gw::Point> out(storage);
  REQUIRE(g.grid.Filter(in, 0.01f, out).ok());
  Eigen::internal::set_is_malloc_allowed(false);
  gw::alloc::Scope s;
  bool ok = true;
  for (int i = 0; i < 3; ++i) ok = ok && g.grid.Filter(in, 0.004f, out).ok();
  const auto allocations = s.allocations();
  Eigen::internal::set_is_malloc_allowed(true);
  CHECK(ok);
  CHECK(allocations == 0);
  CHECK(out.size() > 1000);
}
