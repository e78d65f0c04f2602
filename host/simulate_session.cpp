#include "host/simulate_session.h"

#include <algorithm>

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <random>
#include <vector>

#include "sim/marker_render.h"

#include "markerboard/apriltag_detector.h"
#include "markerboard/board_yaml.h"
#include "protocol/can_id_plan.h"
#include "protocol/joint_frames.h"
#include "recording/session.h"

namespace gw::host {

Progress::Progress(const char* what, std::size_t total, bool quiet)
    : what_(what), total_(total), quiet_(quiet), tty_(isatty(STDERR_FILENO) != 0) {}

void Progress::Update(std::size_t done) {
  if (quiet_ || total_ == 0) return;
  if (tty_) {
    const int width = 30;
    const int fill = static_cast<int>(static_cast<double>(done) / static_cast<double>(total_) * width);
    std::fprintf(stderr, "\r%s [%.*s%*s] %zu/%zu", what_, fill, "##############################", width - fill, "",
                 done, total_);
    if (done == total_) std::fputc('\n', stderr);
  } else {
    // Not a terminal (CI logs): one line per quarter.
    const std::size_t quarter = (done * 4) / total_;
    if (quarter != last_quarter_) {
      last_quarter_ = quarter;
      std::fprintf(stderr, "%s: %zu/%zu\n", what_, done, total_);
    }
  }
}

namespace {
// The plan's frames, onset, first contact and deformation onset into *summary (if not null).
void Summarize(const sim::SequenceGenerator& gen, SimSummary* summary) {
  if (summary == nullptr) return;
  summary->frames = gen.frames();
  summary->onset = gen.spec().onset_frame;
  summary->first_contact = gen.first_contact_frame();
  summary->deformed = gen.deformed_frame();
}
}  // namespace

Status PlanSession(const SimOptions& opt, SimSummary* summary) {
  Result<DeploymentConfig> base = LoadDeployment("");
  GW_RETURN_IF_ERROR(base.status());
  sim::SequenceGenerator gen;
  DeploymentConfig cfg;
  GW_RETURN_IF_ERROR(MakeSimulation(opt, *base, gen, cfg));
  // The camera must see the object when the hand acts on it: a draw whose hand hides it (the
  // back of a big hand between camera and object) supervises nothing a camera could see. The
  // object's pixels at first contact are compared with its pixels in the same view without the
  // hand.
  const int contact = gen.first_contact_frame();
  if (contact >= 0) {
    sim::SequenceFrame frame;
    GW_RETURN_IF_ERROR(gen.Render(contact, frame));
    auto object_pixels = [](const sim::FrameBuffers& b) {
      return static_cast<long>(std::count(b.label.begin(), b.label.end(), static_cast<std::uint8_t>(sim::PixelLabel::kObject)));
    };
    const long seen = object_pixels(frame.image);
    sim::Scene bare;
    GW_RETURN_IF_ERROR(bare.Init(gen.scene().config()));
    bare.SetObjectPose(gen.scene().world_T_object());
    sim::FrameBuffers unhidden;
    GW_RETURN_IF_ERROR(bare.RenderFrame(static_cast<std::uint32_t>(contact), {}, {}, unhidden));
    const long all = object_pixels(unhidden);
    if (4 * seen < all) {
      return FailedPrecondition("the hand hides the object from the camera at first contact (frame %d): %ld of its %ld pixels seen (< 25 %%)",
                                contact, seen, all);
    }
  }
  Summarize(gen, summary);
  return Status::Ok();
}

Status DrawBoardIntoFrame(const calib::MarkerBoard& board, const Eigen::Isometry3d& camera_T_board,
                          const Intrinsics& k, sim::KinectNoise& noise, std::uint32_t seed,
                          std::uint32_t frame, sim::FrameBuffers& image) {
  std::vector<calib::TagPattern> patterns;
  for (std::size_t i = 0; i < board.tag_count; ++i) {
    Result<calib::TagPattern> p = board::AprilTagPattern(board.family, board.tags[i].id);
    GW_RETURN_IF_ERROR(p.status());
    patterns.push_back(*p);
  }
  const std::size_t n = static_cast<std::size_t>(k.width) * k.height;
  if (image.rgb.size() != 3 * n || image.ideal_depth.size() != n || image.cos_incidence.size() != n ||
      image.depth.size() != n) {
    return InvalidArgument("board render: frame buffers are not %dx%d", k.width, k.height);
  }
  sim::MarkerBoardScene scene;
  scene.board = board;
  scene.patterns = patterns;
  scene.camera_T_board = camera_T_board;
  // Its own grey-level noise per frame (the board's pixels), independent of the depth noise.
  scene.seed = seed * 2654435761u + frame;
  // The camera's optics and exposure, drawn once per session (from its seed): blur σ 0.5-1.0 px
  // (a Kinect-class colour camera's soft focus), white 170-245 and black 15-60 grey levels
  // (exposure, and the print's contrast under the cell's light).
  std::mt19937 optics(seed ^ 0x0b0a4d5eu);
  const auto draw = [&optics] { return (static_cast<double>(optics()) + 0.5) / 4294967296.0; };
  scene.blur_sigma = 0.5 + 0.5 * draw();
  scene.white = static_cast<std::uint8_t>(170.0 + 75.0 * draw());
  scene.black = static_cast<std::uint8_t>(15.0 + 45.0 * draw());
  std::vector<std::uint8_t> drawn = image.rgb;
  std::vector<std::uint16_t> board_depth(n, 0);
  GW_RETURN_IF_ERROR(sim::RenderMarkerBoard(k, scene, drawn, board_depth, 10000.0f));
  // The board's plane n·p = d (camera frame); a pixel's ray (x, y, 1) meets it at z = d / n·ray.
  const Eigen::Vector3d normal = camera_T_board.linear().col(2);
  const double offset = normal.dot(camera_T_board.translation());
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * k.width + u;
      const bool touched = board_depth[i] != 0 || drawn[3 * i] != image.rgb[3 * i] ||
                           drawn[3 * i + 1] != image.rgb[3 * i + 1] || drawn[3 * i + 2] != image.rgb[3 * i + 2];
      if (!touched) continue;
      const Eigen::Vector3d ray((u - static_cast<double>(k.cx)) / k.fx, (v - static_cast<double>(k.cy)) / k.fy, 1.0);
      const double den = normal.dot(ray);
      if (std::abs(den) < 1e-12) continue;
      const double z = offset / den;
      // The scene's surface in front of the board (the hand, the object) hides it.
      if (!(z > 0.0) || (image.ideal_depth[i] > 0.0f && image.ideal_depth[i] < z)) continue;
      image.rgb[3 * i] = drawn[3 * i];
      image.rgb[3 * i + 1] = drawn[3 * i + 1];
      image.rgb[3 * i + 2] = drawn[3 * i + 2];
      if (board_depth[i] != 0) {
        image.ideal_depth[i] = static_cast<float>(z);
        image.cos_incidence[i] = static_cast<float>(std::abs(den) / ray.norm());
      }
    }
  }
  return noise.Apply(image.ideal_depth, image.cos_incidence, k, seed, frame, image.depth);
}

