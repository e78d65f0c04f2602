#include "grasp/deformation_detector.h"

#include <doctest/doctest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "core/alloc_counter.h"
#include "grasp/deformation_fsm.h"

namespace gw {
namespace {

using Vec = std::vector<float>;

// A normalised Gaussian bump over `bins` bins.
Vec Bump(int bins, float centre, float width) {
  Vec v(bins);
  double s = 0.0;
  for (int b = 0; b < bins; ++b) {
    v[b] = std::exp(-0.5f * ((b - centre) / width) * ((b - centre) / width));
    s += v[b];
  }
  for (float& x : v) x = static_cast<float>(x / s);
  return v;
}

Vec Noisy(const Vec& base, float sigma, std::mt19937& rng) {
  std::normal_distribution<float> n(0.0f, sigma);
  Vec v = base;
  for (float& x : v) x += n(rng);
  return v;
}

// Independent slow references of the DM (even-grid start, levels at (offset + L)·δ), of the
// pooled K-phase distance and of the per-bin median.
std::vector<bool> RefDm(const Vec& x, const DeltaConfig& c, float offset) {
  const double d = c.delta;
  const double o = double(offset) * d;
  const double s0 = o + 2 * d * std::round((x[0] - o) / (2 * d));
  std::vector<bool> bits;
  long level = 0;
  for (std::size_t k = 0; k < (x.size() - 1) * c.alpha + 1; ++k) {
    const std::size_t i = k / c.alpha, r = k % c.alpha;
    double v = x[i];
    if (r != 0) v += (double(r) * (1.0 / c.alpha)) * (double(x[i + 1]) - v);
    const bool b = v >= s0 + double(level) * d;
    bits.push_back(b);
    level += b ? 1 : -1;
  }
  return bits;
}

int RefHamming(const Vec& a, const Vec& b, const DeltaConfig& c, int phases) {
  int h = 0;
  for (int k = 0; k < phases; ++k) {
    float offset = 0.5f + (float(k) + 0.5f) / float(phases) - 0.5f;  // centred on 1/2
    if (offset < 0.0f) offset += 1.0f;
    if (offset >= 1.0f) offset -= 1.0f;
    const auto x = RefDm(a, c, offset), y = RefDm(b, c, offset);
    for (std::size_t i = 0; i < x.size(); ++i) h += x[i] != y[i];
  }
  return h;
}

Vec RefMedian(const std::vector<Vec>& frames) {
  Vec out(frames[0].size());
  for (std::size_t b = 0; b < out.size(); ++b) {
    std::vector<float> v;
    for (const Vec& f : frames) v.push_back(f[b]);
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    out[b] = n % 2 == 1 ? v[n / 2] : 0.5f * (v[n / 2 - 1] + v[n / 2]);
  }
  return out;
}

DeformationDetector Make(const DetectorConfig& c = {}, const DeltaConfig& dm = {}) {
  DeformationDetector d;
  REQUIRE(d.Configure(c, dm).ok());
  return d;
}

TEST_CASE("config validation") {
  DeformationDetector d;
  DetectorConfig c;
  CHECK(ValidateDetectorConfig(c, DeltaConfig{}).ok());
  c.smoothing = 4;  // even
  CHECK(d.Configure(c, DeltaConfig{}).code() == StatusCode::kInvalidArgument);
  c = {};
  c.smoothing = 17;
  CHECK(d.Configure(c, DeltaConfig{}).code() == StatusCode::kInvalidArgument);
  c = {};
  c.reference_frames = 3;  // needs >= smoothing + 1 = 4
  CHECK(d.Configure(c, DeltaConfig{}).code() == StatusCode::kInvalidArgument);
  c.reference_frames = kMaxReferenceFrames + 1;
  CHECK(d.Configure(c, DeltaConfig{}).code() == StatusCode::kInvalidArgument);
  c = {};
  c.sigma_k = -1.0f;
  CHECK(d.Configure(c, DeltaConfig{}).code() == StatusCode::kInvalidArgument);
  c = {};
  c.min_threshold = 1.0f;
  CHECK(d.Configure(c, DeltaConfig{}).code() == StatusCode::kInvalidArgument);
  c = {};
  c.phases = 0;
  CHECK(d.Configure(c, DeltaConfig{}).code() == StatusCode::kInvalidArgument);
  c.phases = kMaxPhases + 1;
  CHECK(d.Configure(c, DeltaConfig{}).code() == StatusCode::kInvalidArgument);
  DeltaConfig dm;
  dm.start = StaircaseStart::kFirstSample;  // phases need the even grid
  CHECK(d.Configure(DetectorConfig{}, dm).code() == StatusCode::kInvalidArgument);
  c.phases = 1;
  CHECK(d.Configure(c, dm).ok());
  REQUIRE(d.Configure(DetectorConfig{}, DeltaConfig{}).ok());
  dm = {};
  dm.delta = 0.0f;
  CHECK(d.Configure(DetectorConfig{}, dm).code() == StatusCode::kInvalidArgument);
  CHECK(d.config().smoothing == DetectorConfig{}.smoothing);  // unchanged
}

TEST_CASE("calibration: R frames without output, reference = their mean, then detection") {
  DetectorConfig c;
  c.reference_frames = 6;
  DeformationDetector d = Make(c);
  std::mt19937 rng(1);
  const Vec base = Bump(32, 10.0f, 3.0f);
  std::vector<Vec> frames;
  for (int t = 0; t < 6; ++t) {
    frames.push_back(Noisy(base, 0.002f, rng));
    const Result<DetectorOutput> r = d.Update(frames.back());
    REQUIRE(r.ok());
    CHECK_FALSE(r->calibrated);
    CHECK_FALSE(r->pulse);
    CHECK(d.calibrated() == (t == 5));
  }
  REQUIRE(d.reference().size() == 32);
  for (int b = 0; b < 32; ++b) {
    double s = 0.0;
    for (const Vec& f : frames) s += f[b];
    CHECK(d.reference()[b] == static_cast<float>(s / 6));
  }
  CHECK(d.threshold() >= c.min_threshold);
  CHECK(d.threshold() ==
        doctest::Approx(std::max(c.min_threshold, d.noise_mean() + c.sigma_k * d.noise_std())));
  const Result<DetectorOutput> r = d.Update(Noisy(base, 0.002f, rng));
  REQUIRE(r.ok());
  CHECK(r->calibrated);
  CHECK(r->total_bits == 4 * 249);  // 32 bins, alpha 8, 4 phases
  CHECK(r->threshold == d.threshold());
  REQUIRE(d.Reset().ok());
  CHECK_FALSE(d.calibrated());
  CHECK(d.reference().empty());
}

TEST_CASE("reference tracking: the reference is the mean of the last R frames until switched off") {
  DetectorConfig c;
  c.reference_frames = 6;
  DeformationDetector d = Make(c);
  std::mt19937 rng(5);
  std::vector<Vec> frames;
  // A slow drift of the bump (the view changing) during and after calibration.
  auto frame = [&](int t) { return Noisy(Bump(32, 8.0f + 0.1f * t, 3.0f), 0.001f, rng); };
  for (int t = 0; t < 6; ++t) {
    frames.push_back(frame(t));
    REQUIRE(d.Update(frames.back()).ok());
  }
  d.set_reference_tracking(true);
  CHECK(d.reference_tracking());
  for (int t = 6; t < 40; ++t) {
    const Vec before(d.reference().begin(), d.reference().end());
    frames.push_back(frame(t));
    const Result<DetectorOutput> r = d.Update(frames.back());
    REQUIRE(r.ok());
    // The output compares against the reference BEFORE this frame joined it.
    const std::vector<Vec> win(frames.end() - 3, frames.end());
    CHECK(r->differing_bits == RefHamming(RefMedian(win), before, DeltaConfig{}, 4));
    // Now the reference is the mean of the last 6 raw frames.
    for (int b = 0; b < 32; ++b) {
      double m = 0.0;
      for (int i = 0; i < 6; ++i) m += frames[frames.size() - 1 - i][b];
      CHECK(d.reference()[b] == doctest::Approx(m / 6).epsilon(1e-5));
    }
  }
  // Switched off: frozen.
  d.set_reference_tracking(false);
  const Vec frozen(d.reference().begin(), d.reference().end());
  for (int t = 40; t < 50; ++t) REQUIRE(d.Update(frame(t)).ok());
  CHECK(Vec(d.reference().begin(), d.reference().end()) == frozen);
  REQUIRE(d.Reset().ok());
  CHECK_FALSE(d.reference_tracking());
}

TEST_CASE("tracking the view keeps a slow drift from pulsing; a frozen reference pulses") {
  DetectorConfig c;
  DeltaConfig dm;
  dm.delta = 0.01f;  // a step matched to this test's per-bin noise (0.001) and drift
  DeformationDetector track = Make(c, dm), frozen = Make(c, dm);
  std::mt19937 rng(6);
  const Vec still = Bump(32, 8.0f, 3.0f);
  for (int t = 0; t < 20; ++t) {
    const Vec f = Noisy(still, 0.001f, rng);
    REQUIRE(track.Update(f).ok());
    REQUIRE(frozen.Update(f).ok());
  }
  track.set_reference_tracking(true);
  int pulses_track = 0, pulses_frozen = 0;
  for (int t = 0; t < 100; ++t) {
    const Vec f = Noisy(Bump(32, 8.0f + 0.003f * t, 3.0f), 0.001f, rng);  // 0.3 bins in 100 frames
    const Result<DetectorOutput> a = track.Update(f), b = frozen.Update(f);
    REQUIRE(a.ok());
    REQUIRE(b.ok());
    pulses_track += a->pulse;
    pulses_frozen += b->pulse;
  }
  CHECK(pulses_track <= 10);  // the lag of an R-frame mean, near the noise threshold
  CHECK(pulses_frozen >= 60);
}

TEST_CASE("calibration statistics equal a leave-one-out reference computation (w = 1)") {
  DetectorConfig c;
  c.reference_frames = 8;
  c.smoothing = 1;
  c.min_threshold = 0.0f;
  const DeltaConfig dm{};
  DeformationDetector d = Make(c, dm);
  std::mt19937 rng(5);
  const Vec base = Bump(32, 9.0f, 2.5f);
  std::vector<Vec> frames;
  for (int t = 0; t < 8; ++t) {
    frames.push_back(Noisy(base, 0.004f, rng));
    REQUIRE(d.Update(frames.back()).ok());
  }
  REQUIRE(d.calibrated());
  Vec mean(32);
  for (int b = 0; b < 32; ++b) {
    double s = 0.0;
    for (const Vec& f : frames) s += f[b];
    mean[b] = static_cast<float>(s / 8);
  }
  std::vector<double> dist;
  for (int j = 0; j < 8; ++j) {
    Vec loo(32);
    for (int b = 0; b < 32; ++b) {
      loo[b] = static_cast<float>((double(mean[b]) * 8 - frames[j][b]) / 7);
    }
    dist.push_back(RefHamming(frames[j], loo, dm, 4) / (4 * 249.0));
  }
  double mu = 0.0, var = 0.0;
  for (double x : dist) mu += x / 8;
  for (double x : dist) var += (x - mu) * (x - mu) / 7;
  CHECK(mu > 0.0);  // the noise is visible
  CHECK(d.noise_mean() == doctest::Approx(mu).epsilon(1e-5));
  CHECK(d.noise_std() == doctest::Approx(std::sqrt(var)).epsilon(1e-4));
  CHECK(d.threshold() == doctest::Approx(mu + 4.0 * std::sqrt(var)).epsilon(1e-4));
}

TEST_CASE("level equals an independent median + DM + XOR computation (SetReference path)") {
  for (int w : {1, 3, 5}) {
    DetectorConfig c;
    c.smoothing = w;
    DeltaConfig dm;
    dm.alpha = 3;
    DeformationDetector d = Make(c, dm);
    std::mt19937 rng(17 + w);
    const Vec ref = Bump(24, 8.0f, 3.0f);
    REQUIRE(d.SetReference(ref, 0.15f).ok());
    CHECK(d.calibrated());
    std::vector<Vec> seen;
    for (int t = 0; t < 30; ++t) {
      const Vec f = Noisy(Bump(24, 8.0f + 0.2f * t, 3.0f), 0.003f, rng);
      seen.push_back(f);
      const Result<DetectorOutput> r = d.Update(f);
      REQUIRE(r.ok());
      const std::size_t n = std::min<std::size_t>(seen.size(), w);
      const std::vector<Vec> window(seen.end() - static_cast<long>(n), seen.end());
      const int h = RefHamming(RefMedian(window), ref, dm, 4);
      CHECK(r->differing_bits == h);
      CHECK(r->total_bits == 4 * 70);
      CHECK(r->level == doctest::Approx(h / 280.0));
      CHECK(r->pulse == (r->level > 0.15f));
    }
  }
  DeformationDetector d = Make();
  const Vec ref = Bump(32, 10.0f, 3.0f);
  REQUIRE(d.SetReference(ref, 0.1f).ok());
  const Result<DetectorOutput> r = d.Update(ref);
  REQUIRE(r.ok());
  CHECK(r->differing_bits == 0);
  CHECK_FALSE(r->pulse);
}

TEST_CASE("identical signature + small seeded noise: no pulse over 200 frames") {
  DeformationDetector d = Make();
  std::mt19937 rng(123);
  const Vec base = Bump(32, 10.0f, 3.0f);
  int frames = 0;
  float max_level = 0.0f;
  for (int t = 0; t < 220; ++t) {  // 20 calibration frames + 200
    const Result<DetectorOutput> r = d.Update(Noisy(base, 0.0005f, rng));
    REQUIRE(r.ok());
    CHECK_FALSE(r->pulse);
    if (r->calibrated) {
      ++frames;
      max_level = std::max(max_level, r->level);
    }
  }
  CHECK(frames == 200);
  CHECK(max_level < d.threshold());
  CHECK(d.threshold() == doctest::Approx(0.05f));  // the noise is far below the floor
}

TEST_CASE("distribution shift at frame 50: pulse exactly from frame 50 + (w-1)/2") {
  for (int w : {1, 3, 5}) {
    DetectorConfig c;
    c.smoothing = w;
    DeformationDetector d = Make(c);
    std::mt19937 rng(99);
    const Vec before = Bump(32, 10.0f, 3.0f), after = Bump(32, 13.0f, 3.5f);
    int first = -1;
    for (int t = 0; t < 100; ++t) {
      const Result<DetectorOutput> r = d.Update(Noisy(t < 50 ? before : after, 0.001f, rng));
      REQUIRE(r.ok());
      if (r->pulse && first < 0) first = t;
      if (t >= 50 + (w - 1) / 2) CHECK(r->pulse);
    }
    CHECK(first == 50 + (w - 1) / 2);
  }
}

TEST_CASE("bad frames are rejected without changing state") {
  DeformationDetector a = Make(), b = Make();
  std::mt19937 rng(3);
  const Vec base = Bump(32, 10.0f, 3.0f);
  for (int t = 0; t < 25; ++t) {
    const Vec f = Noisy(base, 0.003f, rng);
    REQUIRE(a.Update(f).ok());
    REQUIRE(b.Update(f).ok());
  }
  const Vec wrong(20, 0.05f);
  CHECK(a.Update(wrong).status().code() == StatusCode::kInvalidArgument);
  Vec nan = base;
  nan[3] = std::nanf("");
  CHECK(a.Update(nan).status().code() == StatusCode::kInvalidArgument);
  CHECK(a.Update(Signature{}).status().code() == StatusCode::kUnavailable);
  for (int t = 0; t < 5; ++t) {
    const Vec f = Noisy(base, 0.003f, rng);
    const Result<DetectorOutput> ra = a.Update(f), rb = b.Update(f);
    REQUIRE(ra.ok());
    REQUIRE(rb.ok());
    CHECK(ra->differing_bits == rb->differing_bits);
  }
  DeltaConfig big;
  big.alpha = 9;  // 128 bins -> 1144 bits > 1024
  DeformationDetector e = Make(DetectorConfig{}, big);
  const Vec wide(128, 1.0f / 128);
  CHECK(e.Update(wide).status().code() == StatusCode::kResourceExhausted);
  CHECK(e.SetReference(wide, 0.1f).code() == StatusCode::kResourceExhausted);
  CHECK(a.SetReference(base, 1.5f).code() == StatusCode::kInvalidArgument);
  CHECK(a.SetReference({}, 0.1f).code() == StatusCode::kUnavailable);
}

// Simulated curvature of a noisy Kinect surface (c ~ Gamma, mean 0.02, sd 0.008 — noise alone
// dominates, as in the paper's r = 1.5 cm) with a deformation from frame 80: 15 % of the points
// gain 0.005..0.015 of curvature (a dent). Default configs end to end.
struct SimResult {
  int tn = 0, tn_ok = 0, tp = 0, tp_ok = 0;
  int deformed_at = -1;
  float noise_mean = 0.0f;
};

SimResult Simulate(unsigned seed, const DetectorConfig& dc, const DeltaConfig& dm,
                   int points = 1000) {
  std::mt19937 rng(seed);
  std::gamma_distribution<float> g(6.0f, 0.02f / 6.0f);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  DeformationDetector det = Make(dc, dm);
  DeformationFsm fsm;
  Signature sig;
  SimResult out;
  std::vector<float> c(points);
  for (int t = 0; t < 150; ++t) {
    const bool deformed = t >= 80;
    for (float& v : c) {
      v = g(rng);
      if (deformed && u(rng) < 0.15f) v += 0.01f * (0.5f + u(rng));
    }
    REQUIRE(sig.Compute(c, SignatureConfig{}).ok());
    const Result<DetectorOutput> r = det.Update(sig);
    REQUIRE(r.ok());
    if (!r->calibrated) continue;
    fsm.Update(r->pulse);
    if (fsm.entered_deformed() && out.deformed_at < 0) out.deformed_at = t;
    if (t == 80) continue;  // the median's one-frame delay
    if (deformed) {
      ++out.tp;
      out.tp_ok += r->pulse;
    } else {
      ++out.tn;
      out.tn_ok += !r->pulse;
    }
  }
  out.noise_mean = det.noise_mean();
  return out;
}

TEST_CASE("simulated noisy sequences: >= 0.95 sensitivity and specificity, FSM onset") {
  int tn = 0, tn_ok = 0, tp = 0, tp_ok = 0, false_alarms = 0;
  const int sequences = 200;
  for (unsigned seed = 1; seed <= sequences; ++seed) {
    const SimResult s = Simulate(seed, DetectorConfig{}, DeltaConfig{});
    tn += s.tn;
    tn_ok += s.tn_ok;
    tp += s.tp;
    tp_ok += s.tp_ok;
    if (s.deformed_at >= 0 && s.deformed_at < 80) {
      ++false_alarms;  // three consecutive noise pulses before the deformation
      continue;
    }
    // Median delay 1 + hold_frames 3: pulses from 81 -> deformed at 83 (a noise pulse at 80 or
    // 81 may advance it by one or two frames).
    CHECK(s.deformed_at >= 81);
    CHECK(s.deformed_at <= 85);
  }
  const double spec = double(tn_ok) / tn, sens = double(tp_ok) / tp;
  MESSAGE("frame specificity " << spec << ", sensitivity " << sens << ", false sequences "
                               << false_alarms << "/" << sequences);
  CHECK(spec >= 0.95);
  CHECK(sens >= 0.95);
  CHECK(false_alarms <= sequences / 20);  // sequence-level specificity >= 0.95 (observed 3/200)
}

TEST_CASE("the paper's first-sample staircase start makes the XOR noise several times larger") {
  DeltaConfig first;
  first.start = StaircaseStart::kFirstSample;
  DetectorConfig one;
  one.phases = 1;
  for (unsigned seed = 1; seed <= 3; ++seed) {
    const SimResult grid = Simulate(seed, one, DeltaConfig{});
    const SimResult paper = Simulate(seed, one, first);
    MESSAGE("calibrated noise level: first-sample " << paper.noise_mean << ", even grid "
                                                    << grid.noise_mean);
    CHECK(paper.noise_mean > 2.0f * grid.noise_mean);
  }
}

TEST_CASE("shape channel: reference = mean of R, sigma = RMS of leave-window-out differences") {
  // w = 1: every calibration window is one frame; its difference to the mean of the other R-1
  // frames is x_i - (R·m - x_i)/(R-1) = R/(R-1)·(x_i - m).
  DetectorConfig c;
  c.smoothing = 1;
  c.shape_min_sigma = {0.0f, 0.0f, 0.0f};
  c.shape_use = {true, true, true};
  DeformationDetector d = Make(c);
  std::mt19937 rng(41);
  std::normal_distribution<float> n(0.0f, 1.0f);
  const Vec base = Bump(32, 10.0f, 3.0f);
  std::vector<ShapeFeatures> cal;
  for (int t = 0; t < c.reference_frames; ++t) {
    ShapeFeatures f;
    f.values = {0.1f + 0.01f * n(rng), 2.0f + 0.1f * n(rng), 0.0008f + 0.00001f * n(rng)};
    cal.push_back(f);
    const Result<DetectorOutput> r = d.Update(base, &f);
    REQUIRE(r.ok());
    CHECK_FALSE(r->shape_valid);
  }
  REQUIRE(d.shape_calibrated());
  const double rr = c.reference_frames;
  for (std::size_t k = 0; k < static_cast<std::size_t>(kShapeFeatures); ++k) {
    double m = 0.0;
    for (const ShapeFeatures& f : cal) m += f.values[k];
    m /= rr;
    double ss = 0.0;
    for (const ShapeFeatures& f : cal) ss += std::pow(rr / (rr - 1.0) * (f.values[k] - m), 2);
    CHECK(d.shape_reference()[k] == doctest::Approx(m).epsilon(1e-5));
    CHECK(d.shape_sigma()[k] == doctest::Approx(std::sqrt(ss / rr)).epsilon(1e-4));
  }
  // A frame at the reference: level 0; one feature moved by 10 σ: level 10, shape pulse.
  ShapeFeatures f;
  f.values = d.shape_reference();
  Result<DetectorOutput> r = d.Update(base, &f);
  REQUIRE(r.ok());
  CHECK(r->shape_valid);
  CHECK(r->shape_level == doctest::Approx(0.0f).epsilon(1e-3));
  CHECK_FALSE(r->pulse);
  f.values[2] += 10.0f * d.shape_sigma()[2];
  r = d.Update(base, &f);
  REQUIRE(r.ok());
  CHECK(r->shape_level == doctest::Approx(10.0f).epsilon(1e-3));
  CHECK(r->shape_pulse);
  CHECK_FALSE(r->pulse);  // the histogram did not change: the pulse is the shape channel's
  CHECK(r->level < r->threshold);
  // Without features: no shape measurement.
  r = d.Update(base, nullptr);
  REQUIRE(r.ok());
  CHECK_FALSE(r->shape_valid);
  CHECK_FALSE(r->pulse);
}

TEST_CASE("shape channel: a thickness step at frame 50 pulses from 50 + (w-1)/2; unused features do not") {
  for (int w : {1, 3, 5}) {
    DetectorConfig c;
    c.smoothing = w;
    DeformationDetector d = Make(c);  // default: thickness only, k = 8
    std::mt19937 rng(5);
    std::normal_distribution<float> n(0.0f, 1.0f);
    const Vec base = Bump(32, 10.0f, 3.0f);
    int first = -1;
    for (int t = 0; t < 100; ++t) {
      ShapeFeatures f;
      // bend jumps by 100 σ at frame 30 (unused), thickness by 30 σ at frame 50.
      f.values = {(t >= 30 ? 1.0f : 0.0f) + 0.01f * n(rng), 2.0f,
                  (t >= 50 ? 0.0011f : 0.0008f) + 0.00001f * n(rng)};
      const Result<DetectorOutput> r = d.Update(Noisy(base, 0.0005f, rng), &f);
      REQUIRE(r.ok());
      if (r->shape_pulse && first < 0) first = t;
      CHECK_FALSE(r->pulse);  // the histogram's own pulse: its signature did not change
      if (t >= 50 + (w - 1) / 2) CHECK(r->shape_pulse);
    }
    CHECK(first == 50 + (w - 1) / 2);
  }
}

TEST_CASE("shape channel: tracking moves the shape reference with the histogram's") {
  DeformationDetector d = Make();
  const Vec base = Bump(32, 10.0f, 3.0f);
  ShapeFeatures f;
  f.values = {0.0f, 0.0f, 0.001f};
  for (int t = 0; t < 20; ++t) REQUIRE(d.Update(base, &f).ok());
  d.set_reference_tracking(true);
  f.values[2] = 0.002f;  // a slow view change before contact: 20 frames replace the reference
  for (int t = 0; t < 20; ++t) REQUIRE(d.Update(base, &f).ok());
  CHECK(d.shape_reference()[2] == doctest::Approx(0.002f));
  d.set_reference_tracking(false);
  const Result<DetectorOutput> r = d.Update(base, &f);
  REQUIRE(r.ok());
  CHECK_FALSE(r->shape_pulse);
}

TEST_CASE("Update allocates nothing (calibrating frame and steady state)") {
  DeformationDetector d = Make();
  std::mt19937 rng(8);
  const Vec base = Bump(32, 10.0f, 3.0f);
  std::vector<Vec> frames;
  for (int t = 0; t < 40; ++t) frames.push_back(Noisy(base, 0.002f, rng));
  Signature s;
  REQUIRE(s.Assign(frames[0]).ok());
  int calibrated = 0;
  Eigen::internal::set_is_malloc_allowed(false);
  gw::alloc::Scope scope;
  ShapeFeatures shape;
  shape.values = {0.1f, 1.0f, 0.001f};
  for (const Vec& f : frames) {
    const Result<DetectorOutput> r = d.Update(f, &shape);
    calibrated += r.ok() && r->calibrated;
  }
  const Result<DetectorOutput> r = d.Update(s, &shape);
  const auto allocations = scope.allocations();
  Eigen::internal::set_is_malloc_allowed(true);
  CHECK(calibrated == 20);
  CHECK(r.ok());
  CHECK(allocations == 0);
}

}  // namespace
}  // namespace gw
