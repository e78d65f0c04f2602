#pragma once
/// \file
/// graspwatch record: frames from any OpenNI2 source (a sensor, an .oni file, or a recorded
/// session served by the graspwatch plugin) into FILE.oni (openni::Recorder) or a session
/// (FILE.gwrec or a new TUM-style folder). From a session, the joints, rig and truth of each
/// frame come along (matched by the frame number the plugin gives); from a sensor or an .oni,
/// the session has the camera only. Depth is written in the device's unit (depth_scale 1000
/// for DEPTH_1_MM, 10000 for --depth-unit 100um).

#include <string>

namespace gw::host {

struct RecordJobOptions {
  std::string out, source, depth_unit = "mm";
  int frames = 0;
  bool quiet = false;
  bool force = false;  ///< replace an existing FILE.oni / FILE.gwrec (else refused)
};

/// Records until the source ends (or SIGINT); errors on stderr. The output appears at its name
/// only complete (a .oni is recorded as FILE.oni.partial-PID and renamed); an existing file is
/// refused unless `force`. Returns the exit status (0 done, 1 failed, 2 refused output).
int RecordJob(const RecordJobOptions& a);

}  // namespace gw::host
