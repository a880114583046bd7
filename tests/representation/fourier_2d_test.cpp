// Facts of the 2D Fourier representation (Desobry et al. Eqs. 4, 5, 7, 8; MATH.md sec. 2).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "skewframe/field/frame_field_2d.h"
#include "skewframe/representation/fourier_2d.h"

using namespace skewframe;

namespace {

double p_of(double a, double b, double th) {
  return std::pow(std::cos(th - a), 4) + std::pow(std::cos(th - b), 4);
}

// 8 x (cos 2, sin 2, cos 4, sin 4) Fourier coefficients of p by the trapezoid rule
// (exact for trigonometric polynomials of degree < n).
Vec4 quadrature_coefficients(double a, double b, int n = 64) {
  Vec4 c = Vec4::Zero();
  for (int k = 0; k < n; ++k) {
    const double th = 2 * kPi * k / n;
    const double p = p_of(a, b, th);
    c += p * Vec4(std::cos(2 * th), std::sin(2 * th), std::cos(4 * th), std::sin(4 * th));
  }
  return c * (8.0 * 2.0 / n);  // (1/pi) * integral = (2/n) * sum
}

const FourierOptions kEquivariant{C4Form::Equivariant, Coefficients2D::Ours};
const FourierOptions kPaper{C4Form::Paper, Coefficients2D::Ours};
const FourierOptions kPolyVector{C4Form::Equivariant, Coefficients2D::PolyVector};

Vec4 coeffs(double a, double b, const FourierOptions& o = kEquivariant) {
  return frame_coefficients_2d(double_angle_of(a), double_angle_of(b), o);
}

}  // namespace

TEST(Fourier2D, MatchesQuadratureOfThePolynomial) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-4, 4);
  for (int rep = 0; rep < 50; ++rep) {
    const double a = U(rng), b = U(rng);
    const Vec4 q = quadrature_coefficients(a, b);
    EXPECT_LT((coeffs(a, b, kEquivariant) - q).norm(), 1e-12);
    EXPECT_LT((coeffs(a, b, kPaper) - q).norm(), 1e-12);
    EXPECT_LT((frame_coefficients_from_angles_2d(a, b) - q).norm(), 1e-12);
  }
}

TEST(Fourier2D, InvariantToOrderAndSign) {
  const double a = 0.37, b = 1.91;
  const Vec4 c = coeffs(a, b);
  EXPECT_LT((coeffs(b, a) - c).norm(), 1e-14);
  EXPECT_LT((coeffs(a + kPi, b) - c).norm(), 1e-13);
  EXPECT_LT((coeffs(a, b - kPi) - c).norm(), 1e-13);
  EXPECT_LT((coeffs(b + kPi, a - kPi) - c).norm(), 1e-13);
}

TEST(Fourier2D, LambdaOneIsTheL2Distance) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(-4, 4);
  for (int rep = 0; rep < 20; ++rep) {
    const double a1 = U(rng), b1 = U(rng), a2 = U(rng), b2 = U(rng);
    const int n = 256;
    double l2 = 0;
    for (int k = 0; k < n; ++k) {
      const double th = 2 * kPi * k / n;
      const double d = p_of(a1, b1, th) - p_of(a2, b2, th);
      l2 += d * d * 2 * kPi / n;
    }
    // integral of (sum A_k cos + B_k sin)^2 = pi sum (A_k^2 + B_k^2), and c = 8 A.
    const double ours = band_distance2(coeffs(a1, b1), coeffs(a2, b2), 1.0) * kPi / 64.0;
    EXPECT_NEAR(ours, l2, 1e-12 * std::max(1.0, l2));
  }
}

TEST(Fourier2D, OrthogonalIffBandTwoVanishes) {
  for (double a = -3; a < 3; a += 0.173) {
    EXPECT_LT(coeffs(a, a + kPi / 2).head<2>().norm(), 1e-13);
    for (double skew : {0.05, 0.3, 1.0, 1.4}) {
      // |c2| = 8 |cos(b - a)|
      EXPECT_NEAR(coeffs(a, a + skew).head<2>().norm(), 8 * std::abs(std::cos(skew)), 1e-12);
      EXPECT_GT(coeffs(a, a + skew).head<2>().norm(), 1e-2);
    }
    // Orthogonal frames are the complex cross field: c4 = 2 e^{4ia}.
    const Vec4 c = coeffs(a, a + kPi / 2);
    EXPECT_NEAR(c[2], 2 * std::cos(4 * a), 1e-12);
    EXPECT_NEAR(c[3], 2 * std::sin(4 * a), 1e-12);
  }
}

