#pragma once
/// \file
/// What `graspwatch run` feeds its loop: the frame source (a recorded session, an OpenNI2
/// sensor or the simulator), the pipeline built for it, and, for the loopback bus, the joints
/// the hand would publish.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "host/frame_sources.h"
#include "host/pipeline_host.h"
#include "host/session_replay.h"
#include "host/sim_source.h"
#include "openni2/openni2_frame_source.h"
#include "openni2/openni2_source.h"
#include "runtime/run_loop.h"

namespace gw::host {

struct RunSourceOptions {
  std::string session;  ///< a recorded session (folder or .gwrec), or
  std::string sensor;   ///< an OpenNI2 device URI, FILE.oni or "first", or else the simulator:
  SimOptions sim;
  int frames = 0;               ///< at most this many frames (<= 0: all)
  bool publish_joints = false;  ///< schedule the hand's joints (no bus and no log input)
  bool quiet = false;           ///< no warnings on stderr
};

/// Owns everything the loop reads from; the members are wired to each other (the frame source
/// reads the replay, the sensor or the generator; the recovery acts on the sensor), so a
/// RunSource is opened in place and never moved.
struct RunSource {
  RunSource() = default;
  RunSource(const RunSource&) = delete;
  RunSource& operator=(const RunSource&) = delete;

  std::unique_ptr<SessionReplay> replay;
  std::unique_ptr<PipelineHost> host;
  sim::SequenceGenerator gen;
  std::unique_ptr<oni2::OpenNi2Source> sensor;      // before `source`, which reads it
  std::unique_ptr<oni2::OpenNi2Recovery> recovery;  // acts on `sensor` (sensor only)
  std::unique_ptr<FrameSource> source;
  Pipeline* pipeline = nullptr;
  const HandModel* model = nullptr;
  ScheduledFrames hand;  ///< the joints the loopback bus carries (publish_joints)
  /// A candump log's time (µs from its start) on the loop clock.
  std::function<std::int64_t(std::int64_t)> log_to_loop;
  /// A session's joints.csv sample the wire cannot carry (found while frames load).
  Status joint_error;
};

/// Opens the source of `o` on `deployment`, frame 0 due at `t0_us` on the loop clock; the hand's
/// joints (if published) in `cfg.joints` format on `cfg.plan`. A session keeps its own camera
/// and hand; a sensor replaces the camera's intrinsics and depth unit with its own; the
/// simulator its camera, hand and rig. Errors: the session's, the sensor's, the simulation's
/// or the pipeline's, prefixed with what failed (the session path, the sensor URI,
/// "simulation", "simulated hand"). Allocates (start-up only).
[[nodiscard]] Status OpenRunSource(const RunSourceOptions& o, const DeploymentConfig& deployment, const RunLoopConfig& cfg,
                                   std::int64_t t0_us, RunSource& out);

}  // namespace gw::host
