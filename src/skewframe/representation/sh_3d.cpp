// Real spherical harmonics of bands 2 and 4 as homogeneous polynomials (standard real
// basis, e.g. the tables of Sloan / Wikipedia "Table of spherical harmonics"), their
// Jacobians, and band-4 rotations. Used by the 3D frame coefficients of Desobry et al.
// Eq. 9. The Jacobians are closed-form partial derivatives of the same polynomials
// (eval2 / eval4), differentiated by hand; the values returned with them are eval2 /
// eval4's, bit for bit those of sh2 / sh4. They are written by hand because they are on
// the 3D optimizer's hot path (energy gradient, Gauss-Newton model), where they are
// cheaper than Eigen's AutoDiff.
#include "skewframe/representation/sh_3d.h"

#include <Eigen/Dense>
#include <cmath>

namespace skewframe {

namespace {

const double kPiD = 3.14159265358979323846;

// Normalisation constants, shared by the values and their derivatives. Built as a local
// object in each function (no namespace-scope dynamic initialisation); the compiler folds
// the square roots of literals.
struct Band2Constants {
  const double a = 0.5 * std::sqrt(15.0 / kPiD);   // Y2,-2  Y2,-1  Y2,1
  const double b = 0.25 * std::sqrt(5.0 / kPiD);   // Y2,0
  const double c = 0.25 * std::sqrt(15.0 / kPiD);  // Y2,2
};
struct Band4Constants {
  const double k0 = 0.75 * std::sqrt(35.0 / kPiD);        // Y4,-4
  const double k1 = 0.75 * std::sqrt(35.0 / (2 * kPiD));  // Y4,-3  Y4,3
  const double k2 = 0.75 * std::sqrt(5.0 / kPiD);         // Y4,-2
  const double k3 = 0.75 * std::sqrt(5.0 / (2 * kPiD));   // Y4,-1  Y4,1
  const double k4 = 3.0 / 16.0 * std::sqrt(1.0 / kPiD);   // Y4,0
  const double k6 = 3.0 / 8.0 * std::sqrt(5.0 / kPiD);    // Y4,2
  const double k8 = 3.0 / 16.0 * std::sqrt(35.0 / kPiD);  // Y4,4
};

void eval2(double x, double y, double z, double* out) {
  const Band2Constants k;
  out[0] = k.a * x * y;
  out[1] = k.a * y * z;
  out[2] = k.b * (2.0 * z * z - x * x - y * y);
  out[3] = k.a * x * z;
  out[4] = k.c * (x * x - y * y);
}

void eval4(double x, double y, double z, double* out) {
  const Band4Constants k;
  const double x2 = x * x, y2 = y * y, z2 = z * z, r2 = x2 + y2 + z2;
  out[0] = k.k0 * x * y * (x2 - y2);
  out[1] = k.k1 * y * z * (3.0 * x2 - y2);
  out[2] = k.k2 * x * y * (7.0 * z2 - r2);
  out[3] = k.k3 * y * z * (7.0 * z2 - 3.0 * r2);
  out[4] = k.k4 * (35.0 * z2 * z2 - 30.0 * z2 * r2 + 3.0 * r2 * r2);
  out[5] = k.k3 * x * z * (7.0 * z2 - 3.0 * r2);
  out[6] = k.k6 * (x2 - y2) * (7.0 * z2 - r2);
  out[7] = k.k1 * x * z * (x2 - 3.0 * y2);
  out[8] = k.k8 * (x2 * (x2 - 3.0 * y2) - y2 * (3.0 * x2 - y2));
}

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
  const double x = p.x(), y = p.y(), z = p.z();
  eval2(x, y, z, value.data());
  const Band2Constants k;
  const double ax = k.a * x, ay = k.a * y, az = k.a * z;
  // a x y
  J(0, 0) = ay;
  J(0, 1) = ax;
  J(0, 2) = 0.0;
  // a y z
  J(1, 0) = 0.0;
  J(1, 1) = az;
  J(1, 2) = ay;
  // b (2 z^2 - x^2 - y^2)
  J(2, 0) = -2.0 * k.b * x;
  J(2, 1) = -2.0 * k.b * y;
  J(2, 2) = 4.0 * k.b * z;
  // a x z
  J(3, 0) = az;
  J(3, 1) = 0.0;
  J(3, 2) = ax;
  // c (x^2 - y^2)
  J(4, 0) = 2.0 * k.c * x;
  J(4, 1) = -2.0 * k.c * y;
  J(4, 2) = 0.0;
}

void sh4_with_gradient(const Vec3& p, Vec9& value, Mat93& J) {
  const double x = p.x(), y = p.y(), z = p.z();
  eval4(x, y, z, value.data());
  const Band4Constants k;
  const double x2 = x * x, y2 = y * y, z2 = z * z, r2 = x2 + y2 + z2;
  const double xyz = x * y * z;
  const double s = 7.0 * z2 - r2;        // 6 z^2 - x^2 - y^2: d/dx = -2x, d/dz = 12z
  const double t = 7.0 * z2 - 3.0 * r2;  // 4 z^2 - 3x^2 - 3y^2: d/dx = -6x, d/dz = 8z
  const double dxy2 = x2 - y2;
  // k0 x y (x^2 - y^2) = k0 (x^3 y - x y^3)
  J(0, 0) = k.k0 * y * (3.0 * x2 - y2);
  J(0, 1) = k.k0 * x * (x2 - 3.0 * y2);
  J(0, 2) = 0.0;
  // k1 y z (3x^2 - y^2)
  J(1, 0) = 6.0 * k.k1 * xyz;
  J(1, 1) = 3.0 * k.k1 * z * dxy2;
  J(1, 2) = k.k1 * y * (3.0 * x2 - y2);
  // k2 x y s
  J(2, 0) = k.k2 * y * (s - 2.0 * x2);
  J(2, 1) = k.k2 * x * (s - 2.0 * y2);
  J(2, 2) = 12.0 * k.k2 * xyz;
  // k3 y z t
  J(3, 0) = -6.0 * k.k3 * xyz;
  J(3, 1) = k.k3 * z * (t - 6.0 * y2);
  J(3, 2) = k.k3 * y * (t + 8.0 * z2);
  // k4 (35 z^4 - 30 z^2 r^2 + 3 r^4)
  const double w = 12.0 * k.k4 * (r2 - 5.0 * z2);
  J(4, 0) = w * x;
  J(4, 1) = w * y;
  J(4, 2) = 16.0 * k.k4 * z * (5.0 * z2 - 3.0 * r2);
  // k3 x z t
  J(5, 0) = k.k3 * z * (t - 6.0 * x2);
  J(5, 1) = -6.0 * k.k3 * xyz;
  J(5, 2) = k.k3 * x * (t + 8.0 * z2);
  // k6 (x^2 - y^2) s
  J(6, 0) = 4.0 * k.k6 * x * (3.0 * z2 - x2);
  J(6, 1) = -4.0 * k.k6 * y * (3.0 * z2 - y2);
  J(6, 2) = 12.0 * k.k6 * z * dxy2;
  // k1 x z (x^2 - 3y^2)
  J(7, 0) = 3.0 * k.k1 * z * dxy2;
  J(7, 1) = -6.0 * k.k1 * xyz;
  J(7, 2) = k.k1 * x * (x2 - 3.0 * y2);
  // k8 (x^4 - 6 x^2 y^2 + y^4)
  J(8, 0) = 4.0 * k.k8 * x * (x2 - 3.0 * y2);
  J(8, 1) = 4.0 * k.k8 * y * (y2 - 3.0 * x2);
  J(8, 2) = 0.0;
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
