// Repair of a degenerate 3D frame (MATH.md sec. 6: a pair of directions under 10 deg, or
// a direction within 10 deg of the plane of the other two), used by the Riemannian
// descent before it starts (MboProblem::repair, descend.h). Not from the paper, which
// has no validity constraint on its frames: written here because a hex mesher cannot
// use a degenerate frame.
#pragma once

namespace skewframe {

// The angle a repaired frame keeps, in degrees: above kDegenerateFrameDeg
// (frame_field_3d.h), so that the descent's first steps do not make it degenerate again
// at once.
constexpr double kRepairAngleDeg = 12.0;

// x: the frame's three directions (9 values, unit vectors), the `fixed` first ones fixed
// by constraints and kept. The smallest change of the free ones that makes the frame
// valid: a free direction within kRepairAngleDeg of another line is turned away from it,
// in the plane of the two, to kRepairAngleDeg; one within kRepairAngleDeg of the plane
// of the other two is tilted out of it to kRepairAngleDeg. A valid frame is not changed.
// When a few rounds of these do not settle (or can not: two fixed directions closer
// than 10 deg), the free directions are made orthogonal (Gram-Schmidt in slot order).
void repair_frame_3d(double* x, int fixed);

}  // namespace skewframe
