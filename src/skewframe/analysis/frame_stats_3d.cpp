// Frame statistics of a 3D field (MATH.md sec. 6): per tet the smallest of the three
// pairwise acute angles (the frame's skew), degenerate frames, constraint residuals
// 1 - |<fixed_k, field_k>| (field direction k matches fixed direction k by convention).
#include "skewframe/analysis/frame_stats_3d.h"

#include <algorithm>
#include <cmath>

#include "skewframe/core/errors.h"

namespace skewframe {

FrameStats3D frame_stats_3d(const FrameField3D& F, const Constraints3D& C, double degenerate_deg) {
  FrameStats3D s;
  if (F.size() == 0) return s;
  SKEWFRAME_CHECK(C.facets.empty() || static_cast<int>(C.facets.size()) == F.size());
  s.min_angle_deg = 90;
  double sum = 0;
  for (int k = 0; k < F.size(); ++k) {
    const auto ang = frame_angles_3d(F.dirs[k]);
    const double a = rad2deg(std::min({ang[0], ang[1], ang[2]}));
    s.min_angle_deg = std::min(s.min_angle_deg, a);
    s.max_min_angle_deg = std::max(s.max_min_angle_deg, a);
    sum += a;
    s.degenerate += degenerate_frame_3d(F.dirs[k], deg2rad(degenerate_deg));
    if (C.facets.empty()) continue;
    const auto& c = C.facets[k];
    for (int i = 0; i < c.count; ++i) {
      const double d = std::abs(c.dir[i].normalized().dot(F.dirs[k][i].normalized()));
      s.max_residual = std::max(s.max_residual, 1.0 - std::min(1.0, d));
      ++s.fixed_directions;
    }
  }
  s.mean_min_angle_deg = sum / F.size();
  return s;
}

}  // namespace skewframe
