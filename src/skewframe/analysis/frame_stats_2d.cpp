// Frame statistics of a 2D field (MATH.md sec. 6).
#include "skewframe/analysis/frame_stats_2d.h"

#include <algorithm>
#include <cmath>

namespace skewframe {

FrameStats2D frame_stats_2d(const FrameField2D& F, const Constraints2D& C, double degenerate_deg) {
  FrameStats2D s;
  if (F.size() == 0) return s;
  s.min_angle_deg = 90;
  double sum = 0;
  for (int t = 0; t < F.size(); ++t) {
    const double a = rad2deg(frame_acute_angle(F.ub[t], F.vb[t]));
    s.min_angle_deg = std::min(s.min_angle_deg, a);
    s.max_angle_deg = std::max(s.max_angle_deg, a);
    sum += a;
    s.degenerate += a < degenerate_deg;
    const auto& c = C.facets[t];
    const Vec2* field_dir[2] = {&F.ub[t], &F.vb[t]};
    for (int k = 0; k < c.count; ++k) {
      // Residual as the distance of double-angle unit vectors (0 when exact).
      s.max_residual = std::max(s.max_residual, (double_angle(c.dir[k]) - *field_dir[k]).norm());
      ++s.fixed_directions;
    }
  }
  s.mean_angle_deg = sum / F.size();
  return s;
}

}  // namespace skewframe
