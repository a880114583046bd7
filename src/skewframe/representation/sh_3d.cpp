// Real spherical harmonics of bands 2 and 4 as homogeneous polynomials (standard real
// basis, e.g. the tables of Sloan / Wikipedia "Table of spherical harmonics"), their
// gradients by forward automatic differentiation (Eigen's AutoDiff module), and band-4
// rotations. Used by the 3D frame coefficients of Desobry et al. Eq. 9.
#include "skewframe/representation/sh_3d.h"

#include <Eigen/Dense>
#include <cmath>
#include <unsupported/Eigen/AutoDiff>

namespace skewframe {

namespace {

const double kPiD = 3.14159265358979323846;

template <class T>
void eval2(const T& x, const T& y, const T& z, T* out) {
  const double a = 0.5 * std::sqrt(15.0 / kPiD), b = 0.25 * std::sqrt(5.0 / kPiD),
               c = 0.25 * std::sqrt(15.0 / kPiD);
  out[0] = a * x * y;
  out[1] = a * y * z;
  out[2] = b * (2.0 * z * z - x * x - y * y);
  out[3] = a * x * z;
  out[4] = c * (x * x - y * y);
}

template <class T>
void eval4(const T& x, const T& y, const T& z, T* out) {
  const T x2 = x * x, y2 = y * y, z2 = z * z, r2 = x2 + y2 + z2;
  out[0] = (0.75 * std::sqrt(35.0 / kPiD)) * x * y * (x2 - y2);
  out[1] = (0.75 * std::sqrt(35.0 / (2 * kPiD))) * y * z * (3.0 * x2 - y2);
  out[2] = (0.75 * std::sqrt(5.0 / kPiD)) * x * y * (7.0 * z2 - r2);
  out[3] = (0.75 * std::sqrt(5.0 / (2 * kPiD))) * y * z * (7.0 * z2 - 3.0 * r2);
  out[4] = (3.0 / 16.0 * std::sqrt(1.0 / kPiD)) * (35.0 * z2 * z2 - 30.0 * z2 * r2 + 3.0 * r2 * r2);
  out[5] = (0.75 * std::sqrt(5.0 / (2 * kPiD))) * x * z * (7.0 * z2 - 3.0 * r2);
  out[6] = (3.0 / 8.0 * std::sqrt(5.0 / kPiD)) * (x2 - y2) * (7.0 * z2 - r2);
  out[7] = (0.75 * std::sqrt(35.0 / (2 * kPiD))) * x * z * (x2 - 3.0 * y2);
  out[8] = (3.0 / 16.0 * std::sqrt(35.0 / kPiD)) * (x2 * (x2 - 3.0 * y2) - y2 * (3.0 * x2 - y2));
}

using AD = Eigen::AutoDiffScalar<Eigen::Vector3d>;

}  // namespace

Vec5 sh2(const Vec3& p) {
  Vec5 v;
  eval2(p.x(), p.y(), p.z(), v.data());
  return v;
}

Vec9 sh4(const Vec3& p) {
  Vec9 v;
  eval4(p.x(), p.y(), p.z(), v.data());
  return v;
}

void sh2_with_gradient(const Vec3& p, Vec5& value, Mat53& J) {
  const AD x(p.x(), 3, 0), y(p.y(), 3, 1), z(p.z(), 3, 2);
  AD out[5];
  eval2(x, y, z, out);
  for (int i = 0; i < 5; ++i) { value[i] = out[i].value(); J.row(i) = out[i].derivatives().transpose(); }
}

void sh4_with_gradient(const Vec3& p, Vec9& value, Mat93& J) {
  const AD x(p.x(), 3, 0), y(p.y(), 3, 1), z(p.z(), 3, 2);
  AD out[9];
  eval4(x, y, z, out);
  for (int i = 0; i < 9; ++i) { value[i] = out[i].value(); J.row(i) = out[i].derivatives().transpose(); }
}

FrameCoefficients3D frame_coefficients_3d(const std::array<Vec3, 3>& f) {
  return {sh2(f[0]) + sh2(f[1]) + sh2(f[2]), sh4(f[0]) + sh4(f[1]) + sh4(f[2])};
}

namespace {
struct Band4Fit {
  Eigen::Matrix<double, 3, 25> points;
  Eigen::Matrix<double, 25, 9> pinv;  // A^+ = A^T (A A^T)^-1, A = [sh4(p_k)] (9 x 25)
  Band4Fit() {
    Eigen::Matrix<double, 9, 25> A;
    for (int k = 0; k < 25; ++k) {
      // Fibonacci sphere directions: generic enough for a full-rank fit.
      const double zz = 1 - 2 * (k + 0.5) / 25, r = std::sqrt(1 - zz * zz);
      const double phi = k * kPiD * (3 - std::sqrt(5.0));
      points.col(k) = Vec3(r * std::cos(phi), r * std::sin(phi), zz);
      A.col(k) = sh4(points.col(k));
    }
    const Eigen::Matrix<double, 9, 9> AAt = A * A.transpose();
    pinv = (AAt.ldlt().solve(A)).transpose();
  }
};
}  // namespace

Mat9 band4_rotation(const Eigen::Matrix3d& Q) {
  static const Band4Fit fit;
  Eigen::Matrix<double, 9, 25> B;
  for (int k = 0; k < 25; ++k) B.col(k) = sh4(Q * fit.points.col(k));
  return B * fit.pinv;
}

Vec9 reference_octahedral_band4() {
  return sh4(Vec3::UnitX()) + sh4(Vec3::UnitY()) + sh4(Vec3::UnitZ());
}

}  // namespace skewframe
