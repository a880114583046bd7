// Writers of a 3D field result: VTU for ParaView (tets, singular edges, feature edges),
// a gmsh .msh with element data views, a plain text field file, and PNG pictures drawn
// with cairo from a fixed view.
// All writers throw OutputError (io/output_error.h) when the file cannot be written.
// Empty constraints.facets / energy_density are written as zeros.
#pragma once
#include <algorithm>
#include <array>
#include <string>
#include <vector>

#include "skewframe/analysis/singular_edges_3d.h"
#include "skewframe/field/constraints_3d.h"
#include "skewframe/field/frame_field_3d.h"
#include "skewframe/io/vtk_encoding.h"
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

// VTK XML unstructured grid (binary by default, see VtkEncoding; full precision): tets
// (VTK_TETRA) with cell data u, v, w (unit vectors), min_angle_deg (smallest pairwise
// acute angle), energy_density, fixed (number of fixed directions), and point data
// min_angle_deg, energy_density (volume-weighted means of the tets around each vertex).
void write_field_vtu_3d(const std::string& path, const FieldView3D& view,
                        VtkEncoding encoding = VtkEncoding::Binary);
// Singular edges as VTK lines, in the order of singular.edges, with cell data `valence`
// (Int32: 3, 5, or -1 for other) and `edge` (the edge id). Only the vertices used are
// written, with point data `vertex` (the mesh vertex id).
void write_singular_edges_vtu_3d(const std::string& path, const FieldView3D& view,
                                 VtkEncoding encoding = VtkEncoding::Binary);
// Sharp feature edges (constraints.feature_edges) as VTK lines, then the corners
// (constraints.corner_vertices) as VTK vertices, with cell data `kind` (1 feature edge,
// 2 corner) and `id` (edge or vertex id); point data `vertex` as above.
void write_features_vtu_3d(const std::string& path, const FieldView3D& view,
                           VtkEncoding encoding = VtkEncoding::Binary);
// The frames as VTK polydata lines (frames.vtp): line 3k + i is direction i (0 u, 1 v,
// 2 w) of tet k, a segment through its centroid of half-length
// frame_segment_half_length_3d both ways, with cell data direction, facet,
// min_angle_deg, fixed, vector and point data direction.
void write_frames_vtp_3d(const std::string& path, const FieldView3D& view,
                         VtkEncoding encoding = VtkEncoding::Binary);
// 0.3 x the mean edge length of tet k.
double frame_segment_half_length_3d(const TetMesh& mesh, int k);
// gmsh .msh (4.1) with the tets and element data views u, v, w, min_angle_deg.
void write_field_msh_3d(const std::string& path, const FieldView3D& view);
// The same segments as frames.vtp as a gmsh list-based view "frames" (frames.pos).
void write_frames_pos_3d(const std::string& path, const FieldView3D& view);
// Plain text, one line per tet: `facet ux uy uz vx vy vz wx wy wz min_angle_deg fixed`.
void write_field_txt_3d(const std::string& path, const FieldView3D& view);

// The smallest of the three pairwise acute angles of a frame, in degrees (the
// min_angle_deg the writers output).
inline double min_frame_angle_deg_3d(const std::array<Vec3, 3>& frame) {
  const std::array<double, 3> a = frame_angles_3d(frame);
  return rad2deg(std::min({a[0], a[1], a[2]}));
}

struct RenderOptions3D {
  int long_side_px = 1600;
};
// The boundary surface shaded (flat, Lambert, painter's algorithm) from a fixed
// oblique view, feature edges dark, singular edges drawn on top (valence 3 red,
// 5 blue, other green), with a legend. A second panel beside it colours the boundary
// triangles by the smallest frame angle of their tet (a colour bar 0-90 deg).
// The picture is long_side_px (clamped to [1000, 16384]) pixels wide, the two panels
// side by side; its height follows the view of the domain, at most the width.
void render_field_png_3d(const std::string& path, const FieldView3D& view,
                         const RenderOptions3D& opt = {});
// The colour (RGB in [0, 1]) of a smallest frame angle in that second panel and its
// colour bar: dark red at 0 deg through light tones to light blue at 90 deg (clamped).
std::array<double, 3> angle_colour_3d(double angle_deg);

}  // namespace skewframe
