#include "geometry/radius_search.h"

#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <utility>
#include <vector>

#include "core/alloc_counter.h"
#include "testing/arena_init.h"

namespace {

struct Index {
  explicit Index(std::size_t max_points) {
    gw::testing::InitInArena(buffer, [&](gw::Arena& a) { return search.Init(a, max_points); });
  }
  std::vector<std::byte> buffer;
  gw::RadiusSearch search;
};

using Hits = std::vector<std::pair<std::uint32_t, float>>;

Hits BruteForce(const std::vector<gw::Point>& pts, const Eigen::Vector3f& q, float r) {
  Hits hits;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (!pts[i].valid || !pts[i].p.allFinite()) continue;
    const float d2 = (pts[i].p - q).squaredNorm();
    if (d2 <= r * r) hits.push_back({std::uint32_t(i), d2});
  }
  return hits;
}

Hits Query(const gw::RadiusSearch& s, const Eigen::Vector3f& q, float r) {
  Hits hits;
  s.ForEachNeighbor(q, r, [&](std::uint32_t i, float d2) { hits.push_back({i, d2}); });
  std::sort(hits.begin(), hits.end());
  return hits;
}

std::vector<gw::Point> RandomCloud(std::mt19937& rng, std::size_t n, float half) {
  std::uniform_real_distribution<float> u(-half, half);
  std::uniform_real_distribution<float> f01(0.0f, 1.0f);
  std::vector<gw::Point> cloud(n);
  for (gw::Point& p : cloud) {
    p.p = Eigen::Vector3f(u(rng), u(rng), u(rng) + 1.0f);
    p.valid = f01(rng) < 0.1f ? 0 : 1;
  }
  return cloud;
}

}  // namespace

TEST_CASE("RadiusSearch equals brute force for several r/cell ratios") {
  std::mt19937 rng(5);
  std::vector<gw::Point> cloud = RandomCloud(rng, 4000, 0.1f);
  // A few exact duplicates and a NaN point (never indexed).
  cloud[10].p = cloud[11].p;
  cloud[10].valid = cloud[11].valid = 1;
  cloud[12].p.x() = NAN;
  cloud[12].valid = 1;
  Index idx(4000);
  const float cell = 0.01f;
  REQUIRE(idx.search.Build(cloud, cell).ok());
  CHECK(idx.search.size() == cloud.size());
  std::uniform_real_distribution<float> u(-0.12f, 0.12f);
  std::size_t total = 0;
  for (float ratio : {0.25f, 0.5f, 1.0f, 1.7f, 3.0f, 6.5f}) {
    CAPTURE(ratio);
    const float r = ratio * cell;
    for (int k = 0; k < 60; ++k) {
      // Half the queries on cloud points, half anywhere (also just outside the cloud).
      const Eigen::Vector3f q =
          k % 2 == 0 ? cloud[(k * 37) % 4000].p : Eigen::Vector3f(u(rng), u(rng), u(rng) + 1.0f);
      if (!q.allFinite()) continue;
      const Hits got = Query(idx.search, q, r);
      const Hits want = BruteForce(cloud, q, r);
      CHECK(got == want);
      total += want.size();
    }
  }
  CHECK(total > 1000);  // the comparison saw real neighbourhoods
  // Queries exactly on a cell boundary with r = 0 find the point itself.
  std::vector<gw::Point> grid_pts(3);
  grid_pts[0].p = Eigen::Vector3f(0.02f, 0.03f, 0.5f);
  grid_pts[1].p = Eigen::Vector3f(0.02f, 0.03f, 0.5f);
  grid_pts[2].p = Eigen::Vector3f(-0.01f, 0.0f, 0.0f);
  for (auto& p : grid_pts) p.valid = 1;
  REQUIRE(idx.search.Build(grid_pts, cell).ok());
  CHECK(Query(idx.search, grid_pts[0].p, 0.0f).size() == 2);
  CHECK(Query(idx.search, grid_pts[2].p, 0.0f).size() == 1);
  CHECK(Query(idx.search, Eigen::Vector3f::Zero(), 0.01f).size() == 1);
  CHECK(Query(idx.search, Eigen::Vector3f::Zero(), 10.0f).size() == 3);
  CHECK(Query(idx.search, Eigen::Vector3f::Zero(), -1.0f).empty());
  CHECK(Query(idx.search, Eigen::Vector3f::Zero(), NAN).empty());
  CHECK(Query(idx.search, Eigen::Vector3f(NAN, 0, 0), 1.0f).empty());
}

TEST_CASE("RadiusSearch with a tiny table: colliding cells are each visited once") {
  // max_points 64 -> 128 buckets; a query of r = 8 cells visits 17^3 = 4913 cells, so many
  // cells of the same ring share a bucket. Each point must still come out exactly once.
  std::mt19937 rng(9);
  std::vector<gw::Point> cloud = RandomCloud(rng, 64, 0.05f);
  Index idx(64);
  REQUIRE(idx.search.Build(cloud, 0.005f).ok());
  for (int k = 0; k < 64; ++k) {
    const Eigen::Vector3f q = cloud[k].p;
    for (float r : {0.005f, 0.02f, 0.04f, 0.2f}) {
      CHECK(Query(idx.search, q, r) == BruteForce(cloud, q, r));
    }
  }
}

