#include "geometry/sym_eigen3.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include <Eigen/Geometry>

namespace gw {

namespace {

constexpr int kMaxSweeps = 32;

// Cyclic Jacobi on the symmetric matrix m (full storage, kept symmetric). If v is non-null it
// accumulates the rotations (columns = eigenvectors). On return the diagonal of m holds the
// eigenvalues (unsorted).
void Jacobi(Eigen::Matrix3d& m, Eigen::Matrix3d* v) {
  constexpr int kPairs[3][2] = {{0, 1}, {0, 2}, {1, 2}};
  for (int sweep = 0; sweep < kMaxSweeps; ++sweep) {
    bool rotated = false;
    for (const auto& pq : kPairs) {
      const int p = pq[0], q = pq[1];
      const double apq = m(p, q);
      const double app = m(p, p), aqq = m(q, q);
      // Negligible against both diagonal entries it couples: dropping it perturbs each eigenvalue
      // by O(apq^2 / gap), far below double rounding (Demmel-Veselic style relative criterion).
      if (std::abs(apq) <= 1e-18 * (std::abs(app) + std::abs(aqq)) || apq == 0.0) {
        m(p, q) = m(q, p) = 0.0;
        continue;
      }
      rotated = true;
      // Rotation angle phi with cot(2 phi) = theta; t = tan(phi) is the smaller root of
      // t^2 + 2 t theta - 1 = 0 (|phi| <= pi/4, stable).
      const double theta = (aqq - app) / (2.0 * apq);
      double t;
      if (std::abs(theta) > 1e150) {
        t = 0.5 / theta;
      } else {
        t = (theta >= 0.0 ? 1.0 : -1.0) / (std::abs(theta) + std::sqrt(theta * theta + 1.0));
      }
      const double c = 1.0 / std::sqrt(t * t + 1.0);
      const double s = t * c;
      // m <- J^T m J with J the identity except J_pp = J_qq = c, J_pq = s, J_qp = -s.
      const int r = 3 - p - q;  // the remaining index
      const double arp = m(r, p), arq = m(r, q);
      m(p, p) = app - t * apq;
      m(q, q) = aqq + t * apq;
      m(p, q) = m(q, p) = 0.0;
      m(r, p) = m(p, r) = c * arp - s * arq;
      m(r, q) = m(q, r) = s * arp + c * arq;
      if (v != nullptr) {
        for (int k = 0; k < 3; ++k) {
          const double vkp = (*v)(k, p), vkq = (*v)(k, q);
          (*v)(k, p) = c * vkp - s * vkq;
          (*v)(k, q) = s * vkp + c * vkq;
        }
      }
    }
    if (!rotated) break;
  }
}

Eigen::Matrix3d Symmetrized(const Eigen::Matrix3d& a) {
  Eigen::Matrix3d m = a;
  m(1, 0) = a(0, 1);
  m(2, 0) = a(0, 2);
  m(2, 1) = a(1, 2);
  return m;
}

}  // namespace

SymEigen3 SymmetricEigen3(const Eigen::Matrix3d& a) {
  Eigen::Matrix3d m = Symmetrized(a);
  Eigen::Matrix3d v = Eigen::Matrix3d::Identity();
  Jacobi(m, &v);
  SymEigen3 out;
  int order[3] = {0, 1, 2};
  // Three-element insertion sort, ascending by eigenvalue.
  for (int i = 1; i < 3; ++i) {
    for (int j = i; j > 0 && m(order[j], order[j]) < m(order[j - 1], order[j - 1]); --j) {
      std::swap(order[j], order[j - 1]);
    }
  }
  for (int i = 0; i < 3; ++i) {
    out.values(i) = m(order[i], order[i]);
    out.vectors.col(i) = v.col(order[i]);
  }
  return out;
}

Eigen::Vector3d SymmetricEigenvalues3(const Eigen::Matrix3d& a) {
  Eigen::Matrix3d m = Symmetrized(a);
  Jacobi(m, nullptr);
  Eigen::Vector3d d(m(0, 0), m(1, 1), m(2, 2));
  if (d(1) < d(0)) std::swap(d(0), d(1));
  if (d(2) < d(1)) std::swap(d(1), d(2));
  if (d(1) < d(0)) std::swap(d(0), d(1));
  return d;
}

Eigen::Vector3d SmallestEigenvector3(const Eigen::Matrix3d& a) {
  const double a00 = a(0, 0), a11 = a(1, 1), a22 = a(2, 2);
  const double a01 = a(0, 1), a02 = a(0, 2), a12 = a(1, 2);
  const double p1 = a01 * a01 + a02 * a02 + a12 * a12;
  const double q = (a00 + a11 + a22) / 3.0;
  const double b00 = a00 - q, b11 = a11 - q, b22 = a22 - q;
  const double p2 = b00 * b00 + b11 * b11 + b22 * b22 + 2.0 * p1;
  if (!(p2 > 0.0)) return SymmetricEigen3(a).vectors.col(0);  // a multiple of I (or not finite)
  const double p = std::sqrt(p2 / 6.0);
  // det(B) / 2 with B = (a - qI) / p: the cosine of three times the angle of the roots.
  const double det = b00 * (b11 * b22 - a12 * a12) - a01 * (a01 * b22 - a12 * a02) + a02 * (a01 * a12 - b11 * a02);
  const double r = std::clamp(det / (2.0 * p * p * p), -1.0, 1.0);
  const double phi = std::acos(r) / 3.0;
  constexpr double kTwoThirdsPi = 2.0943951023931954923;
  const double lambda = q + 2.0 * p * std::cos(phi + kTwoThirdsPi);  // the smallest root
  const Eigen::Vector3d r0(a00 - lambda, a01, a02), r1(a01, a11 - lambda, a12), r2(a02, a12, a22 - lambda);
  const Eigen::Vector3d c01 = r0.cross(r1), c02 = r0.cross(r2), c12 = r1.cross(r2);
  const double n01 = c01.squaredNorm(), n02 = c02.squaredNorm(), n12 = c12.squaredNorm();
  const Eigen::Vector3d& c = n01 >= n02 ? (n01 >= n12 ? c01 : c12) : (n02 >= n12 ? c02 : c12);
  const double n = std::max(n01, std::max(n02, n12));
  // |c| is about (λ_mid − λ_min)(λ_max − λ_min); against p² (the spread squared) below 1e-12,
  // the gap is below ~1e-6 of the spread: rounding decides the direction, Jacobi does not.
  if (!(n > 1e-24 * p2 * p2)) return SymmetricEigen3(a).vectors.col(0);
  return c / std::sqrt(n);
}

}  // namespace gw
