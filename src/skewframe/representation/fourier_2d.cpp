// Fourier coefficients of 2D frames and their Jacobians: Desobry et al., Eqs. 4, 5
// (ours, both c4 forms) and Eqs. 7-8 (PolyVector). See fourier_2d.h and MATH.md sec. 2.
#include "skewframe/representation/fourier_2d.h"

#include <cmath>

namespace skewframe {

Vec4 frame_coefficients_2d(const Vec2& u, const Vec2& v, const FourierOptions& opt) {
  Vec4 c;
  if (opt.kind == Coefficients2D::PolyVector) {
    c << 2 * (u.x() + v.x()), 2 * (u.y() + v.y()),
         2 * (u.x() * v.x() - u.y() * v.y()), 2 * (u.x() * v.y() + u.y() * v.x());
    return c;
  }
  c[0] = 4 * (u.x() + v.x());
  c[1] = 4 * (u.y() + v.y());
  if (opt.c4 == C4Form::Paper) {
    c[2] = 2 * u.x() * u.x() + 2 * v.x() * v.x() - 2;
  } else {
    c[2] = u.x() * u.x() - u.y() * u.y() + v.x() * v.x() - v.y() * v.y();
  }
  c[3] = 2 * u.x() * u.y() + 2 * v.x() * v.y();
  return c;
}

Mat4 frame_coefficients_jacobian_2d(const Vec2& u, const Vec2& v, const FourierOptions& opt) {
  Mat4 J;
  if (opt.kind == Coefficients2D::PolyVector) {
    J << 2, 0, 2, 0,
         0, 2, 0, 2,
         2 * v.x(), -2 * v.y(), 2 * u.x(), -2 * u.y(),
         2 * v.y(), 2 * v.x(), 2 * u.y(), 2 * u.x();
    return J;
  }
  J.row(0) << 4, 0, 4, 0;
  J.row(1) << 0, 4, 0, 4;
  if (opt.c4 == C4Form::Paper) {
    J.row(2) << 4 * u.x(), 0, 4 * v.x(), 0;
  } else {
    J.row(2) << 2 * u.x(), -2 * u.y(), 2 * v.x(), -2 * v.y();
  }
  J.row(3) << 2 * u.y(), 2 * u.x(), 2 * v.y(), 2 * v.x();
  return J;
}

Vec4 frame_coefficients_from_angles_2d(double a, double b) {
  Vec4 c;
  c << 4 * (std::cos(2 * a) + std::cos(2 * b)), 4 * (std::sin(2 * a) + std::sin(2 * b)),
       std::cos(4 * a) + std::cos(4 * b), std::sin(4 * a) + std::sin(4 * b);
  return c;
}

}  // namespace skewframe
