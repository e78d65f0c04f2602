#pragma once
/// \file
/// The report figure (graspwatch report, demo): replay to CSV, then gnuplot draws the PNG.

#include <functional>
#include <string>

#include "host/session_replay.h"

namespace gw::host {

/// Replays `replay` writing the replay CSV (cli/replay_csv.h) to `csv_path`; `also` (may be
/// empty) sees every frame too. Errors: the replay's, or kUnavailable on a write error.
Status ReplayToCsv(host::SessionReplay& replay, const std::string& csv_path,
                   const std::function<void(const host::ReplayFrame&)>& also);

/// Draws the figure from a replay CSV with gnuplot (pngcairo): H, O, I; the mean curvature;
/// with `tracker` the particle filter's γ(t) and Γ(t) and its target replacements (the paper's
/// figures); the deformation level, FSM and events. Errors: kUnavailable if gnuplot is missing
/// or fails, or wrote no PNG.
Status WriteReportFigure(const std::string& csv_path, const std::string& png_path, const std::string& title,
                         bool tracker = false);

}  // namespace gw::host
