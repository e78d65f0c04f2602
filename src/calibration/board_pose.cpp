#include "calibration/board_pose.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/SVD>

#include "geometry/sym_eigen3.h"

namespace gw::calib {

namespace {

using Mat6 = Eigen::Matrix<double, 6, 6>;
using Vec6 = Eigen::Matrix<double, 6, 1>;

struct Pinhole {
  double fx, fy, cx, cy;
};

struct Correspondences {
  std::array<Eigen::Vector3d, kMaxBoardCorners> board{};  // X, board frame
  std::array<Eigen::Vector2d, kMaxBoardCorners> pixel{};  // measured
  std::size_t n = 0;
};

// The board plane as a depth prior: n·p = d in the camera frame; residual weight per corner.
struct PlanePrior {
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  double offset = 0.0;
  double weight = 0.0;  // 0: no prior
};

Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d s;
  s << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return s;
}

Eigen::Matrix3d ExpSo3(const Eigen::Vector3d& w) {
  const double a = w.norm();
  if (a < 1e-12) return Eigen::Matrix3d::Identity() + Skew(w);
  return Eigen::AngleAxisd(a, w / a).toRotationMatrix();
}

Eigen::Vector2d Project(const Pinhole& k, const Eigen::Vector3d& p) {
  return {k.fx * p.x() / p.z() + k.cx, k.fy * p.y() / p.z() + k.cy};
}

// Cost (sum of squared weighted residuals), and optionally JᵀJ and Jᵀr, of pose (R, t) for the
// left perturbation p' = p + ω×p + ρ, δ = [ω; ρ]. Returns +inf when a corner is behind the
// camera (a pose the optimiser must not accept).
double Evaluate(const Pinhole& k, const Correspondences& c, const PlanePrior& plane,
                const Eigen::Matrix3d& r, const Eigen::Vector3d& t, Mat6* jtj, Vec6* jtr) {
  double cost = 0.0;
  if (jtj) jtj->setZero();
  if (jtr) jtr->setZero();
  for (std::size_t i = 0; i < c.n; ++i) {
    const Eigen::Vector3d p = r * c.board[i] + t;
    if (!(p.z() > 1e-9)) return std::numeric_limits<double>::infinity();
    const Eigen::Vector2d res = c.pixel[i] - Project(k, p);
    cost += res.squaredNorm();
    Eigen::Matrix<double, 3, 6> dp;  // dp/dδ
    dp.leftCols<3>() = -Skew(p);
    dp.rightCols<3>().setIdentity();
    if (jtj || jtr) {
      const double iz = 1.0 / p.z();
      Eigen::Matrix<double, 2, 3> dpi;
      dpi << k.fx * iz, 0, -k.fx * p.x() * iz * iz, 0, k.fy * iz, -k.fy * p.y() * iz * iz;
      const Eigen::Matrix<double, 2, 6> j = dpi * dp;
      if (jtj) jtj->noalias() += j.transpose() * j;
      if (jtr) jtr->noalias() += j.transpose() * res;
    }
    if (plane.weight > 0.0) {
      const double e = plane.weight * (plane.offset - plane.normal.dot(p));
      cost += e * e;
      const Eigen::Matrix<double, 1, 6> j = plane.weight * plane.normal.transpose() * dp;
      if (jtj) jtj->noalias() += j.transpose() * j;
      if (jtr) jtr->noalias() += j.transpose() * e;
    }
  }
  return cost;
}

struct Refined {
  Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  double cost = std::numeric_limits<double>::infinity();
};

// Levenberg–Marquardt on SE(3): (JᵀJ + λ diag(JᵀJ)) δ = Jᵀr, accepted when the cost falls.
Refined Refine(const Pinhole& k, const Correspondences& c, const PlanePrior& plane,
               Eigen::Matrix3d r, Eigen::Vector3d t, int iterations) {
  Mat6 jtj;
  Vec6 jtr;
  double cost = Evaluate(k, c, plane, r, t, &jtj, &jtr);
  double lambda = 1e-3;
  for (int it = 0; it < iterations && std::isfinite(cost); ++it) {
    Mat6 a = jtj;
    a.diagonal() += lambda * jtj.diagonal().cwiseMax(1e-9);
    const Vec6 d = a.ldlt().solve(jtr);
    if (!d.allFinite()) break;
    const Eigen::Matrix3d dr = ExpSo3(d.head<3>());
    const Eigen::Matrix3d r2 = dr * r;
    const Eigen::Vector3d t2 = dr * t + d.tail<3>();
    const double cost2 = Evaluate(k, c, plane, r2, t2, nullptr, nullptr);
    if (cost2 < cost) {
      const double drop = cost - cost2;
      r = r2;
      t = t2;
      cost = Evaluate(k, c, plane, r, t, &jtj, &jtr);
      lambda = std::max(lambda * 0.1, 1e-12);
      if (drop <= 1e-15 * (1.0 + cost) || d.norm() < 1e-14) break;
    } else {
      lambda *= 10.0;
      if (lambda > 1e12) break;
    }
  }
  // Re-orthonormalise (products of many small rotations drift by ~1e-16 per step).
  const Eigen::Quaterniond q(r);
  return {q.normalized().toRotationMatrix(), t, cost};
}

// The board points' best-fit plane: board_T_plane (origin at the centroid, z the normal).
// Returns false when the points are collinear (no plane to speak of).
bool BoardPlane(const Correspondences& c, Eigen::Isometry3d& board_T_plane) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < c.n; ++i) mean += c.board[i];
  mean /= static_cast<double>(c.n);
  Eigen::Matrix3d s = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < c.n; ++i) s += (c.board[i] - mean) * (c.board[i] - mean).transpose();
  const SymEigen3 e = SymmetricEigen3(s);
  if (!(e.values(1) > 1e-8 * e.values(2)) || !(e.values(2) > 0.0)) return false;
  Eigen::Matrix3d axes;
  axes.col(0) = e.vectors.col(2);
  axes.col(1) = e.vectors.col(1);
  axes.col(2) = axes.col(0).cross(axes.col(1));
  board_T_plane.setIdentity();
  board_T_plane.linear() = axes;
  board_T_plane.translation() = mean;
  return true;
}

