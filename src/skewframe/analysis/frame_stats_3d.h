// Frame statistics of a 3D field (MATH.md sec. 6): the three pairwise acute angles per
// tet, degenerate frames (a pairwise angle under 10 deg, or a direction within 10 deg
// of the plane of the other two), constraint residuals.
#pragma once
#include "skewframe/field/constraints_3d.h"
#include "skewframe/field/frame_field_3d.h"

namespace skewframe {

struct FrameStats3D {
  double min_angle_deg = 0;       // smallest pairwise angle over all tets
  double mean_min_angle_deg = 0;  // mean over tets of each tet's smallest angle
  double max_min_angle_deg = 0;
  int degenerate = 0;             // tets whose frame is degenerate_frame_3d at degenerate_deg:
                                  // a pairwise angle under it, or flat
  double max_residual = 0;        // largest 1 - |<fixed, field dir>| over fixed directions
  int fixed_directions = 0;
};

FrameStats3D frame_stats_3d(const FrameField3D& field, const Constraints3D& constraints,
                            double degenerate_deg = kDegenerateFrameDeg);

// How well the frames follow the mesh's own boundary faces, not the merged targets the
// constraints hold (MATH.md sec. 5: a boundary face's normal is a frame direction of
// its tet): per boundary face, the line angle between its normal and the nearest of
// its tet's three directions. Only tets whose boundary normals are at most three
// distinct ones (clusters of normals closer than the feature angle, as vectors) are
// checked; a tet with more cannot hold them all.
struct FaceAlignment3D {
  int faces_checked = 0;
  int faces_skipped = 0;       // faces of tets with more than three distinct normals
  double max_deviation_deg = 0;
  double max_residual = 0;     // the same as 1 - |cos|: 0 when every face is held exactly
  int faces_over_1deg = 0;
};

FaceAlignment3D face_alignment_3d(const FrameField3D& field, const TetMesh& mesh, const TetTopology& topo,
                                  double feature_angle_deg);

}  // namespace skewframe
