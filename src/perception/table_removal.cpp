#include "perception/table_removal.h"

namespace gw {

Status ValidateTableConfig(const TableConfig& c) {
  if (c.ransac.iterations < 1 || c.ransac.iterations > 100000) return InvalidArgument("table: ransac iterations %d not in [1,100000]", c.ransac.iterations);
  if (!(c.ransac.threshold > 0.0f) || c.ransac.threshold > 0.1f) return InvalidArgument("table: ransac threshold must be in (0, 0.1] m");
  if (!(c.ransac.confidence >= 0.0f) || !(c.ransac.confidence < 1.0f)) return InvalidArgument("table: confidence must be in [0, 1)");
  if (!(c.min_fraction >= 0.0f) || c.min_fraction > 1.0f) return InvalidArgument("table: min_fraction must be in [0,1]");
  if (!(c.keep_above >= 0.0f) || c.keep_above > 0.1f) return InvalidArgument("table: keep_above must be in [0, 0.1] m");
  if (c.reuse_frames < 0 || c.reuse_frames > 1000) return InvalidArgument("table: reuse_frames must be in [0, 1000]");
  return Status::Ok();
}

Result<TableResult> RemoveTable(const TableConfig& cfg, Vector<Point>& points) {
  GW_RETURN_IF_ERROR(ValidateTableConfig(cfg));
  TableResult out;
  std::size_t inliers = 0;
  Result<Plane> fit = FitPlaneRansac(points.span(), cfg.ransac, &inliers);
  if (!fit.ok()) {
    if (fit.status().code() == StatusCode::kUnavailable) return out;  // no table in view
    return fit.status();
  }
  if (static_cast<float>(inliers) < cfg.min_fraction * static_cast<float>(points.size())) return out;
  Plane plane = *fit;
  if (plane.d < 0.0f) {  // camera at the origin: make n·0 + d > 0
    plane.normal = -plane.normal;
    plane.d = -plane.d;
  }
  const float cut = cfg.ransac.threshold + cfg.keep_above;
  std::size_t kept = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (plane.normal.dot(points[i].p) + plane.d > cut) points[kept++] = points[i];
  }
  out.found = true;
  out.plane = plane;
  out.removed = points.size() - kept;
  points.truncate(kept);
  return out;
}

}  // namespace gw