// Similarity normalising 2D points to centroid 0, mean distance √2 (Hartley).
Eigen::Matrix3d Normaliser(const std::array<Eigen::Vector2d, kMaxBoardCorners>& pts, std::size_t n) {
  Eigen::Vector2d m = Eigen::Vector2d::Zero();
  for (std::size_t i = 0; i < n; ++i) m += pts[i];
  m /= static_cast<double>(n);
  double d = 0.0;
  for (std::size_t i = 0; i < n; ++i) d += (pts[i] - m).norm();
  d /= static_cast<double>(n);
  const double s = d > 0.0 ? std::sqrt(2.0) / d : 1.0;
  Eigen::Matrix3d t;
  t << s, 0, -s * m.x(), 0, s, -s * m.y(), 0, 0, 1;
  return t;
}

// Homography plane (a, b) -> normalised image (x, y), by the DLT on AᵀA (9x9, fixed size).
// Returns false when the 9x9 system has no well-separated null vector.
bool Homography(const std::array<Eigen::Vector2d, kMaxBoardCorners>& plane,
                const std::array<Eigen::Vector2d, kMaxBoardCorners>& image, std::size_t n,
                Eigen::Matrix3d& h) {
  const Eigen::Matrix3d tp = Normaliser(plane, n);
  const Eigen::Matrix3d ti = Normaliser(image, n);
  Eigen::Matrix<double, 9, 9> ata = Eigen::Matrix<double, 9, 9>::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d a = tp * plane[i].homogeneous();
    const Eigen::Vector3d x = ti * image[i].homogeneous();
    Eigen::Matrix<double, 9, 1> r1, r2;
    r1 << a.x(), a.y(), 1, 0, 0, 0, -x.x() * a.x(), -x.x() * a.y(), -x.x();
    r2 << 0, 0, 0, a.x(), a.y(), 1, -x.y() * a.x(), -x.y() * a.y(), -x.y();
    ata.noalias() += r1 * r1.transpose() + r2 * r2.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 9, 9>> es(ata);
  if (es.info() != Eigen::Success) return false;
  // A rank below 8 (collinear points) leaves two (near-)null vectors.
  if (!(es.eigenvalues()(1) > 1e-10 * es.eigenvalues()(8))) return false;
  const Eigen::Matrix<double, 9, 1> v = es.eigenvectors().col(0);
  Eigen::Matrix3d hn;
  hn << v(0), v(1), v(2), v(3), v(4), v(5), v(6), v(7), v(8);
  h = ti.inverse() * hn * tp;
  return h.allFinite();
}

