#include "perception/hand_crop.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>

namespace gw {

namespace {

// Pixels per chunk of a row span: the neighbourhood minima and maxima of a chunk live on the stack.
constexpr int kChunk = 256;

// lo[i] / hi[i]: minimum / maximum of the 3x3 block centred on column i + 1 of the middle of the
// three rows starting at `top` (row stride w), for i < n <= kChunk. Every pixel read is in the
// image: the caller passes interior chunks only.
void NeighbourhoodMinMax(const std::uint16_t* top, int w, int n, std::uint16_t* lo,
                         std::uint16_t* hi) {
  std::uint16_t col_lo[kChunk + 2], col_hi[kChunk + 2];
  const std::uint16_t* a = top - 1;
  const std::uint16_t* b = a + w;
  const std::uint16_t* c = b + w;
  // Values, not std::min's references: GCC would select addresses and not vectorise.
  auto min = [](std::uint16_t x, std::uint16_t y) { return x < y ? x : y; };
  auto max = [](std::uint16_t x, std::uint16_t y) { return x < y ? y : x; };
  for (int i = 0; i < n + 2; ++i) {
    const std::uint16_t x = a[i], y = b[i], z = c[i];
    col_lo[i] = min(x, min(y, z));
    col_hi[i] = max(x, max(y, z));
  }
  for (int i = 0; i < n; ++i) {
    const std::uint16_t x = col_lo[i], y = col_lo[i + 1], z = col_lo[i + 2];
    const std::uint16_t xh = col_hi[i], yh = col_hi[i + 1], zh = col_hi[i + 2];
    lo[i] = min(x, min(y, z));
    hi[i] = max(xh, max(yh, zh));
  }
}

// Pixel classes of the first pass over a chunk. The top bit marks the pixels that go on to the
// per-pixel tests: kExact (the exact sphere and cut tests decide: near the sphere's surface or
// the plane) and kInside (surely inside the sphere and surely not below the cut: only the
// veil test is left).
constexpr std::uint8_t kNoReading = 1, kOutside = 2, kBelow = 3, kExact = 0x80, kInside = 0x81;
static_assert(kInside == kExact + 1, "the first pass adds the surely-inside bit to kExact");
// The scan for those reads 8 classes as one little-endian word (lowest address = lowest byte).
static_assert(std::endian::native == std::endian::little);

// What the first pass needs to know about the frame (see ClassifyChunk).
struct ChunkTest {
  int raw_lo, raw_hi;         // readings in [raw_lo, raw_hi]
  float inv_scale, cx, ifx;   // z = raw * inv_scale, x = (u - cx) * z * ifx
  float vc_row, ify;          // y = vc_row * z * ify
  Eigen::Vector3f centre;
  float outside_d2, inside_d2;  // |p - centre|^2 above: surely outside; below: surely inside
  Eigen::Vector3f normal;   // the cut plane (zero without a cut)
  float d;
  float below_max, above_min;  // n.p + d at most: surely cut; above: surely not (surely inside)
};

struct ChunkCounts {
  std::uint32_t no_reading = 0, outside = 0, below = 0;
};

// Classes of the pixels u = c0 .. c0 + n - 1 of `row` into cls[0, n), in one branch-free pass the
// compiler vectorises. The reading test is the exact one (integers). The point p is computed as
// the exact test computes it (products only, so the same bits however the compiler contracts);
// |p - c|^2 and n.p + d are evaluated here in whatever order the vector code uses, and only
// decide a pixel when they are on one side of the exact test's threshold with a margin far
// above any evaluation's rounding error (those are within ~10 ulp of |c|^2 + r^2, resp. of
// |n|_1 (|x| + |y| + z) + |d| <= |n|_1 sqrt(3) (|c| + r) + |d| inside the sphere; the margins
// are 1e-4 of that). The plane is only judged for points surely inside the sphere.
ChunkCounts ClassifyChunk(const std::uint16_t* row, int c0, int n, const ChunkTest& t, std::uint8_t* cls) {
  // Locals, not loads through `t`: the class stores (bytes) may alias anything.
  const int raw_lo = t.raw_lo;
  const auto raw_range = static_cast<unsigned>(t.raw_hi - t.raw_lo);
  const float inv_scale = t.inv_scale, cx = t.cx, ifx = t.ifx, vy = t.vc_row, ify = t.ify;
  const float ccx = t.centre.x(), ccy = t.centre.y(), ccz = t.centre.z();
  const float outside_d2 = t.outside_d2, inside_d2 = t.inside_d2;
  const float nx = t.normal.x(), ny = t.normal.y(), nz = t.normal.z(), d = t.d;
  const float below_max = t.below_max, above_min = t.above_min;
  int no_reading = 0, outside = 0, below = 0;
  for (int i = 0; i < n; ++i) {
    const int iraw = row[c0 + i];
    const float z = static_cast<float>(iraw) * inv_scale;
    const float x = (static_cast<float>(c0 + i) - cx) * z * ifx;
    const float y = vy * z * ify;
    const float dx = x - ccx, dy = y - ccy, dz = z - ccz;
    const float d2 = dx * dx + dy * dy + dz * dz;
    const float plane = nx * x + ny * y + nz * z + d;
    const int r = static_cast<unsigned>(iraw - raw_lo) <= raw_range ? 1 : 0;
    const int o = r & (d2 > outside_d2 ? 1 : 0);
    const int in = r & (d2 < inside_d2 ? 1 : 0);  // excludes o
    const int b = in & (plane <= below_max ? 1 : 0);
    const int a = in & (plane > above_min ? 1 : 0);  // excludes b
    // Arithmetic, not selects (those kept GCC from vectorising): r, o, b, a are 0 or 1 and o, b,
    // a exclude each other, so this is kNoReading, kOutside, kBelow, kInside or kExact.
    cls[i] = static_cast<std::uint8_t>((1 - r) * kNoReading + o * kOutside + b * kBelow + (r - o - b) * kExact + a);
    no_reading += 1 - r;
    outside += o;
    below += b;
  }
  ChunkCounts counts;
  counts.no_reading = static_cast<std::uint32_t>(no_reading);
  counts.outside = static_cast<std::uint32_t>(outside);
  counts.below = static_cast<std::uint32_t>(below);
  return counts;
}

}  // namespace

Status ValidateCropConfig(const CropConfig& c) {
  if (c.border_px < 0 || c.border_px > 100) return InvalidArgument("crop: border_px %d not in [0,100]", c.border_px);
  if (!(c.veil_abs > 0.0f) || !(c.veil_rel >= 0.0f)) return InvalidArgument("crop: veil thresholds must be > 0");
  if (!(c.min_z >= 0.0f) || !(c.max_z > c.min_z)) return InvalidArgument("crop: need 0 <= min_z < max_z");
  return Status::Ok();
}

Status ExtractHandCrop(std::span<const std::uint16_t> depth, std::span<const std::uint8_t> rgb,
                       const Intrinsics& k, float depth_scale, const Workspace& ws,
                       const CropConfig& cfg, Vector<Point>& out, CropStats* stats,
                       const CutPlane* cut) {
  const int w = k.width, h = k.height;
  const std::size_t n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  if (depth.size() != n) return InvalidArgument("crop: depth has %zu pixels, intrinsics say %dx%d", depth.size(), w, h);
  if (!rgb.empty() && rgb.size() != 3 * n) return InvalidArgument("crop: rgb has %zu bytes, want %zu", rgb.size(), 3 * n);
  if (!(depth_scale > 0.0f)) return InvalidArgument("crop: depth_scale must be > 0");
  if (!(k.fx > 0.0f) || !(k.fy > 0.0f)) return InvalidArgument("crop: focal lengths must be > 0");
  if (!(ws.radius > 0.0f) || !ws.centre.allFinite()) return InvalidArgument("crop: empty workspace");
  GW_RETURN_IF_ERROR(ValidateCropConfig(cfg));

  CropStats s;
  out.clear();
  // Bounding rectangle of the sphere's projection. For a sphere in front of the camera the
  // projection of its axis-aligned bounding box corners (nearest face) contains it.
  const Eigen::Vector3f& c = ws.centre;
  const float r = ws.radius;
  const float z_near = c.z() - r;
  int u0 = 0, u1 = w - 1, v0 = 0, v1 = h - 1;
  if (c.z() + r <= 0.0f) return Unavailable("crop: workspace is behind the camera");
  if (z_near > 1e-3f) {
    const float xs[2] = {c.x() - r, c.x() + r};
    const float ys[2] = {c.y() - r, c.y() + r};
    float umin = INFINITY, umax = -INFINITY, vmin = INFINITY, vmax = -INFINITY;
    for (float x : xs) {
      for (float zz : {z_near, c.z() + r}) {
        const float u = k.fx * x / zz + k.cx;
        umin = std::min(umin, u);
        umax = std::max(umax, u);
      }
    }
    for (float y : ys) {
      for (float zz : {z_near, c.z() + r}) {
        const float v = k.fy * y / zz + k.cy;
        vmin = std::min(vmin, v);
        vmax = std::max(vmax, v);
      }
    }
    u0 = std::max(0, static_cast<int>(std::floor(umin)));
    u1 = std::min(w - 1, static_cast<int>(std::ceil(umax)));
    v0 = std::max(0, static_cast<int>(std::floor(vmin)));
    v1 = std::min(h - 1, static_cast<int>(std::ceil(vmax)));
  }
  const int b = cfg.border_px;
  const int iu0 = std::max(u0, b), iu1 = std::min(u1, w - 1 - b);
  const int iv0 = std::max(v0, b), iv1 = std::min(v1, h - 1 - b);
  if (iu0 > iu1 || iv0 > iv1) return Unavailable("crop: workspace sphere is outside the image");
  // Border pixels inside the rectangle are counted as edge drops.
  s.visited = static_cast<std::uint32_t>((u1 - u0 + 1) * (v1 - v0 + 1));
  s.edge = s.visited - static_cast<std::uint32_t>((iu1 - iu0 + 1) * (iv1 - iv0 + 1));

  const float inv_scale = 1.0f / depth_scale;
  const float raw_min = cfg.min_z * depth_scale, raw_max = cfg.max_z * depth_scale;
  // The reading test in integers: a raw value is an integer, so raw >= raw_min iff
  // raw >= ceil(raw_min) and raw <= raw_max iff raw <= floor(raw_max) (a NaN bound rejects
  // nothing, as the float comparisons it replaces).
  int raw_lo = 1, raw_hi = 65535;
  if (raw_min > 1.0f) raw_lo = raw_min > 65535.0f ? 65536 : static_cast<int>(std::ceil(raw_min));
  if (raw_max < 65535.0f) raw_hi = raw_max < 0.0f ? -1 : static_cast<int>(std::floor(raw_max));
  if (raw_hi < raw_lo) raw_lo = raw_hi = 65536;  // no reading is in range
  const float r2 = r * r;
  const float ifx = 1.0f / k.fx, ify = 1.0f / k.fy;
  const std::uint16_t* const d0 = depth.data();
  // Shadow rim and veil test (general form, any pixel): a neighbour without reading, or one whose
  // depth differs from raw by more than jump. Raw values and their differences are exact in
  // float, so |n - raw| > jump_raw iff |n - raw| > floor(jump_raw) in integers.
  auto is_edge = [&](int u, int v, int raw, int jump) {
    for (int dv = -1; dv <= 1; ++dv) {
      const int vv = v + dv;
      if (vv < 0 || vv >= h) continue;
      const std::uint16_t* nrow = d0 + static_cast<std::size_t>(vv) * w;
      for (int du = -1; du <= 1; ++du) {
        const int uu = u + du;
        if (uu < 0 || uu >= w || (du == 0 && dv == 0)) continue;
        const int nraw = nrow[uu];
        if (nraw == 0 || nraw - raw > jump || raw - nraw > jump) return true;
      }
    }
    return false;
  };
  // Per row, only the pixels whose viewing ray meets the sphere: with d = (x, y_n, 1) and
  // K = |c|² − r² > 0 (camera outside the sphere) the ray meets it iff (d·c)² >= |d|² K, a
  // quadratic A x² + B x + C >= 0 in x = (u − cx)/fx. It skips ~3/4 of the bounding rectangle.
  const float K = c.squaredNorm() - r2;
  ChunkTest test;
  test.raw_lo = raw_lo;
  test.raw_hi = raw_hi;
  test.inv_scale = inv_scale;
  test.cx = k.cx;
  test.ifx = ifx;
  test.vc_row = 0.0f;
  test.ify = ify;
  test.centre = c;
  const float band = 1e-4f * (r2 + c.squaredNorm());
  test.outside_d2 = r2 + band;
  test.inside_d2 = r2 - band;
  if (cut != nullptr) {
    test.normal = cut->plane.normal;
    test.d = cut->plane.d;
    const float inside_l1 = 1.7321f * (c.norm() + r) * 1.001f;  // |x| + |y| + |z| inside the sphere
    const float margin = 1e-4f * (test.normal.cwiseAbs().sum() * inside_l1 + std::fabs(test.d));
    test.below_max = cut->offset - margin;
    test.above_min = cut->offset + margin;
  } else {  // nothing is cut: n.p + d = 0 is always "above"
    test.normal = Eigen::Vector3f::Zero();
    test.d = 0.0f;
    test.below_max = -INFINITY;
    test.above_min = -INFINITY;
  }
  for (int v = iv0; v <= iv1; ++v) {
    const std::uint16_t* row = d0 + static_cast<std::size_t>(v) * w;
    int ua = iu0, ub = iu1;
    const float yn = (static_cast<float>(v) - k.cy) * ify;
    const float A = c.x() * c.x() - K;
    if (K > 0.0f && A < 0.0f) {
      const float e = yn * c.y() + c.z();
      const float B = 2.0f * c.x() * e;
      const float C = e * e - (yn * yn + 1.0f) * K;
      const float disc = B * B - 4.0f * A * C;
      if (disc < 0.0f) {
        s.outside += static_cast<std::uint32_t>(iu1 - iu0 + 1);
        continue;
      }
      const float sq = std::sqrt(disc);
      const float x0 = (-B + sq) / (2.0f * A), x1 = (-B - sq) / (2.0f * A);  // A < 0: x0 <= x1
      ua = std::max(iu0, static_cast<int>(std::floor(x0 * k.fx + k.cx)) - 1);
      ub = std::min(iu1, static_cast<int>(std::ceil(x1 * k.fx + k.cx)) + 1);
      if (ua > ub) {
        s.outside += static_cast<std::uint32_t>(iu1 - iu0 + 1);
        continue;
      }
      s.outside += static_cast<std::uint32_t>((ua - iu0) + (iu1 - ub));
    }
    const float vc = static_cast<float>(v) - k.cy;
    test.vc_row = vc;
    const bool rows_inside = v > 0 && v < h - 1;
    for (int c0 = ua; c0 <= ub; c0 += kChunk) {
      const int c1 = std::min(ub, c0 + kChunk - 1);
      const int len = c1 - c0 + 1;
      // First pass: most pixels (no reading, far outside the sphere, the tracked table) are
      // decided and counted here; the others go through the exact test below.
      std::uint8_t cls[kChunk + 8];
      const ChunkCounts counts = ClassifyChunk(row, c0, len, test, cls);
      s.no_reading += counts.no_reading;
      s.outside += counts.outside;
      s.below_plane += counts.below;
      std::memset(cls + len, kNoReading, 8);  // a tail the word scan skips
      // Interior chunk: the 3x3 minimum and maximum around each pixel, in two passes the
      // compiler vectorises. A reading is never 0 and never differs from itself, so the centre
      // may be included: some neighbour is 0 or more than jump away iff lo == 0,
      // hi - raw > jump or raw - lo > jump.
      const bool fast = rows_inside && c0 > 0 && c1 < w - 1;
      std::uint16_t lo3[kChunk], hi3[kChunk];
      if (fast) NeighbourhoodMinMax(row - w + c0, w, len, lo3, hi3);
      for (int i0 = 0; i0 < len; i0 += 8) {
        // The kExact / kInside bytes of the next 8 classes (their top bits).
        std::uint64_t word;
        std::memcpy(&word, cls + i0, 8);
        std::uint64_t todo = word & 0x8080808080808080ull;
        while (todo != 0) {
          const int i = i0 + std::countr_zero(todo) / 8;
          todo &= todo - 1;
          const int u = c0 + i;
          const int iraw = row[u];
          const float raw = static_cast<float>(iraw);
          const float z = raw * inv_scale;
          const Eigen::Vector3f p((static_cast<float>(u) - k.cx) * z * ifx, vc * z * ify, z);
          if (cls[i] == kExact) {
            if ((p - c).squaredNorm() > r2) {
              ++s.outside;
              continue;
            }
            if (cut != nullptr && cut->plane.normal.dot(p) + cut->plane.d <= cut->offset) {
              ++s.below_plane;
              continue;
            }
          }
          // jump_raw >= 0 (veil_abs > 0, depth_scale > 0); no difference of readings exceeds 65535.
          const float jump_raw = std::max(cfg.veil_abs, cfg.veil_rel * z) * depth_scale;
          const int jump = jump_raw < 65536.0f ? static_cast<int>(jump_raw) : 65536;
          bool edge;
          if (fast) {
            const int lo = lo3[i], hi = hi3[i];
            edge = lo == 0 || hi - iraw > jump || iraw - lo > jump;
          } else {
            edge = is_edge(u, v, iraw, jump);
          }
          if (edge) {
            ++s.edge;
            continue;
          }
          Point pt;
          pt.p = p;
          if (!rgb.empty()) {
            const std::size_t j = 3 * (static_cast<std::size_t>(v) * w + static_cast<std::size_t>(u));
            pt.r = rgb[j];
            pt.g = rgb[j + 1];
            pt.b = rgb[j + 2];
          }
          pt.valid = 1;
          ++s.kept;
          if (!out.push_back(pt)) ++s.dropped;
        }
      }
    }
  }
  if (stats != nullptr) *stats = s;
  if (s.dropped > 0) {
    return ResourceExhausted("crop: %u points did not fit (capacity %zu)", s.dropped, out.capacity());
  }
  return Status::Ok();
}

}  // namespace gw
