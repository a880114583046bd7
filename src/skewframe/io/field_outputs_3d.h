// Writers of a 3D field result: VTU for ParaView (tets, singular edges, feature edges),
// a gmsh .msh with element data views, a plain text field file, and PNG pictures drawn
// with cairo from a fixed view.
#pragma once
#include <string>
#include <vector>

#include "skewframe/analysis/singular_edges_3d.h"
#include "skewframe/field/constraints_3d.h"
#include "skewframe/field/frame_field_3d.h"
#include "skewframe/mesh/tet_mesh.h"
#include "skewframe/mesh/tet_topology.h"

namespace skewframe {

struct FieldView3D {
  const TetMesh& mesh;
  const TetTopology& topo;
  const FrameField3D& field;
  const Constraints3D& constraints;
  const SingularEdges3D& singular;
  const std::vector<double>& energy_density;  // #K
};

// VTK XML unstructured grid (ASCII): tets with cell data u, v, w (unit vectors),
// min_angle_deg (smallest pairwise acute angle), energy_density, fixed.
void write_field_vtu_3d(const std::string& path, const FieldView3D& view);
// Singular edges as VTK lines with cell data `valence` (3, 5, or -1 for other).
void write_singular_edges_vtu_3d(const std::string& path, const FieldView3D& view);
// Sharp feature edges (constraints.feature_edges) as VTK lines and corners as vertices.
void write_features_vtu_3d(const std::string& path, const FieldView3D& view);
// gmsh .msh (4.1) with the tets and element data views u, v, w, min_angle_deg.
void write_field_msh_3d(const std::string& path, const FieldView3D& view);
// Plain text, one line per tet: `facet ux uy uz vx vy vz wx wy wz min_angle_deg fixed`.
void write_field_txt_3d(const std::string& path, const FieldView3D& view);

struct RenderOptions3D {
  int long_side_px = 1600;
};
// The boundary surface shaded (flat, Lambert, painter's algorithm) from a fixed
// oblique view, feature edges dark, singular edges drawn on top (valence 3 red,
// 5 blue, other green), with a legend. A second panel beside it colours the boundary
// triangles by the smallest frame angle of their tet (a colour bar 0-90 deg).
void render_field_png_3d(const std::string& path, const FieldView3D& view,
                         const RenderOptions3D& opt = {});

}  // namespace skewframe
