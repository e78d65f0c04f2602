#include "geometry/sym_eigen3.h"

#include <cmath>
#include <utility>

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

}  // namespace gw
