// Repair of a degenerate 3D frame (frame_repair_3d.h).
//
// Why the least change: where a model asks for narrow frames (a 10 deg wedge), the
// frames around a degenerate one are narrow too. Making it orthogonal, the former
// repair, raised E_s so much there that the repaired field was rejected and all 80
// degenerate frames of the 10 deg sector n13o_acute_line stayed; turning only the
// offending direction to 12 deg leaves none, at 3% more E_s (docs/design-3d.md).
#include "skewframe/field/frame_repair_3d.h"

#include <array>
#include <cmath>

#include "skewframe/core/types.h"
#include "skewframe/field/frame_field_3d.h"

namespace skewframe {

void repair_frame_3d(double* x, int fixed) {
  if (fixed >= 3) return;
  std::array<Eigen::Map<Vec3>, 3> d{Eigen::Map<Vec3>(x), Eigen::Map<Vec3>(x + 3), Eigen::Map<Vec3>(x + 6)};
  const double a = deg2rad(kRepairAngleDeg), ca = std::cos(a), sa = std::sin(a);
  const double degenerate_angle = deg2rad(kDegenerateFrameDeg);
  auto frame = [&] { return std::array<Vec3, 3>{Vec3(d[0]), Vec3(d[1]), Vec3(d[2])}; };
  for (int round = 0; round < 4 && degenerate_frame_3d(frame(), degenerate_angle); ++round) {
    for (int i = fixed; i < 3; ++i) {
      // Away from every other line it is too close to, in the plane of the two.
      for (int j = 0; j < 3; ++j) {
        if (j == i) continue;
        const Vec3 l = d[j].normalized();
        Vec3 u = d[i].normalized();
        if (u.dot(l) < 0) u = -u;  // lines: the acute angle
        if (u.dot(l) <= ca) continue;
        Vec3 perp = u - u.dot(l) * l;
        perp = perp.norm() > 1e-9 ? Vec3(perp.normalized()) : Vec3(l.unitOrthogonal());
        d[i] = ca * l + sa * perp;
      }
      // Out of the plane of the other two.
      const int j = i == 0 ? 1 : 0, k = i == 2 ? 1 : 2;
      Vec3 nrm = d[j].cross(d[k]);
      if (nrm.norm() < 1e-12) continue;  // those two are parallel: the pair pushes handle it
      nrm.normalize();
      const Vec3 u = d[i].normalized();
      const double h = u.dot(nrm);
      if (std::abs(h) >= sa) continue;
      Vec3 inplane = u - h * nrm;
      inplane = inplane.norm() > 1e-9 ? Vec3(inplane.normalized()) : Vec3(d[j].normalized());
      d[i] = ca * inplane + (h < 0 ? -sa : sa) * nrm;
    }
  }
  if (!degenerate_frame_3d(frame(), degenerate_angle)) return;
  // Gram-Schmidt in slot order, the fixed directions kept.
  if (fixed < 2) {
    const Vec3 vp = d[1] - d[1].dot(d[0]) * d[0];
    d[1] = vp.norm() > 1e-6 ? Vec3(vp.normalized()) : Vec3(d[0].unitOrthogonal());
  }
  d[2] = d[0].cross(d[1]).normalized();
}

}  // namespace skewframe
