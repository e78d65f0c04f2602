// graspwatch_pcl_peer: the paper's two methods, graspwatch's and PCL 1.13's, on the same frames,
// one core, side by side (issue #17's comparison; built only where Debian's libpcl-dev is
// installed, never a CI dependency).
//
// A simulated grasp (the `bench` sequence unless told otherwise) runs through graspwatch's
// pipeline with segmenter.kind supervoxel and the tracker on. Per frame, on the scene the
// pipeline's segmenter was given (voxels after table removal; hand points left out for PCL,
// which has no notion of them):
//  - supervoxels: graspwatch's Segment (the pipeline's `segment` stage: VCCS + the P^O merge)
//    against pcl::SupervoxelClustering::extract (voxels, normals, seeds, expansion) with the same
//    voxel and seed resolutions and weights, no single-camera transform; agreement as the
//    adjusted Rand index of the two labelings over the scene's object points (unlabelled points
//    a class of their own);
//  - tracker: a graspwatch PoseParticleFilter (the pipeline's tracker settings, target
//    replacement off, as PCL has none) against pcl::tracking::KLDAdaptiveParticleFilterOMPTracker
//    with one thread and the PCL tracking tutorial's settings, both given the same reference
//    (graspwatch's subsample of the first P^O, centred) and the same start pose. graspwatch's
//    gets what the pipeline gives it (the depth frame, P^O(t)'s pixels as the object mask, the
//    table plane); PCL's input is the scene's non-hand points (the table already removed), as
//    in the tutorial. Each pose's motion since the target frame is compared with the
//    simulator's (the object's rigid motion, camera frame) and with the other's.
// Times are steady-clock wall times of the calls alone. Prints a table; asserts nothing.
//
// Usage: graspwatch_pcl_peer [--config FILE] [--object O] [--kind K] [--hand H] [--seed N]
//                            [--frames N] [--json] [--trace]

#include <pcl/common/centroid.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/octree.h>
#include <pcl/segmentation/supervoxel_clustering.h>
#include <pcl/tracking/approx_nearest_pair_point_cloud_coherence.h>
#include <pcl/tracking/distance_coherence.h>
#include <pcl/tracking/kld_adaptive_particle_filter_omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "app/pipeline.h"
#include "bench/adjusted_rand_index.h"
#include "host/pipeline_host.h"
#include "host/sim_source.h"
#include "perception/supervoxel_segmenter.h"
#include "tracking/object_mask.h"
#include "tracking/pose_particle_filter.h"

namespace {

using Clock = std::chrono::steady_clock;
using RefPoint = pcl::PointXYZRGBA;
using Particle = pcl::tracking::ParticleXYZRPY;

struct Options {
  std::string config;  // empty: the built-in default
  gw::host::SimOptions sim;
  int frames = 0;  // 0: the whole sequence
  bool json = false;
  bool trace = false;  // one line per tracked frame on stderr
};

double Ms(Clock::duration d) { return std::chrono::duration<double, std::milli>(d).count(); }

double Percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double pos = p * static_cast<double>(v.size() - 1);
  const auto i = static_cast<std::size_t>(pos);
  const double f = pos - static_cast<double>(i);
  return i + 1 < v.size() ? v[i] * (1 - f) + v[i + 1] * f : v[i];
}

double Rms(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x * x;
  return v.empty() ? 0.0 : std::sqrt(s / static_cast<double>(v.size()));
}

Eigen::Isometry3d ToIso(const gw::TrackedPose& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = p.q.normalized().toRotationMatrix();
  t.translation() = p.t;
  return t;
}

double AngleDeg(const Eigen::Matrix3d& r) {
  return Eigen::AngleAxisd(r).angle() * 180.0 / M_PI;
}

// Motion difference of two camera-frame motions: the point `c` moved by each (mm), and the angle
// between their rotations (degrees).
void Difference(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, const Eigen::Vector3d& c,
                double& mm, double& deg) {
  mm = ((a * c) - (b * c)).norm() * 1e3;
  deg = AngleDeg(a.linear().transpose() * b.linear());
}

