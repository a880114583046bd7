// FrameField2D: one non-orthogonal frame {+-u, +-v} per facet, stored in the
// double-angle variables of Desobry et al., Sec. 2.3: ub = (cos 2a, sin 2a) for
// u = (cos a, sin a), vb likewise. Each maps back to +-u. After MBO renormalization
// |ub| = |vb| = 1 for every facet.
#pragma once
#include <cmath>
#include <vector>

#include "skewframe/core/types.h"

namespace skewframe {

struct FrameField2D {
  std::vector<Vec2> ub, vb;  // #F each

  int size() const { return static_cast<int>(ub.size()); }
  void resize(int n) { ub.assign(n, Vec2(1, 0)); vb.assign(n, Vec2(-1, 0)); }
};

// Direction angle a in (-pi/2, pi/2] of the line encoded by a double-angle vector.
inline double line_angle(const Vec2& xb) { return 0.5 * std::atan2(xb.y(), xb.x()); }
// Unit direction u (one of +-u) of a double-angle vector.
inline Vec2 line_direction(const Vec2& xb) {
  const double a = line_angle(xb);
  return {std::cos(a), std::sin(a)};
}
// Double-angle unit vector of a direction (any length, any sign).
inline Vec2 double_angle(const Vec2& d) {
  const double a = std::atan2(d.y(), d.x());
  return {std::cos(2 * a), std::sin(2 * a)};
}
inline Vec2 double_angle_of(double a) { return {std::cos(2 * a), std::sin(2 * a)}; }
// Acute angle in [0, pi/2] between the two lines of a frame.
inline double frame_acute_angle(const Vec2& ub, const Vec2& vb) {
  double d = std::abs(line_angle(ub) - line_angle(vb));  // in [0, pi)
  if (d > kPi / 2) d = kPi - d;
  return d;
}

}  // namespace skewframe
