// tracker_bench: µs per PoseParticleFilter::Update on the box scene of the tracker tests (the
// known 300-frame rigid trajectory, QVGA, Kinect-like noise), plus the tracking error, for the
// default config or overrides given as key=value arguments, e.g.
//   tracker_bench max_particles=500 min_particles=500 reference_points=300 frames=300
// Keys: the TrackerConfig fields of the numeric kind, plus frames, scene_seed, replace_target
// (0/1) and z_mode (fox/pcl). Rendering is outside the timed region. A program printing
// numbers, not a test.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "core/alloc_counter.h"
#include "testing/box_scene.h"

using namespace gw;

int main(int argc, char** argv) {
  TrackerConfig c;
  int frames = 300;
  unsigned scene_seed = 77;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    const auto eq = a.find('=');
    if (eq == std::string::npos) {
      std::fprintf(stderr, "argument %s: expected key=value\n", argv[i]);
      return 2;
    }
    const std::string k = a.substr(0, eq);
    const char* v = argv[i] + eq + 1;
    if (k == "frames")
      frames = std::atoi(v);
    else if (k == "scene_seed")
      scene_seed = static_cast<unsigned>(std::atoi(v));
    else if (k == "max_particles")
      c.max_particles = std::atoi(v);
    else if (k == "min_particles")
      c.min_particles = std::atoi(v);
    else if (k == "epsilon")
      c.epsilon = std::atof(v);
    else if (k == "delta")
      c.delta = std::atof(v);
    else if (k == "z_mode")
      c.z_mode = std::strcmp(v, "pcl") == 0 ? KldZMode::kPcl : KldZMode::kFox;
    else if (k == "bin_position_m")
      c.bin_position_m = std::atof(v);
    else if (k == "bin_rotation_rad")
      c.bin_rotation_rad = std::atof(v);
    else if (k == "process_noise_position_m")
      c.process_noise_position_m = std::atof(v);
    else if (k == "process_noise_rotation_rad")
      c.process_noise_rotation_rad = std::atof(v);
    else if (k == "velocity_share")
      c.velocity_share = std::atof(v);
    else if (k == "reference_points")
      c.reference_points = std::atoi(v);
    else if (k == "likelihood_sigma_m")
      c.likelihood_sigma_m = std::atof(v);
    else if (k == "inlier_sigmas")
      c.inlier_sigmas = std::atof(v);
    else if (k == "likelihood_gain")
      c.likelihood_gain = std::atof(v);
    else if (k == "replace_target")
      c.replace_target = std::atoi(v) != 0;
    else if (k == "refine_iterations")
      c.refine_iterations = static_cast<std::uint32_t>(std::atoi(v));
    else if (k == "seed")
      c.seed = std::strtoull(v, nullptr, 10);
    else {
      std::fprintf(stderr, "unknown key %s\n", k.c_str());
      return 2;
    }
  }
  if (Status st = c.Validate(); !st.ok()) {
    std::fprintf(stderr, "%s\n", st.message());
    return 2;
  }
  Arena sizing;
  PoseParticleFilter filter;
  if (!filter.Init(c, sizing).ok()) return 1;
  std::vector<std::byte> mem(sizing.used() + Arena::kSlack);
  Arena arena(mem);
  if (Status st = filter.Init(c, arena); !st.ok()) {
    std::fprintf(stderr, "%s\n", st.message());
    return 1;
  }
  testing::Scene s = testing::StartScene();
  Pcg32 noise(scene_seed);
  s.Render(noise);
  if (Status st = filter.SetTarget(s.object); !st.ok()) {
    std::fprintf(stderr, "%s\n", st.message());
    return 1;
  }
  const testing::Truth truth{s.r, s.t, filter.pose().t};
  testing::Trajectory traj;
  std::vector<double> us;
  double sum_gamma = 0.0, max_t = 0.0, max_r = 0.0, sq_t = 0.0, sq_r = 0.0;
  std::uint64_t allocations = 0;
  int replaced = 0;
  for (int f = 1; f <= frames; ++f) {
    traj.Step((f - 1) % testing::Trajectory::kFrames + 1, s);
    s.Render(noise);
    const DepthFrame frame = s.Frame();
    alloc::Scope scope;
    const auto t0 = std::chrono::steady_clock::now();
    Result<TrackerOutput> out = filter.Update(frame, s.object);
    const auto t1 = std::chrono::steady_clock::now();
    allocations += scope.allocations();
    if (!out.ok()) {
      std::fprintf(stderr, "frame %d: %s\n", f, out.status().message());
      return 1;
    }
    us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    sum_gamma += out->particles;
    replaced += out->target_replaced ? 1 : 0;
    const TrackedPose tp = truth.At(s);
    const double et = (out->pose.t - tp.t).norm(), er = out->pose.q.angularDistance(tp.q);
    max_t = std::max(max_t, et);
    max_r = std::max(max_r, er);
    sq_t += et * et;
    sq_r += er * er;
  }
  std::vector<double> sorted = us;
  std::sort(sorted.begin(), sorted.end());
  double mean_us = 0.0;
  for (double x : us) mean_us += x / us.size();
  std::printf("frames %d  max_particles %u  reference points %zu  mean gamma %.1f\n", frames,
              c.max_particles, filter.reference().size(), sum_gamma / frames);
  std::printf(
      "Update: median %.1f us, mean %.1f us, p95 %.1f us, max %.1f us; %.3f us per "
      "particle x point; allocations in Update %llu\n",
      sorted[sorted.size() / 2], mean_us, sorted[sorted.size() * 95 / 100], sorted.back(),
      mean_us / (sum_gamma / frames) / filter.reference().size(),
      static_cast<unsigned long long>(allocations));
  std::printf(
      "error: max |dt| %.2f mm, rms %.2f mm; max angle %.2f deg, rms %.2f deg; target "
      "replaced %d times\n",
      1e3 * max_t, 1e3 * std::sqrt(sq_t / frames), max_r / testing::kDeg,
      std::sqrt(sq_r / frames) / testing::kDeg, replaced);
  return 0;
}
