#pragma once
/// \file
/// `graspwatch run`, the board's main job, wired: joints in over CAN, depth frames from a source,
/// events / measurements / heartbeat out over CAN (runtime/RunLoop), the service channel, the
/// sensor watchdog, systemd's notifications.
///
/// The bus: a SocketCAN interface (`can`: real time, joints from the bus, frames to it), a
/// candump log as the bus input (`can_log`: joints, on the source's time line), or neither: a
/// loopback bus on which the simulated hand (or the session's can.log / joints.csv) publishes
/// the joints, and the module's frames are read back and decoded. The source: the simulator
/// (default), a recorded session, or an OpenNI2 sensor (host/run_source.h). Without a live bus
/// or a sensor the clock is simulated (as fast as the pipeline goes) unless `realtime`.
/// The service channel (0x7A0 / 0x7A8, unless `no_service`): reads of the configuration and the
/// diagnostics at any time, writes in maintenance; with `config` FILE, accepted writes are
/// persisted into FILE, only the fields they changed (drivers/config/config_store.h); without,
/// applied in memory only. The sensor's stall threshold is the file's sensor.stall_ms; with a
/// sensor the loop also drives the frame watchdog (host/sensor_recovery.h).
/// The drift check (issue #19, host/drift_check.h): with calibration.check_hz > 0 (or `board`
/// given), the board (`board`, else the session's board.yaml; none: exit 2 when check_hz > 0)
/// is measured at check_hz on its own thread and compared with the rig the pipeline runs with
/// (the session's rig.yaml, or the configuration's hand.camera_T_base); a drift is the
/// calibration-drift status bit and event. Its checks are counted in the summary.

#include <string>

#include "host/sim_source.h"

namespace gw::host {

/// The wiring of one run, as the command line gives it.
struct RunJobOptions {
  std::string can;      ///< SocketCAN interface, or
  std::string can_log;  ///< a candump log as the bus input
  std::string tx_log;   ///< the module's output frames as a candump -l log
  std::string session;  ///< frames from a recorded session, or
  std::string sensor;   ///< from an OpenNI2 device URI, FILE.oni, or "first"
  std::string config;   ///< the YAML configuration ("" built in), where writes persist
  std::string joints = "generic";  ///< joint frames: generic (GW_JOINTS) or allegro
  /// The marker board of the drift check (calibration.check_hz > 0); "" = the session's own
  /// board.yaml (a session recorded or simulated with its board).
  std::string board;
  bool sim = false;                ///< the simulator, said explicitly
  SimOptions sim_opt;
  double stale_ms = 50.0;    ///< joint samples older than this are stale
  double time_scale = 1.0;   ///< a session on a live bus, played this many times slower
  int frames = 0;            ///< at most this many frames (<= 0: the source's all)
  int tx_capacity = 32;      ///< TX queue, frames
  bool realtime = false;     ///< pace the simulated sensor and bus by the real clock
  bool print_frames = false; ///< every output frame as a candump line on stdout
  bool no_service = false;
  bool quiet = false;        ///< print nothing but errors
};

/// Runs until the source ends (plus one heartbeat period for the queue to drain), the loop is
/// done, or SIGINT / SIGTERM. Returns the process's exit status: 0, 1 (the loop or a session's
/// joints failed while running), 2 (bad options, or a setup step failed); every error is
/// printed on stderr as "graspwatch run: <what>: <message>", the summary on stdout.
int RunJob(const RunJobOptions& o);

}  // namespace gw::host
