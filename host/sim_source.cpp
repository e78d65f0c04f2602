#include "host/sim_source.h"

namespace gw::host {

Status MakeSimulation(const SimOptions& opt, const DeploymentConfig& base,
                      sim::SequenceGenerator& gen, DeploymentConfig& out) {
  Result<sim::ObjectKind> object = sim::ParseObjectKind(opt.object);
  GW_RETURN_IF_ERROR(object.status());
  Result<sim::SequenceKind> kind = sim::ParseSequenceKind(opt.kind);
  GW_RETURN_IF_ERROR(kind.status());
  sim::SequenceSpec spec;
  spec.object = *object;
  spec.kind = *kind;
  spec.grasp = opt.grasp;
  spec.frames = opt.frames;
  spec.seed = opt.seed;
  spec.noise = opt.noise;
  GW_RETURN_IF_ERROR(gen.Init(spec));
  out = base;
  out.pipeline.intrinsics = gen.intrinsics();
  out.pipeline.depth_scale = spec.depth_scale;
  out.pipeline.camera_T_base = gen.camera_T_base();
  return Status::Ok();
}

}  // namespace gw::host