Eigen::Matrix3d NearestRotation(const Eigen::Matrix3d& m) {
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  d(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0 : 1.0;
  return svd.matrixU() * d * svd.matrixV().transpose();
}

// Points (2D, image) collinear: the scatter's smaller eigenvalue vanishes next to the larger.
bool Collinear2(const std::array<Eigen::Vector2d, kMaxBoardCorners>& pts, std::size_t n) {
  Eigen::Vector2d m = Eigen::Vector2d::Zero();
  for (std::size_t i = 0; i < n; ++i) m += pts[i];
  m /= static_cast<double>(n);
  Eigen::Matrix2d s = Eigen::Matrix2d::Zero();
  for (std::size_t i = 0; i < n; ++i) s += (pts[i] - m) * (pts[i] - m).transpose();
  const double tr = s.trace(), det = s.determinant();
  const double disc = std::sqrt(std::max(0.0, 0.25 * tr * tr - det));
  const double lo = 0.5 * tr - disc, hi = 0.5 * tr + disc;
  return !(hi > 0.0) || !(lo > 1e-8 * hi);
}

// Point in the convex quad q (either winding).
bool InQuad(const std::array<Eigen::Vector2d, 4>& q, double u, double v) {
  int sign = 0;
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector2d a = q[i], b = q[(i + 1) & 3];
    const double cr = (b.x() - a.x()) * (v - a.y()) - (b.y() - a.y()) * (u - a.x());
    const int s = cr > 0 ? 1 : (cr < 0 ? -1 : 0);
    if (s == 0) continue;
    if (sign == 0) sign = s;
    if (s != sign) return false;
  }
  return true;
}

struct PlaneFit {
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  double offset = 0.0;
  std::size_t points = 0;
  double rms = 0.0;
};

