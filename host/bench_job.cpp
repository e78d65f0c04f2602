#include "host/bench_job.h"

#include <sys/resource.h>

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "host/sim_source.h"
#include "core/alloc_counter.h"

namespace gw::host {
namespace {


double Percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double pos = p * static_cast<double>(v.size() - 1);
  const std::size_t i = static_cast<std::size_t>(pos);
  const double f = pos - static_cast<double>(i);
  return i + 1 < v.size() ? v[i] * (1 - f) + v[i + 1] * f : v[i];
}

double PeakRssMib() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;  // Linux: KiB
}

}  // namespace

int BenchJob(const BenchJobOptions& o) {
  if (o.frames < 1 || o.distinct < 1) {
    std::fprintf(stderr, "graspwatch bench: --frames and --distinct must be >= 1\n");
    return 2;
  }
  Result<DeploymentConfig> base = host::LoadDeployment(o.config);
  if (!base.ok()) {
    std::fprintf(stderr, "graspwatch bench: %s\n", base.status().message());
    return 2;
  }
  sim::SequenceGenerator gen;
  DeploymentConfig cfg;
  host::SimOptions so = o.sim;
  Status s = host::MakeSimulation(so, *base, gen, cfg);
  if (!s.ok()) {
    std::fprintf(stderr, "graspwatch bench: simulation: %s\n", s.message());
    return 2;
  }
  Result<std::unique_ptr<host::PipelineHost>> host = host::PipelineHost::Create(cfg);
  if (!host.ok()) {
    std::fprintf(stderr, "graspwatch bench: %s\n", host.status().message());
    return 2;
  }
  Pipeline& pipeline = (*host)->pipeline();

  // Render `distinct` frames spread over the whole sequence (calibration, motion, contact,
  // deformation) before timing; rendering is not part of the frame path.
  const int k = std::min(o.distinct, gen.frames());
  std::vector<sim::SequenceFrame> frames(static_cast<std::size_t>(k));
  if (!o.json) std::fprintf(stderr, "bench: rendering %d frames of a %s %s sequence...\n", k, so.object.c_str(), so.kind.c_str());
  for (int i = 0; i < k; ++i) {
    const int idx = static_cast<int>(static_cast<long>(i) * gen.frames() / k);
    s = gen.Render(idx, frames[static_cast<std::size_t>(i)]);
    if (!s.ok()) {
      std::fprintf(stderr, "graspwatch bench: render: %s\n", s.message());
      return 2;
    }
  }

  std::vector<double> total;
  std::vector<std::vector<double>> stage(kStageCount);
  std::vector<double> crop, object;
  std::uint64_t allocations = 0;
  FrameOutput out;
  int errors = 0;
  for (int f = 0; f < o.frames; ++f) {
    const sim::SequenceFrame& fr = frames[static_cast<std::size_t>(f % k)];
    if (f % k == 0 && f > 0) {
      if (!pipeline.Reset().ok()) ++errors;
    }
    FrameInput in{static_cast<std::uint32_t>(f), fr.image.depth, fr.image.rgb, fr.joints};
    alloc::Scope scope;
    s = pipeline.Process(in, out);
    allocations += scope.allocations();
    if (!s.ok()) {
      ++errors;
      continue;
    }
    total.push_back(static_cast<double>(out.total_ns) * 1e-6);
    for (std::size_t i = 0; i < kStageCount; ++i) stage[i].push_back(static_cast<double>(out.stage_ns[i]) * 1e-6);
    crop.push_back(out.counts.crop);
    object.push_back(out.counts.object);
  }
  const double apf = static_cast<double>(allocations) / o.frames;
  if (o.json) {
    std::printf("{\"frames\": %d, \"distinct_frames\": %d, \"total_ms_median\": %.4f, \"total_ms_p99\": %.4f, "
                "\"allocations_per_frame\": %.4f, \"peak_rss_mib\": %.2f, \"arena_bytes\": %zu, "
                "\"errors\": %d, \"crop_points_median\": %.0f, \"object_points_median\": %.0f, \"stages\": {",
                o.frames, k, Percentile(total, 0.5), Percentile(total, 0.99), apf, PeakRssMib(),
                (*host)->arena_bytes(), errors, Percentile(crop, 0.5), Percentile(object, 0.5));
    for (std::size_t i = 0; i < kStageCount; ++i) {
      std::printf("%s\"%s\": {\"median_ms\": %.4f, \"p99_ms\": %.4f}", i ? ", " : "", StageName(static_cast<Stage>(i)),
                  Percentile(stage[i], 0.5), Percentile(stage[i], 0.99));
    }
    std::printf("}}\n");
  } else {
    std::printf("graspwatch bench: %d frames (%d distinct, 640x480, %s %s, Kinect v1 noise %s)\n", o.frames, k,
                so.object.c_str(), so.kind.c_str(), so.noise ? "on" : "off");
    std::printf("%-12s %10s %10s\n", "stage", "median ms", "p99 ms");
    for (std::size_t i = 0; i < kStageCount; ++i) {
      std::printf("%-12s %10.3f %10.3f\n", StageName(static_cast<Stage>(i)), Percentile(stage[i], 0.5),
                  Percentile(stage[i], 0.99));
    }
    std::printf("%-12s %10.3f %10.3f\n", "total", Percentile(total, 0.5), Percentile(total, 0.99));
    std::printf("allocations per frame: %.4f (malloc %s)\n", apf, alloc::CountsMalloc() ? "counted" : "not counted");
    std::printf("peak RSS: %.1f MiB; arena: %.2f MiB; points median: crop %.0f, object %.0f; errors %d\n",
                PeakRssMib(), static_cast<double>((*host)->arena_bytes()) / (1024.0 * 1024.0),
                Percentile(crop, 0.5), Percentile(object, 0.5), errors);
  }
  return errors == 0 ? 0 : 1;
}

}  // namespace gw::host