Status SimulateSession(const SimOptions& opt, const std::string& out, bool rgb, bool quiet, SimSummary* summary,
                       bool overwrite, const std::string& board_path) {
  calib::MarkerBoard board;
  std::string board_text;
  if (!board_path.empty()) {
    Result<calib::MarkerBoard> b = board::LoadBoardYaml(board_path);
    GW_RETURN_IF_ERROR(b.status());
    board = *b;
    Result<std::string> text = ReadFile(board_path);
    GW_RETURN_IF_ERROR(text.status());
    board_text = *text;
  }
  Result<DeploymentConfig> base = LoadDeployment("");
  GW_RETURN_IF_ERROR(base.status());
  sim::SequenceGenerator gen;
  DeploymentConfig cfg;
  GW_RETURN_IF_ERROR(MakeSimulation(opt, *base, gen, cfg));
  const sim::HandSetup& hand = gen.hand().setup();
  Result<std::string> urdf = ReadFile(hand.urdf_path);
  GW_RETURN_IF_ERROR(urdf.status());

  rec::SessionInfo info;
  info.object = opt.object;
  info.scenario = opt.kind;
  info.intrinsics = gen.intrinsics();
  info.depth_scale = gen.spec().depth_scale;
  info.distortion.assign(5, 0.0);
  info.urdf = *urdf;
  const HandModel& model = gen.hand().model();
  info.base_link = std::string(model.links()[static_cast<std::size_t>(model.root_link())].name.view());
  info.fingertip_links = hand.tip_links;
  info.palm_link = hand.palm_link;
  info.camera_T_base = gen.camera_T_base().matrix().cast<double>();
  for (std::size_t j = 0; j < gen.hand().num_joints(); ++j)
    info.joint_names.emplace_back(gen.hand().model().actuated_name(j));
  info.frames = static_cast<std::size_t>(gen.frames());
  info.has_rgb = rgb;
  info.has_truth = true;
  info.board_yaml = board_text;
  // can.log: the hand's joints as it would put them on the bus, one GW_JOINTS sample (default id
  // plan, counter = frame mod 256) at each frame's time; `replay --joints can` reads them back.
  const can::CanIdPlan plan;
  for (int i = 0; i < gen.frames(); ++i) {
    can::CanFrame frames[can::kMaxJointFrames];
    Result<std::size_t> n = can::EncodeJointSample(gen.joints(i), static_cast<std::uint8_t>(i), plan.joints, frames);
    if (!n.ok()) return Status(n.status().code(), "can.log, frame %d: %s", i, n.status().message());
    for (std::size_t k = 0; k < *n; ++k) {
      info.can.push_back(rec::ToCanRecord(frames[k], i / static_cast<double>(gen.spec().fps)));
    }
  }

  Result<std::unique_ptr<rec::SessionWriter>> writer = rec::CreateSession(out, overwrite);
  GW_RETURN_IF_ERROR(writer.status());
  GW_RETURN_IF_ERROR((*writer)->Begin(info));
  sim::SequenceFrame fr;
  rec::SessionFrame sf;
  Progress progress("sim", info.frames, quiet);
  // The board's noise as the scene's (sim/scene.cpp: its config, `noise` and the depth scale).
  sim::KinectNoiseConfig nc = gen.scene().config().noise_config;
  nc.enabled = gen.scene().config().noise;
  nc.depth_scale = gen.scene().config().depth_scale;
  sim::KinectNoise board_noise(nc);
  // The rig is float (the simulator's): its rotation made orthonormal in double first, so the
  // board's tags and plate are one plane (the change is ~1e-7 rad, far below what is measured).
  Eigen::Isometry3d camera_T_base(info.camera_T_base);
  camera_T_base.linear() = Eigen::Quaterniond(camera_T_base.linear()).normalized().toRotationMatrix();
  const Eigen::Isometry3d camera_T_board = camera_T_base * board.board_T_base.inverse();
  for (int i = 0; i < gen.frames(); ++i) {
    GW_RETURN_IF_ERROR(gen.Render(i, fr));
    if (!board_text.empty()) {
      const Status drawn = DrawBoardIntoFrame(board, camera_T_board, gen.intrinsics(), board_noise,
                                              gen.scene().config().seed, static_cast<std::uint32_t>(i), fr.image);
      if (!drawn.ok()) return Status(drawn.code(), "frame %d: %s", i, drawn.message());
    }
    sf.index = static_cast<std::size_t>(i);
    sf.timestamp = i / static_cast<double>(gen.spec().fps);
    sf.depth = fr.image.depth;
    if (rgb) sf.rgb = fr.image.rgb; else sf.rgb.clear();
    sf.joints = fr.joints;
    sf.has_truth = true;
    sf.truth = rec::FrameTruth{fr.truth.deformed, fr.truth.in_contact, fr.truth.in_hand};
    GW_RETURN_IF_ERROR((*writer)->Append(sf));
    progress.Update(static_cast<std::size_t>(i + 1));
  }
  GW_RETURN_IF_ERROR((*writer)->Finish());
  Summarize(gen, summary);
  return Status::Ok();
}

}  // namespace gw::host