// The board plane from the depth pixels inside the detected tags (each quad shrunk by 15 %
// towards its centre: depth at the tag's outline mixes board and background). Least squares by
// moments (no storage), then once more with the points beyond 3 RMS (at least 3 mm) left out.
PlaneFit FitDepthPlane(const Pinhole& k, const Intrinsics& ki, std::span<const TagDetection> tags,
                       const DepthView& depth) {
  std::array<std::array<Eigen::Vector2d, 4>, kMaxBoardTags> quads{};
  for (std::size_t i = 0; i < tags.size(); ++i) {
    Eigen::Vector2d c = Eigen::Vector2d::Zero();
    for (const auto& p : tags[i].corners) c += 0.25 * p;
    for (int j = 0; j < 4; ++j) quads[i][j] = c + 0.85 * (tags[i].corners[j] - c);
  }
  const int w = ki.width, h = ki.height;
  PlaneFit fit;
  for (int pass = 0; pass < 2; ++pass) {
    const double gate = std::max(3.0 * fit.rms, 0.003);
    Eigen::Vector3d origin = Eigen::Vector3d::Zero();
    bool have_origin = false;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    Eigen::Matrix3d sum2 = Eigen::Matrix3d::Zero();
    std::size_t count = 0;
    for (std::size_t i = 0; i < tags.size(); ++i) {
      const auto& q = quads[i];
      double u0 = q[0].x(), u1 = q[0].x(), v0 = q[0].y(), v1 = q[0].y();
      for (const auto& p : q) {
        u0 = std::min(u0, p.x()); u1 = std::max(u1, p.x());
        v0 = std::min(v0, p.y()); v1 = std::max(v1, p.y());
      }
      const int ua = std::max(0, static_cast<int>(std::ceil(u0))), ub = std::min(w - 1, static_cast<int>(std::floor(u1)));
      const int va = std::max(0, static_cast<int>(std::ceil(v0))), vb = std::min(h - 1, static_cast<int>(std::floor(v1)));
      for (int v = va; v <= vb; ++v) {
        for (int u = ua; u <= ub; ++u) {
          if (!InQuad(q, u, v)) continue;
          const std::uint16_t raw = depth.depth[static_cast<std::size_t>(v) * w + u];
          if (raw == 0) continue;
          const double z = raw / static_cast<double>(depth.depth_scale);
          const Eigen::Vector3d p((u - k.cx) * z / k.fx, (v - k.cy) * z / k.fy, z);
          if (pass == 1 && std::abs(fit.normal.dot(p) - fit.offset) > gate) continue;
          if (!have_origin) {
            origin = p;  // moments about a nearby point: no cancellation in double
            have_origin = true;
          }
          const Eigen::Vector3d d = p - origin;
          sum += d;
          sum2 += d * d.transpose();
          ++count;
        }
      }
    }
    if (count < 3) return PlaneFit{};
    const Eigen::Vector3d mean = sum / static_cast<double>(count);
    const Eigen::Matrix3d cov = sum2 / static_cast<double>(count) - mean * mean.transpose();
    const SymEigen3 e = SymmetricEigen3(cov);
    Eigen::Vector3d n = e.vectors.col(0);
    const Eigen::Vector3d centroid = origin + mean;
    if (n.dot(centroid) < 0.0) n = -n;  // away from the camera
    fit.normal = n;
    fit.offset = n.dot(centroid);
    fit.points = count;
    fit.rms = std::sqrt(std::max(0.0, e.values(0)));
  }
  return fit;
}

Status CheckInputs(const Intrinsics& k, const MarkerBoard& board, std::span<const TagDetection> tags,
                   const DepthView* depth) {
  if (!std::isfinite(k.fx) || !std::isfinite(k.fy) || !std::isfinite(k.cx) || !std::isfinite(k.cy) ||
      !(k.fx > 0.0f) || !(k.fy > 0.0f)) {
    return InvalidArgument("board pose: intrinsics must be finite with fx, fy > 0");
  }
  GW_RETURN_IF_ERROR(ValidateBoard(board));
  if (tags.empty()) return InvalidArgument("board pose: no tags detected (fewer than 4 corners)");
  if (tags.size() > kMaxBoardTags) {
    return InvalidArgument("board pose: %zu tags, at most %zu", tags.size(), kMaxBoardTags);
  }
  for (std::size_t i = 0; i < tags.size(); ++i) {
    if (FindBoardTag(board, tags[i].id) < 0) {
      return InvalidArgument("board pose: tag %d is not on the board", tags[i].id);
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (tags[j].id == tags[i].id) return InvalidArgument("board pose: tag %d detected twice", tags[i].id);
    }
    for (const auto& p : tags[i].corners) {
      if (!p.allFinite()) return InvalidArgument("board pose: tag %d has a non-finite corner", tags[i].id);
    }
  }
  if (depth) {
    if (depth->depth.size() != static_cast<std::size_t>(k.width) * k.height) {
      return InvalidArgument("board pose: depth has %zu values, expected %u x %u", depth->depth.size(),
                             static_cast<unsigned>(k.width), static_cast<unsigned>(k.height));
    }
    if (!std::isfinite(depth->depth_scale) || !(depth->depth_scale > 0.0f)) {
      return InvalidArgument("board pose: depth_scale must be finite and > 0");
    }
  }
  return Status::Ok();
}

double Rms(double cost, std::size_t corners) { return std::sqrt(cost / static_cast<double>(corners)); }

}  // namespace

Eigen::Vector2d ProjectPinhole(const Intrinsics& k, const Eigen::Vector3d& p) {
  return Project(Pinhole{k.fx, k.fy, k.cx, k.cy}, p);
}

Eigen::Isometry3d CameraTBase(const BoardPose& pose, const MarkerBoard& board) {
  return pose.camera_T_board * board.board_T_base;
}