bool Parse(int argc, char** argv, Options& o) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](const char* name) -> const char* {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "graspwatch_pcl_peer: %s needs a value\n", name);
        return nullptr;
      }
      return argv[++i];
    };
    const char* v = nullptr;
    if (a == "--json") {
      o.json = true;
    } else if (a == "--trace") {
      o.trace = true;
    } else if (a == "--config" || a == "--object" || a == "--kind" || a == "--hand" || a == "--seed" ||
               a == "--frames") {
      if ((v = value(a.c_str())) == nullptr) return false;
      if (a == "--config") o.config = v;
      if (a == "--object") o.sim.object = v;
      if (a == "--kind") o.sim.kind = v;
      if (a == "--hand") o.sim.hand = v;
      if (a == "--seed") o.sim.seed = static_cast<std::uint32_t>(std::strtoul(v, nullptr, 10));
      if (a == "--frames") o.frames = std::atoi(v);
    } else {
      std::fprintf(stderr,
                   "usage: graspwatch_pcl_peer [--config FILE] [--object O] [--kind K] [--hand H] [--seed N] "
                   "[--frames N] [--json] [--trace]\n");
      return false;
    }
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  if (!Parse(argc, argv, o)) return 2;
  gw::Result<gw::DeploymentConfig> base = gw::host::LoadDeployment(o.config);
  if (!base.ok()) {
    std::fprintf(stderr, "graspwatch_pcl_peer: %s\n", base.status().message());
    return 2;
  }
  base->pipeline.segmenter_kind = gw::SegmenterKind::kSupervoxel;
  base->pipeline.tracking.enabled = true;
  gw::sim::SequenceGenerator gen;
  gw::DeploymentConfig cfg;
  gw::Status s = gw::host::MakeSimulation(o.sim, *base, gen, cfg);
  if (!s.ok()) {
    std::fprintf(stderr, "graspwatch_pcl_peer: simulation: %s\n", s.message());
    return 2;
  }
  gw::Result<std::unique_ptr<gw::host::PipelineHost>> host = gw::host::PipelineHost::Create(cfg);
  if (!host.ok()) {
    std::fprintf(stderr, "graspwatch_pcl_peer: %s\n", host.status().message());
    return 2;
  }
  gw::Pipeline& pipeline = (*host)->pipeline();
  const gw::SupervoxelConfig& svc_used = pipeline.supervoxel_segmenter().config();

  // graspwatch's tracker, on its own arena: the pipeline's settings without target replacement.
  gw::TrackerConfig tc = gw::ToTrackerConfig(cfg.pipeline.tracking);
  tc.replace_target = false;
  std::vector<std::byte> tracker_memory(1 << 20);
  gw::Arena tracker_arena(tracker_memory);
  s = gw::PoseParticleFilter{}.Init(tc, tracker_arena);  // validates before the real one
  gw::Arena real_arena(tracker_memory);
  gw::PoseParticleFilter ours;
  if (!s.ok() || !(s = ours.Init(tc, real_arena)).ok()) {
    std::fprintf(stderr, "graspwatch_pcl_peer: tracker: %s\n", s.message());
    return 2;
  }

  // PCL's tracker, the tutorial's settings (tracking/tracking.rst), one thread.
  pcl::tracking::KLDAdaptiveParticleFilterOMPTracker<RefPoint, Particle> theirs(1);
  {
    Particle bin;
    bin.x = bin.y = bin.z = 0.1f;
    bin.roll = bin.pitch = bin.yaw = 0.1f;
    std::vector<double> step(6, 0.015 * 0.015);
    step[3] *= 40.0;
    step[4] *= 40.0;
    step[5] *= 40.0;
    theirs.setMaximumParticleNum(1000);
    theirs.setDelta(0.99);
    theirs.setEpsilon(0.2);
    theirs.setBinSize(bin);
    theirs.setTrans(Eigen::Affine3f::Identity());
    theirs.setStepNoiseCovariance(step);
    theirs.setInitialNoiseCovariance(std::vector<double>(6, 0.00001));
    theirs.setInitialNoiseMean(std::vector<double>(6, 0.0));
    theirs.setIterationNum(1);
    theirs.setParticleNum(600);
    theirs.setResampleLikelihoodThr(0.00);
    theirs.setUseNormal(false);
    auto coherence = std::make_shared<pcl::tracking::ApproxNearestPairPointCloudCoherence<RefPoint>>();
    coherence->addPointCoherence(std::make_shared<pcl::tracking::DistanceCoherence<RefPoint>>());
    coherence->setSearchMethod(std::make_shared<pcl::search::Octree<RefPoint>>(0.01));
    coherence->setMaximumDistance(0.01);
    theirs.setCloudCoherence(coherence);
  }

  std::vector<std::uint8_t> object_mask(std::size_t{gen.intrinsics().width} * gen.intrinsics().height);
  const int total = o.frames > 0 ? std::min(o.frames, gen.frames()) : gen.frames();
  std::vector<double> sv_ours, sv_pcl, ari, sv_count_ours, sv_count_pcl, rounds, unl_ours, unl_pcl;
  std::vector<double> tr_ours, tr_pcl, gamma_ours, gamma_pcl;
  std::vector<double> err_mm_ours, err_deg_ours, err_mm_pcl, err_deg_pcl, diff_mm, diff_deg;
  bool tracking = false;
  Eigen::Isometry3d ours0, theirs0, truth0;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  const Eigen::Isometry3d world_T_camera = gen.scene().camera().world_T_camera.cast<double>();
  gw::sim::SequenceFrame fr;
  gw::FrameOutput out;
  int errors = 0;
  if (!o.json) std::fprintf(stderr, "pcl_peer: %d frames of a %s %s sequence...\n", total, o.sim.object.c_str(), o.sim.kind.c_str());
  for (int f = 0; f < total; ++f) {
    if (!(s = gen.Render(f, fr)).ok()) {
      std::fprintf(stderr, "graspwatch_pcl_peer: render: %s\n", s.message());
      return 2;
    }
    gw::FrameInput in{static_cast<std::uint32_t>(f), fr.image.depth, fr.image.rgb, fr.joints};
    if (!pipeline.Process(in, out).ok()) {
      ++errors;
      continue;
    }
    // The scene the segmenter saw, its non-hand points for PCL (index map kept).
    const std::span<const gw::Point> scene = pipeline.segmenter_scene();
    auto cloud = std::make_shared<pcl::PointCloud<RefPoint>>();
    std::vector<std::uint32_t> scene_index;
    for (std::size_t i = 0; i < scene.size(); ++i) {
      const gw::Point& p = scene[i];
      if (p.valid != gw::kPointValid) continue;
      RefPoint q;
      q.x = p.p.x();
      q.y = p.p.y();
      q.z = p.p.z();
      q.r = p.r;
      q.g = p.g;
      q.b = p.b;
      q.a = 255;
      cloud->push_back(q);
      scene_index.push_back(static_cast<std::uint32_t>(i));
    }
    if (out.supervoxels > 0 && cloud->size() >= 30) {
      pcl::SupervoxelClustering<RefPoint> svc(svc_used.voxel_resolution, svc_used.seed_resolution);
      svc.setUseSingleCameraTransform(false);
      svc.setColorImportance(svc_used.colour_weight);
      svc.setSpatialImportance(svc_used.spatial_weight);
      svc.setNormalImportance(svc_used.normal_weight);
      std::map<std::uint32_t, pcl::Supervoxel<RefPoint>::Ptr> clusters;
      const auto t0 = Clock::now();
      svc.setInputCloud(cloud);
      svc.extract(clusters);
      const auto t1 = Clock::now();
      sv_pcl.push_back(Ms(t1 - t0));
      sv_ours.push_back(static_cast<double>(out.stage_ns[static_cast<std::size_t>(gw::Stage::kSegment)]) * 1e-6);
      sv_count_ours.push_back(out.supervoxels);
      sv_count_pcl.push_back(static_cast<double>(clusters.size()));
      rounds.push_back(static_cast<double>(pipeline.supervoxel_segmenter().rounds()));
      // Labels per input point (PCL: 0 = unlabelled; graspwatch: kNoLabel).
      pcl::PointCloud<pcl::PointXYZL>::Ptr labelled = svc.getLabeledCloud();
      if (labelled && labelled->size() == cloud->size()) {
        std::vector<std::uint32_t> a(cloud->size()), b(cloud->size());
        for (std::size_t i = 0; i < cloud->size(); ++i) {
          a[i] = pipeline.supervoxel_segmenter().point_label(scene_index[i]);
          b[i] = (*labelled)[i].label;
        }
        const auto n = static_cast<double>(a.size());
        unl_ours.push_back(static_cast<double>(std::count(a.begin(), a.end(), gw::SupervoxelSegmenter::kNoLabel)) / n);
        unl_pcl.push_back(static_cast<double>(std::count(b.begin(), b.end(), 0u)) / n);
        gw::Result<double> r = gw::bench::AdjustedRandIndex(a, b);
        if (r.ok()) ari.push_back(*r);
      }
    }

    // Tracking: the first P^O is the target of both.
    const std::span<const gw::Point> object = pipeline.object_points();
    const Eigen::Isometry3d truth = world_T_camera.inverse() * fr.world_T_object.cast<double>();
    if (!tracking) {
      if (object.size() < 30 || !ours.SetTarget(object).ok()) continue;
      auto reference = std::make_shared<pcl::PointCloud<RefPoint>>();
      for (const Eigen::Vector3f& r : ours.reference()) {
        RefPoint q;
        q.x = r.x();
        q.y = r.y();
        q.z = r.z();
        q.r = q.g = q.b = 128;
        q.a = 255;
        reference->push_back(q);
      }
      ours0 = ToIso(ours.pose());
      theirs0 = ours0;
      truth0 = truth;
      centre = ours0.translation();
      theirs.resetTracking();
      theirs.setReferenceCloud(reference);
      theirs.setTrans(Eigen::Affine3f(ours0.cast<float>().matrix()));
      tracking = true;
      continue;
    }
    gw::DepthFrame frame;
    frame.depth_raw = fr.image.depth;
    frame.depth_scale = cfg.pipeline.depth_scale;
    frame.intrinsics = gen.intrinsics();
    if (const gw::Plane* table = pipeline.table_plane()) frame.background_plane << table->normal, table->d;
    if (object.size() > 0 && gw::BuildObjectMask(object, frame.intrinsics, out.workspace.leaf, object_mask).ok()) {
      frame.object_mask = object_mask;
    }
    const auto t0 = Clock::now();
    gw::Result<gw::TrackerOutput> mine = ours.Update(frame, object);
    const auto t1 = Clock::now();
    theirs.setInputCloud(cloud);
    theirs.compute();
    const auto t2 = Clock::now();
    if (!mine.ok()) {
      ++errors;
      continue;
    }
    tr_ours.push_back(Ms(t1 - t0));
    tr_pcl.push_back(Ms(t2 - t1));
    gamma_ours.push_back(mine->particles);
    gamma_pcl.push_back(static_cast<double>(theirs.getParticles()->size()));
    const Eigen::Isometry3d motion_truth = truth * truth0.inverse();
    const Eigen::Isometry3d motion_ours = ToIso(mine->pose) * ours0.inverse();
    const Eigen::Affine3f pcl_pose = theirs.toEigenMatrix(theirs.getResult());
    Eigen::Isometry3d theirs_now = Eigen::Isometry3d::Identity();
    theirs_now.matrix() = pcl_pose.matrix().cast<double>();
    const Eigen::Isometry3d motion_pcl = theirs_now * theirs0.inverse();
    double mm = 0, deg = 0;
    Difference(motion_ours, motion_truth, centre, mm, deg);
    err_mm_ours.push_back(mm);
    err_deg_ours.push_back(deg);
    Difference(motion_pcl, motion_truth, centre, mm, deg);
    err_mm_pcl.push_back(mm);
    err_deg_pcl.push_back(deg);
    Difference(motion_ours, motion_pcl, centre, mm, deg);
    diff_mm.push_back(mm);
    diff_deg.push_back(deg);
    if (o.trace) {
      std::fprintf(stderr, "frame %3d truth %6.1f mm %5.1f deg | graspwatch err %6.1f mm %5.1f deg, %3u particles, inliers %.2f | PCL err %6.1f mm %5.1f deg\n",
                   f, (motion_truth * centre - centre).norm() * 1e3, AngleDeg(motion_truth.linear()),
                   err_mm_ours.back(), err_deg_ours.back(), mine->particles, mine->inlier_fraction,
                   err_mm_pcl.back(), err_deg_pcl.back());
    }
  }

  const double sv_ratio = Percentile(sv_pcl, 0.5) / std::max(1e-9, Percentile(sv_ours, 0.5));
  const double tr_ratio = Percentile(tr_pcl, 0.5) / std::max(1e-9, Percentile(tr_ours, 0.5));
  if (o.json) {
    std::printf("{\"frames\": %d, \"supervoxel_frames\": %zu, \"tracker_frames\": %zu, "
                "\"supervoxels_ms_median\": {\"graspwatch\": %.4f, \"pcl\": %.4f}, \"supervoxels_ratio\": %.1f, "
                "\"ari_median\": %.4f, \"tracker_ms_median\": {\"graspwatch\": %.4f, \"pcl\": %.4f}, "
                "\"tracker_ratio\": %.1f, \"pose_rms\": {\"graspwatch_mm\": %.3f, \"graspwatch_deg\": %.3f, "
                "\"pcl_mm\": %.3f, \"pcl_deg\": %.3f, \"between_mm\": %.3f, \"between_deg\": %.3f}, \"errors\": %d}\n",
                total, sv_ours.size(), tr_ours.size(), Percentile(sv_ours, 0.5), Percentile(sv_pcl, 0.5), sv_ratio,
                Percentile(ari, 0.5), Percentile(tr_ours, 0.5), Percentile(tr_pcl, 0.5), tr_ratio, Rms(err_mm_ours),
                Rms(err_deg_ours), Rms(err_mm_pcl), Rms(err_deg_pcl), Rms(diff_mm), Rms(diff_deg), errors);
    return errors == 0 ? 0 : 1;
  }
  std::printf("graspwatch_pcl_peer: %s %s (%s hand, seed %u), %d frames, one core\n", o.sim.object.c_str(),
              o.sim.kind.c_str(), o.sim.hand.c_str(), o.sim.seed, total);
  std::printf("supervoxels (%zu frames; voxel %.4f m, seed %.4f m, weights c %.2f s %.2f n %.2f)\n", sv_ours.size(),
              svc_used.voxel_resolution, svc_used.seed_resolution, svc_used.colour_weight, svc_used.spatial_weight,
              svc_used.normal_weight);
  std::printf("  %-34s %10s %10s\n", "", "graspwatch", "PCL 1.13");
  std::printf("  %-34s %10.3f %10.3f\n", "ms median", Percentile(sv_ours, 0.5), Percentile(sv_pcl, 0.5));
  std::printf("  %-34s %10.3f %10.3f\n", "ms p99", Percentile(sv_ours, 0.99), Percentile(sv_pcl, 0.99));
  std::printf("  %-34s %10.0f %10.0f\n", "supervoxels (median)", Percentile(sv_count_ours, 0.5),
              Percentile(sv_count_pcl, 0.5));
  std::printf("  %-34s %10.3f %10.3f\n", "points unlabelled (median share)", Percentile(unl_ours, 0.5),
              Percentile(unl_pcl, 0.5));
  std::printf("  graspwatch expansion rounds: median %.0f, max %.0f\n", Percentile(rounds, 0.5), Percentile(rounds, 1.0));
  std::printf("  PCL / graspwatch time: %.1fx; adjusted Rand index median %.3f (min %.3f)\n", sv_ratio,
              Percentile(ari, 0.5), ari.empty() ? 0.0 : *std::min_element(ari.begin(), ari.end()));
  std::printf("tracker (%zu frames; graspwatch %u particles at most, PCL the tutorial's 1000)\n", tr_ours.size(),
              tc.max_particles);
  std::printf("  %-34s %10s %10s\n", "", "graspwatch", "PCL 1.13");
  std::printf("  %-34s %10.3f %10.3f\n", "ms median", Percentile(tr_ours, 0.5), Percentile(tr_pcl, 0.5));
  std::printf("  %-34s %10.3f %10.3f\n", "ms p99", Percentile(tr_ours, 0.99), Percentile(tr_pcl, 0.99));
  std::printf("  %-34s %10.0f %10.0f\n", "particles (median)", Percentile(gamma_ours, 0.5), Percentile(gamma_pcl, 0.5));
  std::printf("  %-34s %10.2f %10.2f\n", "motion error vs truth, mm rms", Rms(err_mm_ours), Rms(err_mm_pcl));
  std::printf("  %-34s %10.2f %10.2f\n", "motion error vs truth, deg rms", Rms(err_deg_ours), Rms(err_deg_pcl));
  std::printf("  %-34s %10.2f %10.2f\n", "motion error vs truth, mm max", Percentile(err_mm_ours, 1.0),
              Percentile(err_mm_pcl, 1.0));
  std::printf("  PCL / graspwatch time: %.1fx; graspwatch vs PCL motion: %.2f mm, %.2f deg rms\n", tr_ratio,
              Rms(diff_mm), Rms(diff_deg));
  if (errors) std::printf("errors: %d frames\n", errors);
  return errors == 0 ? 0 : 1;
}