TEST(Fourier2D, BothC4FormsAgreeOnUnitVectorsOnly) {
  const Vec2 u = double_angle_of(0.4), v = double_angle_of(1.3);
  EXPECT_LT((frame_coefficients_2d(u, v, kPaper) - frame_coefficients_2d(u, v, kEquivariant)).norm(), 1e-14);
  const Vec2 us = 0.7 * u, vs = 1.2 * v;
  EXPECT_GT((frame_coefficients_2d(us, vs, kPaper) - frame_coefficients_2d(us, vs, kEquivariant)).norm(), 1e-2);
}

TEST(Fourier2D, EquivariantFormCommutesWithRotationPaperFormDoesNot) {
  // Rotating the frame by phi rotates ub, vb by 2 phi; c2 must rotate by 2 phi and c4 by
  // 4 phi, also for non-unit ub, vb (the MBO diffusion step relaxes the norm).
  const Vec2 u(0.6, 0.3), v(-0.2, 1.1);
  auto rot = [](const Vec2& x, double t) {
    return Vec2(std::cos(t) * x.x() - std::sin(t) * x.y(), std::sin(t) * x.x() + std::cos(t) * x.y());
  };
  double paper_error = 0;
  for (double phi : {0.1, 0.7, 1.3, 2.9}) {
    for (const auto& o : {kEquivariant, kPaper}) {
      const Vec4 c = frame_coefficients_2d(u, v, o);
      const Vec4 cr = frame_coefficients_2d(rot(u, 2 * phi), rot(v, 2 * phi), o);
      Vec4 expect;
      expect << rot(c.head<2>(), 2 * phi), rot(c.tail<2>(), 4 * phi);
      if (o.c4 == C4Form::Equivariant) {
        EXPECT_LT((cr - expect).norm(), 1e-13);
      } else {
        paper_error = std::max(paper_error, (cr - expect).norm());
      }
    }
  }
  EXPECT_GT(paper_error, 1e-2);
}

TEST(Fourier2D, JacobianMatchesFiniteDifferences) {
  const Vec2 u(0.8, -0.45), v(0.1, 1.3);
  for (const auto& o : {kEquivariant, kPaper, kPolyVector}) {
    const Mat4 J = frame_coefficients_jacobian_2d(u, v, o);
    const double h = 1e-6;
    for (int k = 0; k < 4; ++k) {
      Vec4 x;
      x << u, v;
      Vec4 xp = x, xm = x;
      xp[k] += h;
      xm[k] -= h;
      const Vec4 fd = (frame_coefficients_2d(xp.head<2>(), xp.tail<2>(), o) -
                       frame_coefficients_2d(xm.head<2>(), xm.tail<2>(), o)) / (2 * h);
      EXPECT_LT((J.col(k) - fd).norm(), 1e-8) << "column " << k;
    }
  }
}

namespace {
double distance(double a, double b, double phi, const FourierOptions& o, double lambda) {
  return band_distance2(coeffs(a, b, o), coeffs(a + phi, b + phi, o), lambda);
}
}  // namespace

TEST(Fourier2D, PolyVectorEqualsOursForOrthogonalFramesAtEveryRotation) {
  for (double a : {0.0, 0.3, 1.1}) {
    for (double phi = 0; phi <= kPi; phi += kPi / 90) {
      for (double lambda : {0.5, 1.0, 1.5}) {
        EXPECT_NEAR(distance(a, a + kPi / 2, phi, kEquivariant, lambda),
                    distance(a, a + kPi / 2, phi, kPolyVector, lambda), 1e-12);
      }
    }
  }
}

TEST(Fourier2D, PolyVectorDistancePeaksWhereSkewedFramesOverlap) {
  // Fig. 6: a 60 deg frame against its rotated copy. Ours peaks at a quarter turn; the
  // PolyVector distance peaks near the rotation that maps one direction onto the other
  // (60 deg), where the frames share a direction.
  const double skew = kPi / 3;
  double best_ours = -1, best_pv = -1, arg_ours = 0, arg_pv = 0;
  for (int k = 0; k <= 900; ++k) {
    const double phi = (kPi / 2) * k / 900;
    const double o = distance(0, skew, phi, kEquivariant, 1.0);
    const double p = distance(0, skew, phi, kPolyVector, 1.0);
    if (o > best_ours) { best_ours = o; arg_ours = phi; }
    if (p > best_pv) { best_pv = p; arg_pv = phi; }
  }
  EXPECT_NEAR(rad2deg(arg_ours), 90.0, 0.2);
  EXPECT_GT(rad2deg(arg_pv), 45.0);
  EXPECT_LT(rad2deg(arg_pv), 65.0);
  // And at 60 deg (frames overlapping in one direction) the PolyVector distance is
  // larger than at 90 deg, ours smaller.
  EXPECT_GT(distance(0, skew, kPi / 3, kPolyVector, 1), distance(0, skew, kPi / 2, kPolyVector, 1));
  EXPECT_LT(distance(0, skew, kPi / 3, kEquivariant, 1), distance(0, skew, kPi / 2, kEquivariant, 1));
}