Result<BoardPose> EstimateBoardPose(const Intrinsics& ki, const MarkerBoard& board,
                                    std::span<const TagDetection> tags, const BoardPoseOptions& options,
                                    const DepthView* depth) {
  GW_RETURN_IF_ERROR(CheckInputs(ki, board, tags, depth));
  const Pinhole k{ki.fx, ki.fy, ki.cx, ki.cy};

  Correspondences c;
  for (const TagDetection& d : tags) {
    const BoardTag& tag = board.tags[static_cast<std::size_t>(FindBoardTag(board, d.id))];
    for (int i = 0; i < 4; ++i) {
      c.board[c.n] = tag.board_T_tag * TagCorner(board.tag_size, i);
      c.pixel[c.n] = d.corners[static_cast<std::size_t>(i)];
      ++c.n;
    }
  }
  if (Collinear2(c.pixel, c.n)) return InvalidArgument("board pose: the corners are collinear in the image");
  Eigen::Isometry3d board_T_plane;
  if (!BoardPlane(c, board_T_plane)) return InvalidArgument("board pose: the corners are collinear on the board");

  // Step 2: homography from the board's plane (a, b) to normalised image coordinates.
  std::array<Eigen::Vector2d, kMaxBoardCorners> ab{}, xy{};
  const Eigen::Isometry3d plane_T_board = board_T_plane.inverse();
  for (std::size_t i = 0; i < c.n; ++i) {
    ab[i] = (plane_T_board * c.board[i]).head<2>();
    xy[i] = {(c.pixel[i].x() - k.cx) / k.fx, (c.pixel[i].y() - k.cy) / k.fy};
  }
  Eigen::Matrix3d h;
  if (!Homography(ab, xy, c.n, h)) return InvalidArgument("board pose: degenerate corners (no homography)");
  // H ∝ [r1 r2 t] (plane frame -> camera); the scale makes |r1|, |r2| ≈ 1 and puts t in front.
  double s = 2.0 / (h.col(0).norm() + h.col(1).norm());
  if (h(2, 2) * s < 0.0) s = -s;
  Eigen::Matrix3d rp;
  rp.col(0) = s * h.col(0);
  rp.col(1) = s * h.col(1);
  rp.col(2) = rp.col(0).cross(rp.col(1));
  Eigen::Isometry3d camera_T_plane = Eigen::Isometry3d::Identity();
  camera_T_plane.linear() = NearestRotation(rp);
  camera_T_plane.translation() = s * h.col(2);
  if (!(camera_T_plane.translation().z() > 0.0) || !camera_T_plane.matrix().allFinite()) {
    return FailedPrecondition("board pose: the homography puts the board behind the camera");
  }
  const Eigen::Isometry3d init = camera_T_plane * plane_T_board;

  // Step 3: the mirrored candidate. Under weak perspective along the line of sight v, a planar
  // target posed R and posed D_v R P (D_v = I − 2vvᵀ reflects the camera frame through the plane
  // ⊥ v; P = I − 2mmᵀ reflects the board frame through its own plane, normal m) projects to the
  // same image: offsets within the plane are mirrored along v only. The centroid stays put.
  PlanePrior none;
  const Refined first = Refine(k, c, none, init.linear(), init.translation(), options.max_iterations);
  Refined second;
  if (options.try_mirrored) {
    const Eigen::Vector3d centroid_b = board_T_plane.translation();
    const Eigen::Vector3d m = board_T_plane.linear().col(2);
    const Eigen::Vector3d centroid_c = first.r * centroid_b + first.t;
    const Eigen::Vector3d v = centroid_c.normalized();
    const Eigen::Matrix3d dv = Eigen::Matrix3d::Identity() - 2.0 * v * v.transpose();
    const Eigen::Matrix3d pm = Eigen::Matrix3d::Identity() - 2.0 * m * m.transpose();
    const Eigen::Matrix3d r2 = dv * first.r * pm;
    const Eigen::Vector3d t2 = centroid_c - r2 * centroid_b;
    second = Refine(k, c, none, r2, t2, options.max_iterations);
    // The same minimum reached twice is no alternative.
    const double angle = Eigen::AngleAxisd(second.r * first.r.transpose()).angle();
    if (angle < 1e-6) second = Refined{};
  }
  if (!std::isfinite(first.cost)) return FailedPrecondition("board pose: the optimisation diverged");
  Refined best = first, other = second;
  if (second.cost < first.cost) std::swap(best, other);

  BoardPose out;
  // Step 4 with depth: the candidate whose board normal agrees with the depth plane, refined
  // with the plane as a prior. Its residuals are the corners' distances to the depth plane,
  // each weighted σ_px / (σ_plane √N), so that together they weigh as one measurement of the
  // board's distance with σ_plane against the N corners' pixels.
  if (depth) {
    const PlaneFit fit = FitDepthPlane(k, ki, tags, *depth);
    if (fit.points >= options.min_plane_points) {
      const Eigen::Vector3d m = board_T_plane.linear().col(2);
      const auto agree = [&](const Refined& r) { return std::isfinite(r.cost) ? std::abs((r.r * m).dot(fit.normal)) : -1.0; };
      if (agree(other) > agree(best)) std::swap(best, other);
      const double sigma_px = std::max(0.05, std::sqrt(best.cost / std::max(1.0, 2.0 * static_cast<double>(c.n) - 6.0)));
      PlanePrior prior;
      prior.normal = fit.normal;
      prior.offset = fit.offset;
      prior.weight = sigma_px / (std::max(options.plane_sigma_m, 1e-6) * std::sqrt(static_cast<double>(c.n)));
      const Refined constrained = Refine(k, c, prior, best.r, best.t, options.max_iterations);
      if (std::isfinite(constrained.cost)) {
        best = constrained;
        out.used_depth_plane = true;
      }
      out.plane_points = fit.points;
      out.plane_rms_m = fit.rms;
      out.plane_normal = fit.normal;
      out.plane_offset_m = fit.offset;
      // The covariance below includes the prior rows (jtj from Evaluate with the prior).
      if (out.used_depth_plane) none = prior;
    }
  }

  // Step 5: residuals and covariance at the optimum.
  Mat6 jtj;
  Vec6 jtr;
  Evaluate(k, c, none, best.r, best.t, &jtj, &jtr);
  double pixel_cost = 0.0;
  for (std::size_t i = 0; i < c.n; ++i) {
    const Eigen::Vector2d e = c.pixel[i] - Project(k, best.r * c.board[i] + best.t);
    out.corner_error_px[i] = e.norm();
    pixel_cost += e.squaredNorm();
  }
  out.corner_count = c.n;
  out.rms_px = Rms(pixel_cost, c.n);
  const double dof = std::max(1.0, 2.0 * static_cast<double>(c.n) - 6.0);
  out.sigma_px = std::sqrt(pixel_cost / dof);
  // With a prior its rows were weighted for σ_px of the image-only fit; the covariance scales
  // them with the σ estimated here (they are close).
  const Mat6 cov_delta = out.sigma_px * out.sigma_px * jtj.ldlt().solve(Mat6::Identity());
  // δ = [ω; ρ] -> [ω; t]: t' = Exp(ω)t + ρ ≈ t + ω×t + ρ, so dt = −[t]× ω + ρ.
  Mat6 g = Mat6::Identity();
  g.block<3, 3>(3, 0) = -Skew(best.t);
  out.covariance = g * cov_delta * g.transpose();
  out.camera_T_board.setIdentity();
  out.camera_T_board.linear() = best.r;
  out.camera_T_board.translation() = best.t;
  if (std::isfinite(other.cost)) {
    out.alternative.setIdentity();
    out.alternative.linear() = other.r;
    out.alternative.translation() = other.t;
    out.alternative_rms_px = Rms(other.cost, c.n);
  }
  if (!out.camera_T_board.matrix().allFinite() || !out.covariance.allFinite()) {
    return FailedPrecondition("board pose: the optimisation diverged");
  }
  return out;
}

}  // namespace gw::calib
