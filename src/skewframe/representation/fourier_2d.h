// Fourier coefficients of a 2D frame (Desobry et al., "Designing 2D and 3D
// Non-Orthogonal Frame Fields", Eqs. 4, 5, 7, 8; MATH.md sec. 2).
//
// A frame {+-u, +-v} with u = (cos a, sin a), v = (cos b, sin b) is the polynomial
// p(s) = <u,s>^4 + <v,s>^4 on the unit circle. Its non-constant Fourier coefficients,
// scaled by 8 (Eq. 4), are
//     c2 = 4 (cos 2a + cos 2b, sin 2a + sin 2b),   c4 = (cos 4a + cos 4b, sin 4a + sin 4b).
// In the double-angle variables ub = (cos 2a, sin 2a), vb (Sec. 2.3):
//     c2 = 4 (ub + vb)
//     c4, paper form (Eq. 5):  (2 ub1^2 + 2 vb1^2 - 2, 2 ub1 ub2 + 2 vb1 vb2)
//     c4, equivariant form:    (ub1^2 - ub2^2 + vb1^2 - vb2^2, 2 ub1 ub2 + 2 vb1 vb2)
// (equal for unit ub, vb; only the equivariant one commutes with rotations when
// |ub| != 1). The PolyVector variant (Eqs. 7-8) uses
//     ct2 = 2 (ub + vb),   ct4 = 2 ub * vb (complex product).
// On a curved surface (MATH.md sec. 9) the coefficients of a facet j are seen from an
// adjacent facet i after transport: band k (c2 and ct2: k = 2; c4 and ct4: k = 4) turns
// by e^{-i k t_ij}, t_ij the connection angle of the pair (energy_2d.h, facet_pairs_2d).
// This module is the only place these formulas live; energies and analysis call it.
#pragma once
#include <Eigen/Core>
#include <cmath>

#include "skewframe/core/types.h"

namespace skewframe {

enum class C4Form { Paper, Equivariant };
enum class Coefficients2D { Ours, PolyVector };

struct FourierOptions {
  C4Form c4 = C4Form::Equivariant;
  Coefficients2D kind = Coefficients2D::Ours;
};

using Vec4 = Eigen::Matrix<double, 4, 1>;
using Mat4 = Eigen::Matrix<double, 4, 4>;

// Coefficient vector (c2_x, c2_y, c4_x, c4_y) of a frame given in double-angle
// variables, for any (not necessarily unit) ub, vb.
Vec4 frame_coefficients_2d(const Vec2& ub, const Vec2& vb, const FourierOptions& opt);

// Jacobian d(c2, c4) / d(ub1, ub2, vb1, vb2), row i = coefficient i.
Mat4 frame_coefficients_jacobian_2d(const Vec2& ub, const Vec2& vb, const FourierOptions& opt);

// Eq. 4 directly from the direction angles (reference for tests).
Vec4 frame_coefficients_from_angles_2d(double a, double b);

// The rotations of the two bands for a connection angle t: (cos 2t, sin 2t, cos 4t, sin 4t).
inline Vec4 band_rotation_2d(double t) {
  return {std::cos(2 * t), std::sin(2 * t), std::cos(4 * t), std::sin(4 * t)};
}
// The coefficients c of a neighbour seen across a pair with band rotation r
// (band_rotation_2d(t)): c2 times e^{-2it}, c4 times e^{-4it}.
inline Vec4 transport_coefficients_2d(const Vec4& c, const Vec4& r) {
  return {c[0] * r[0] + c[1] * r[1], c[1] * r[0] - c[0] * r[1], c[2] * r[2] + c[3] * r[3], c[3] * r[2] - c[2] * r[3]};
}
// The inverse (transpose) rotation: c2 times e^{2it}, c4 times e^{4it}.
inline Vec4 transport_coefficients_back_2d(const Vec4& c, const Vec4& r) {
  return {c[0] * r[0] - c[1] * r[1], c[1] * r[0] + c[0] * r[1], c[2] * r[2] - c[3] * r[3], c[3] * r[2] + c[2] * r[3]};
}

// Band-weighted squared distance lambda |c2_i - c2_j|^2 + |c4_i - c4_j|^2.
inline double band_distance2(const Vec4& ci, const Vec4& cj, double lambda) {
  const Vec4 d = ci - cj;
  return lambda * d.head<2>().squaredNorm() + d.tail<2>().squaredNorm();
}

}  // namespace skewframe
