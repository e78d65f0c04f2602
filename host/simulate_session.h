#pragma once
/// \file
/// Simulated sessions on disk (graspwatch sim, the demo, the tests that need a recording), and
/// the progress bar drawn while they render.

#include <cstddef>
#include <string>

#include "calibration/marker_board.h"
#include "host/sim_source.h"
#include "sim/kinect_noise.h"
#include "sim/scene.h"

namespace gw::host {

/// A progress bar on stderr: redrawn in place on a terminal, one line per quarter otherwise.
class Progress {
 public:
  Progress(const char* what, std::size_t total, bool quiet);
  void Update(std::size_t done);

 private:
  const char* what_;
  std::size_t total_;
  bool quiet_;
  bool tty_;
  std::size_t last_quarter_ = 0;
};

struct SimSummary {
  int frames = 0, onset = -1, first_contact = -1, deformed = -1;
};

/// Plans the sequence of `opt` (placement, finger stops, truth, the view check) without
/// rendering: a few ms. Errors: those of MakeSimulation.
Status PlanSession(const SimOptions& opt, SimSummary* summary);

/// Renders the sequence of `opt` and writes it to `out` (folder or .gwrec).
/// With `board_path` (a board.yaml, drivers/markerboard/board_yaml.h), the marker board is drawn
/// on the hand base where its MA_T_FA puts it (camera_T_board = camera_T_base · MA_T_FA⁻¹),
/// into the RGB image (the family's real bits, sim/marker_render.h; hidden where the scene's
/// surfaces are nearer) and into the depth before the Kinect noise; the file's text goes into
/// the session (SessionInfo::board_yaml: board.yaml in a folder). The truth is the session's
/// own camera_T_base. Without a board the session is byte for byte what it was.
/// Errors: those of LoadBoardYaml (the board file named), of the render and of the writer.
Status SimulateSession(const SimOptions& opt, const std::string& out, bool rgb, bool quiet, SimSummary* summary,
                       bool overwrite = false, const std::string& board_path = "");

/// Draws `board` at camera_T_board into a rendered frame: RGB where no scene surface is nearer
/// than the board's plane, and the board's surface into ideal_depth / cos_incidence, after which
/// `noise` is applied again to give the depth (seeded with (seed, frame) as the scene does).
/// Errors: kInvalidArgument from RenderMarkerBoard, those of AprilTagPattern, KinectNoise.
Status DrawBoardIntoFrame(const calib::MarkerBoard& board, const Eigen::Isometry3d& camera_T_board,
                          const Intrinsics& k, sim::KinectNoise& noise, std::uint32_t seed,
                          std::uint32_t frame, sim::FrameBuffers& image);

}  // namespace gw::host
