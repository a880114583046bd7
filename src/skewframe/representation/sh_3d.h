// Real orthonormal spherical harmonics of bands 2 and 4, written as homogeneous
// harmonic polynomials of (x, y, z) so that they are defined, and rotation-equivariant,
// for non-unit vectors too (MATH.md sec. 3). Order m = -l..l (the usual real basis:
// negative m are the sine-type functions).
//
// Frame coefficients (Desobry et al. Eq. 9): for a frame {u, v, w},
//     c2 = Y2(u) + Y2(v) + Y2(w)   (5 values),   c4 = Y4(u) + Y4(v) + Y4(w)   (9 values).
// The zonal expansion <u,s>^4 = (4pi/5) Y00 Y00 + (16pi/35) Y2(u).Y2(s)
// + (32pi/315) Y4(u).Y4(s) (ratios 63:36:8 in units of 4pi/315) makes the L2 distance
// of the frame polynomials a band-2 weight of (36/8)^2 = 20.25 on these unscaled
// coefficients: kGeometricBand2Weight. skewframe's lambda multiplies it (lambda = 1 is
// geometric, as in 2D); the paper's printed convention is printed_lambda = 20.25 lambda.
#pragma once
#include <Eigen/Core>
#include <array>

#include "skewframe/core/types.h"

namespace skewframe {

using Vec5 = Eigen::Matrix<double, 5, 1>;
using Vec9 = Eigen::Matrix<double, 9, 1>;
using Mat53 = Eigen::Matrix<double, 5, 3>;
using Mat93 = Eigen::Matrix<double, 9, 3>;
using Mat9 = Eigen::Matrix<double, 9, 9>;

inline constexpr double kGeometricBand2Weight = 20.25;  // (36/8)^2

Vec5 sh2(const Vec3& p);
Vec9 sh4(const Vec3& p);
// Values and Jacobians d/dp (rows: functions, columns: x, y, z).
void sh2_with_gradient(const Vec3& p, Vec5& value, Mat53& jacobian);
void sh4_with_gradient(const Vec3& p, Vec9& value, Mat93& jacobian);

struct FrameCoefficients3D {
  Vec5 c2;
  Vec9 c4;
};
FrameCoefficients3D frame_coefficients_3d(const std::array<Vec3, 3>& frame);

// Band-4 rotation matrix D(Q) with sh4(Q p) = D(Q) sh4(p) for every p; orthogonal, and
// D(Q1 Q2) = D(Q1) D(Q2). Obtained by fitting on 25 fixed sample directions (exact, since
// band 4 is an invariant 9-dimensional space).
Mat9 band4_rotation(const Eigen::Matrix3d& Q);

// The band-4 vector of the reference orthonormal frame {x, y, z}:
// sh4(x) + sh4(y) + sh4(z) (proportional to sqrt(7/12) Y40 + sqrt(5/12) Y44).
Vec9 reference_octahedral_band4();

}  // namespace skewframe
