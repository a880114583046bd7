// Constraints of a 3D frame field (MATH.md sec. 5; Desobry et al. Sec. 3):
//  - a tet with boundary triangles fixes one direction per distinct normal: normals
//    closer than the feature angle are merged (their area-weighted mean);
//  - tets incident to a sharp feature edge (dihedral angle between the boundary
//    normals across the edge at least the feature angle) take both face normals;
//    tets at a sharp corner (a vertex where three or more distinct normals meet) all
//    three (the three most distinct);
//  - user constraints (a file, see apply_user_constraints_3d) win over boundary ones.
// CAD features (when the mesh carries the model's curves and points as line and point
// elements, as gmsh writes them): only mesh edges on a model curve are candidate sharp
// edges, and only model points candidate corners; they are sharp where the actual
// dihedral angle reaches the feature angle, so tangent junctions (fillets) are not, and
// a coarsely meshed curved surface has no false features; a curve with the same model
// surface on both sides (a seam) is never sharp. Without them, every boundary
// edge and vertex is a candidate.
// Linearly dependent fixed directions in one tet (three nearly coplanar, or two
// parallel) are an InputError naming the tet when they come from the user file;
// boundary-derived ones never are (a direction within the feature angle of a kept one
// is merged into it, a third nearly coplanar with the first two, |det| < sin 5 deg,
// is dropped, and counted in `dropped`). Normals are compared as vectors: the faces of a
// wedge narrower than the feature angle turn by more than it, and both are kept. A tet
// touching several sharp corners takes the normals of each, in vertex order, as long
// as they fit. source is Corner for tets at a sharp corner or feature edge.
#pragma once
#include <array>
#include <string>
#include <vector>

#include "skewframe/core/types.h"
#include "skewframe/field/constraints_2d.h"  // ConstraintSource
#include "skewframe/mesh/tet_mesh.h"
#include "skewframe/mesh/tet_topology.h"

namespace skewframe {

struct FacetConstraint3D {
  int count = 0;              // 0..3 fixed directions
  std::array<Vec3, 3> dir{};  // unit
  ConstraintSource source = ConstraintSource::None;
};

struct Constraints3D {
  std::vector<FacetConstraint3D> facets;  // #K
  std::vector<int> feature_edges;         // edge ids of sharp feature edges
  std::vector<int> corner_vertices;       // sharp corners
  bool from_cad = false;  // features were looked for on the model's curves and points only
  int feature_curves = 0; // distinct model curves holding a sharp edge (-1: curve tags unknown)
  // Boundary directions that could not be held (a fourth distinct normal, a third
  // coplanar with the first two).
  DroppedConstraints dropped;
  int fixed_directions() const;
  int constrained_facets() const;
};

struct ConstraintOptions3D {
  double feature_angle_deg = 30.0;
};

Constraints3D boundary_constraints_3d(const TetMesh& mesh, const TetTopology& topo,
                                      const ConstraintOptions3D& opt);

// User constraints file: one line per tet, `facet_id x y z [x y z [x y z]]` (directions,
// any length > 0), '#' comments. Same errors as in 2D, plus zero vectors and linearly
// dependent directions (line names the tet).
void apply_user_constraints_3d(const std::string& path, const TetMesh& mesh,
                               Constraints3D& constraints);
// The same on the text of such a file (`name` in messages), for num_facets tets.
void parse_user_constraints_3d(std::string_view text, const std::string& name, int num_facets,
                               Constraints3D& constraints);

}  // namespace skewframe
