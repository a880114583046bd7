// Writers of a 2D field result: VTU for ParaView, a gmsh .msh with element data views,
// a plain text field file, and a PNG picture (drawn with cairo).
// All writers throw OutputError (io/output_error.h) when the file cannot be written.
#pragma once
#include <string>
#include <vector>

#include "skewframe/analysis/singularities_2d.h"
#include "skewframe/field/constraints_2d.h"
#include "skewframe/field/frame_field_2d.h"
#include "skewframe/io/vtk_encoding.h"
#include "skewframe/mesh/tri_mesh.h"
#include "skewframe/mesh/tri_topology.h"

namespace skewframe {

struct FieldView2D {
  const TriMesh2D& mesh;
  const TriTopology& topo;
  const FrameField2D& field;
  const Constraints2D& constraints;
  const std::vector<Singularity2D>& singularities;
  const std::vector<double>& energy_density;  // #F, smoothness energy per facet
  // (empty constraints.facets / energy_density are written as zeros)
};

// VTK XML unstructured grid (binary by default, see VtkEncoding): triangles in 3D
// (TriMesh2D::point3d) with cell data u, v (3D unit vectors, tangent to the surface), angle_deg (acute angle
// between them), energy_density, fixed (number of fixed directions), and point data
// angle_deg, energy_density (area-weighted means of the triangles around each vertex)
// and singularity_index (the index at singular vertices, 0 elsewhere).
void write_field_vtu_2d(const std::string& path, const FieldView2D& view,
                        VtkEncoding encoding = VtkEncoding::Binary);
// Singularities as VTK vertices with point data `index`, `vertex`, `boundary`.
void write_singularities_vtu_2d(const std::string& path, const FieldView2D& view,
                                VtkEncoding encoding = VtkEncoding::Binary);
// Boundary edges as VTK lines (cell data kind = 1), sharp corners as vertices (kind 2)
// and a surface's feature edges as lines (kind 3).
void write_features_vtu_2d(const std::string& path, const FieldView2D& view,
                           VtkEncoding encoding = VtkEncoding::Binary);
// The frames as VTK polydata lines (frames.vtp), shown as they are with no filter: line
// 2t + i is direction i (0 u, 1 v) of triangle t, a segment through its centroid of
// half-length frame_segment_half_length_2d in both directions (the frame is sign-free),
// with cell data direction, facet, angle_deg, fixed, vector (the unit direction) and
// point data direction.
void write_frames_vtp_2d(const std::string& path, const FieldView2D& view,
                         VtkEncoding encoding = VtkEncoding::Binary);
// 0.3 x the mean edge length of triangle t.
double frame_segment_half_length_2d(const TriMesh2D& mesh, int t);
// gmsh .msh (4.1) with the mesh and element data views u, v, angle_deg.
void write_field_msh_2d(const std::string& path, const FieldView2D& view);
// The same segments as frames.vtp as a gmsh list-based view "frames" (frames.pos).
void write_frames_pos_2d(const std::string& path, const FieldView2D& view);
// Plain text, one line per facet (format in README "File formats").
void write_field_txt_2d(const std::string& path, const FieldView2D& view);

struct RenderOptions2D {
  int long_side_px = 1600;
  int max_crosses = 2500;  // frames drawn on a subsample of at most this many facets
};
// The picture is long_side_px (clamped to [1000, 16384]) pixels on its long side.
void render_field_png_2d(const std::string& path, const FieldView2D& view,
                         const RenderOptions2D& opt = {});
// The facets that carry a cross in the picture (sorted): on a square grid over the
// domain, the facet whose centroid is closest to each cell centre; at most max_crosses.
// `spacing` receives the grid spacing (the crosses are 0.8 * spacing long).
std::vector<int> render_cross_facets_2d(const TriMesh2D& mesh, int max_crosses,
                                        double* spacing = nullptr);

// A curved surface's picture (render_png_surface.cpp): from a fixed oblique 3D view, the
// surface shaded, short frame crosses on a subsample of facets, the feature curves and
// boundary, the singularities as dots coloured by index. long_side_px as above.
// render_field_png_2d draws this for a surface.
void render_field_png_surface(const std::string& path, const FieldView2D& view,
                              const RenderOptions2D& opt = {});
// The facets that carry a cross there (sorted): per cell of a cubic grid over the
// surface, the facet whose centroid is nearest to the cell's centre; at most max_crosses.
std::vector<int> render_cross_facets_surface(const TriMesh2D& mesh, int max_crosses);

}  // namespace skewframe
