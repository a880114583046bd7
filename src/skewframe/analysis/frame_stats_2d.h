// Frame statistics of a 2D field (MATH.md sec. 6): acute angle between the two
// directions per facet, degenerate frames (angle under 10 deg), constraint residuals.
#pragma once
#include "skewframe/field/constraints_2d.h"
#include "skewframe/field/frame_field_2d.h"

namespace skewframe {

struct FrameStats2D {
  double min_angle_deg = 0, mean_angle_deg = 0, max_angle_deg = 0;
  int degenerate = 0;            // facets with an acute angle under degenerate_deg
  double max_residual = 0;       // largest |fixed direction - field direction| (as lines, radians)
  int fixed_directions = 0;
};

FrameStats2D frame_stats_2d(const FrameField2D& field, const Constraints2D& constraints,
                            double degenerate_deg = 10.0);

}  // namespace skewframe
