// Local untangling / smoothing of a planar quad mesh: "smart" Laplacian smoothing
// (Freitag, "On combining Laplacian and optimization-based mesh smoothing techniques",
// 1997): an interior vertex next to a poor quad (scaled Jacobian below `threshold`) moves
// to the mean of its edge neighbours only when that raises the smallest scaled Jacobian
// of its quads; when it does not, a pattern search (eight directions, halving steps)
// maximizes that smallest scaled Jacobian. Boundary vertices never move, so boundary conformity and sharp corners
// are kept; regions whose quads are all above the threshold are left as extracted (the
// field alignment is not traded for shape there). Written by hand (a few lines; no
// packaged library does it for quads).
#pragma once
#include "skewframe/meshing/quad_mesh.h"

namespace skewframe {

struct SmoothOptions {
  double threshold = 0.35;  // vertices whose quads all exceed this do not move
  int iterations = 20;
};

// Returns the number of accepted moves.
int smooth_quads_2d(QuadMesh2D& mesh, const SmoothOptions& opt = {});

}  // namespace skewframe
