#include "host/sim_source.h"

namespace gw::host {

Status MakeSimulation(const SimOptions& opt, const DeploymentConfig& base,
                      sim::SequenceGenerator& gen, DeploymentConfig& out) {
  Result<sim::ObjectKind> object = sim::ParseObjectKind(opt.object);
  GW_RETURN_IF_ERROR(object.status());
  Result<sim::SequenceKind> kind = sim::ParseSequenceKind(opt.kind);
  GW_RETURN_IF_ERROR(kind.status());
  Result<sim::HandKind> hand = sim::ParseHandKind(opt.hand);
  GW_RETURN_IF_ERROR(hand.status());
  sim::SequenceSpec spec;
  spec.object = *object;
  spec.kind = *kind;
  spec.hand = *hand;
  spec.grasp = opt.grasp;
  spec.frames = opt.frames;
  spec.seed = opt.seed;
  spec.noise = opt.noise;
  spec.size_scale = opt.size_scale;
  spec.stiffness = opt.stiffness;
  spec.scene.camera_distance = opt.camera_distance;
  spec.scene.camera_elevation_deg = opt.camera_elevation_deg;
  spec.scene.camera_azimuth_deg = opt.camera_azimuth_deg;
  spec.scene.focal = opt.focal;
  spec.scene.principal_offset_u = opt.principal_offset_u;
  spec.scene.principal_offset_v = opt.principal_offset_v;
  GW_RETURN_IF_ERROR(gen.Init(spec));
  out = base;
  // The simulated hand's own model (the base's hand is the deployment's, e.g. the Allegro).
  const sim::HandSetup setup = sim::DefaultHandSetup(spec.hand);
  out.urdf_path = setup.urdf_path;
  out.fingertip_links = setup.tip_links;
  out.palm_link = setup.palm_link;
  out.pipeline.intrinsics = gen.intrinsics();
  out.pipeline.depth_scale = spec.depth_scale;
  out.pipeline.camera_T_base = gen.camera_T_base();
  return Status::Ok();
}

}  // namespace gw::host
