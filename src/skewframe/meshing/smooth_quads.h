// Local untangling / smoothing of a quad mesh, planar or on a curved surface: "smart"
// Laplacian smoothing (Freitag, "On combining Laplacian and optimization-based mesh
// smoothing techniques", 1997): an interior vertex next to a poor quad (scaled Jacobian
// below `threshold`) moves to the mean of its edge neighbours only when that raises the
// smallest scaled Jacobian of its quads; when it does not, a pattern search (eight
// directions, halving steps) maximizes that smallest scaled Jacobian. Boundary vertices
// (and on a surface the vertices on feature curves) never move, so boundary conformity
// and sharp corners are kept; regions whose quads are all above the threshold are left
// as extracted (the field alignment is not traded for shape there). Written by hand (a
// few lines; no packaged library does it for quads).
#pragma once
#include <vector>

#include "skewframe/mesh/tri_mesh.h"
#include "skewframe/mesh/tri_topology.h"
#include "skewframe/meshing/quad_mesh.h"

namespace skewframe {

struct SmoothOptions {
  double threshold = 0.35;  // vertices whose quads all exceed this do not move
  int iterations = 20;
};

// Returns the number of accepted moves.
int smooth_quads_2d(QuadMesh2D& mesh, const SmoothOptions& opt = {});

// The same on a curved surface (mesh.is_surface()): a vertex moves in its tangent plane
// and is put back on the triangle mesh `domain` at the closest point (near its host
// triangle, never across a feature or boundary edge), the scaled Jacobians measured in
// 3D (quad_quality.h). Vertices on the boundary or on a feature curve (`feature_edges`
// of the domain) never move, so the quads keep conforming to them.
int smooth_quads_surface(QuadMesh2D& mesh, const TriMesh2D& domain, const TriTopology& topo,
                         const std::vector<int>& feature_edges, const SmoothOptions& opt = {});

}  // namespace skewframe
