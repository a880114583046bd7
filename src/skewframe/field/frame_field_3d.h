// FrameField3D: three unit directions {+-u, +-v, +-w} per tet, unordered and sign-free,
// not necessarily orthogonal (Desobry et al. Sec. 3). In hex meshing they are the
// normals of the hexes' faces (gradients of a parametrization).
#pragma once
#include <array>
#include <cmath>
#include <vector>

#include "skewframe/core/types.h"

namespace skewframe {

struct FrameField3D {
  std::vector<std::array<Vec3, 3>> dirs;  // #K x 3 unit vectors
  int size() const { return static_cast<int>(dirs.size()); }
};

// Acute angle in [0, pi/2] between two lines.
inline double line_angle_3d(const Vec3& a, const Vec3& b) {
  const double c = std::abs(a.normalized().dot(b.normalized()));
  return std::acos(std::min(1.0, c));
}

// The three pairwise acute angles of a frame; the smallest is its skew measure.
inline std::array<double, 3> frame_angles_3d(const std::array<Vec3, 3>& f) {
  return {line_angle_3d(f[0], f[1]), line_angle_3d(f[0], f[2]), line_angle_3d(f[1], f[2])};
}

// Sine of the angle between x and the plane spanned by a and b (0 when a, b are parallel).
inline double sin_to_plane(const Vec3& x, const Vec3& a, const Vec3& b) {
  const Vec3 nrm = a.cross(b);
  const double nn = nrm.norm();
  if (nn == 0) return 0;
  return std::abs(nrm.dot(x)) / (nn * x.norm());
}

// The angle under which a frame is degenerate (MATH.md sec. 6), in degrees: every 3D
// stage that tells valid frames from degenerate ones uses it.
constexpr double kDegenerateFrameDeg = 10.0;

// A frame a hex mesher cannot use (MATH.md sec. 6): two of its lines closer than
// `angle` (radians), or a direction within `angle` of the plane of the other two (a
// flat frame, whose pairwise angles may all be large). "Closer" by more than round-off
// (1e-9 rad): the frames a 10 deg wedge's constraints fix are 10 deg wide, and their
// computed angle comes out at 9.99999999999998 deg or 10.00000000000002 deg.
inline bool degenerate_frame_3d(const std::array<Vec3, 3>& f, double angle) {
  angle -= 1e-9;
  const auto a = frame_angles_3d(f);
  if (a[0] < angle || a[1] < angle || a[2] < angle) return true;
  const double s = std::sin(angle);
  return sin_to_plane(f[0], f[1], f[2]) < s || sin_to_plane(f[1], f[0], f[2]) < s || sin_to_plane(f[2], f[0], f[1]) < s;
}

}  // namespace skewframe