// Neighbours in the documented order: by cell (z, y, x outer to inner), then by index.
Hits InCellOrder(const std::vector<gw::Point>& pts, const Eigen::Vector3f& q, float r, float cell) {
  Hits hits = BruteForce(pts, q, r);
  auto key = [&](std::uint32_t i) {
    std::array<std::int64_t, 4> k{};
    for (int a = 0; a < 3; ++a) {
      k[2 - a] = static_cast<std::int64_t>(std::floor(static_cast<double>(pts[i].p(a)) / static_cast<double>(cell)));
    }
    k[3] = i;
    return k;
  };
  std::sort(hits.begin(), hits.end(), [&](const auto& x, const auto& y) { return key(x.first) < key(y.first); });
  return hits;
}

Hits Unsorted(const gw::RadiusSearch& s, const Eigen::Vector3f& q, float r) {
  Hits hits;
  s.ForEachNeighbor(q, r, [&](std::uint32_t i, float d2) { hits.push_back({i, d2}); });
  return hits;
}

TEST_CASE("RadiusSearch: dense and hashed cell numbering report the same points in the same order") {
  std::mt19937 rng(21);
  std::vector<gw::Point> cloud = RandomCloud(rng, 3000, 0.08f);
  const float cell = 0.006f;
  Index idx(12000);  // a table of 32768 cells
  REQUIRE(idx.search.Build(cloud, cell).ok());
  CHECK(idx.search.dense());  // 28^3 cells for 2700 points
  // The same cloud plus two far points: the occupied box has ~10^9 cells, so they are hashed.
  std::vector<gw::Point> wide = cloud;
  wide.push_back(cloud[0]);
  wide.back().p = Eigen::Vector3f(-3.0f, -3.0f, 0.5f);
  wide.push_back(cloud[0]);
  wide.back().p = Eigen::Vector3f(3.0f, 3.0f, 4.0f);
  Index hashed(4000);
  REQUIRE(hashed.search.Build(wide, cell).ok());
  CHECK(!hashed.search.dense());
  std::size_t total = 0;
  for (int k = 0; k < 200; ++k) {
    const Eigen::Vector3f q = cloud[static_cast<std::size_t>(k * 13) % cloud.size()].p;
    if (!q.allFinite()) continue;
    for (float r : {0.003f, 0.006f, 0.011f, 0.025f}) {
      const Hits want = InCellOrder(cloud, q, r, cell);
      CHECK(Unsorted(idx.search, q, r) == want);
      CHECK(Unsorted(hashed.search, q, r) == want);
      total += want.size();
    }
  }
  CHECK(total > 5000);
}

TEST_CASE("RadiusSearch: Build(..., only) indexes the points with that valid value only") {
  std::mt19937 rng(4);
  std::vector<gw::Point> cloud = RandomCloud(rng, 2000, 0.05f);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (cloud[i].valid != 0 && i % 3 == 0) cloud[i].valid = 2;  // e.g. the hand's points
  }
  std::vector<gw::Point> ones = cloud;
  for (gw::Point& p : ones) {
    if (p.valid != 1) p.valid = 0;
  }
  Index idx(2000);
  REQUIRE(idx.search.Build(cloud, 0.005f, 1).ok());
  std::size_t n_ones = 0;
  for (const gw::Point& p : ones) n_ones += p.valid == 1;
  CHECK(idx.search.indexed() == n_ones);
  CHECK(idx.search.size() == cloud.size());
  for (int k = 0; k < 100; ++k) {
    const Eigen::Vector3f q = cloud[static_cast<std::size_t>(k * 17)].p;
    CHECK(Unsorted(idx.search, q, 0.008f) == InCellOrder(ones, q, 0.008f, 0.005f));
  }
}

TEST_CASE("RadiusSearch errors") {
  Index idx(10);
  std::vector<gw::Point> cloud(11);
  for (auto& p : cloud) p.valid = 1;
  CHECK(idx.search.Build(cloud, 0.01f).code() == gw::StatusCode::kResourceExhausted);
  CHECK(idx.search.size() == 0);
  cloud.resize(10);
  for (float c : {0.0f, -1.0f, NAN, INFINITY}) {
    CHECK(idx.search.Build(cloud, c).code() == gw::StatusCode::kInvalidArgument);
  }
  cloud[3].p.x() = 1e6f;  // 1e6 m / 1e-4 m = 1e10 cells > 2^30
  CHECK(idx.search.Build(cloud, 1e-4f).code() == gw::StatusCode::kInvalidArgument);
  CHECK(idx.search.size() == 0);
  int calls = 0;
  idx.search.ForEachNeighbor(Eigen::Vector3f::Zero(), 1.0f, [&](std::uint32_t, float) { ++calls; });
  CHECK(calls == 0);
  gw::RadiusSearch uninit;
  CHECK(uninit.Build(cloud, 0.01f).code() == gw::StatusCode::kFailedPrecondition);
  // Empty input is fine.
  CHECK(idx.search.Build({}, 0.01f).ok());
  CHECK(idx.search.indexed() == 0);
}

TEST_CASE("RadiusSearch steady state allocates nothing") {
  std::mt19937 rng(1);
  std::vector<gw::Point> cloud = RandomCloud(rng, 5000, 0.1f);
  Index idx(5000);
  REQUIRE(idx.search.Build(cloud, 0.01f).ok());
  Eigen::internal::set_is_malloc_allowed(false);
  gw::alloc::Scope s;
  bool ok = true;
  std::size_t found = 0;
  for (int k = 0; k < 3; ++k) {
    ok = ok && idx.search.Build(cloud, 0.01f).ok();
    for (int i = 0; i < 100; ++i) {
      idx.search.ForEachNeighbor(cloud[i].p, 0.015f, [&](std::uint32_t, float) { ++found; });
    }
  }
  const auto allocations = s.allocations();
  Eigen::internal::set_is_malloc_allowed(true);
  CHECK(ok);
  CHECK(allocations == 0);
  CHECK(found > 100);
}
