// Writers of a 2D quad mesh (skewframe quad): Wavefront OBJ, gmsh .msh (4.1, quads with a
// scaled-Jacobian view), ParaView VTU (binary or text, VtkEncoding; quads with cell data
// scaled_jacobian and point data valence / boundary), and a PNG of the quad mesh over the domain (one panel, or
// several side by side for comparisons). Coordinates are written in 3D: through the
// mesh's plane frame for a planar domain, as they are on a surface. All throw OutputError when a file cannot be written.
#pragma once
#include <string>
#include <vector>

#include "skewframe/io/vtk_encoding.h"
#include "skewframe/meshing/quad_mesh.h"
#include "skewframe/mesh/tri_mesh.h"
#include "skewframe/mesh/tri_topology.h"

namespace skewframe {

void write_quad_obj(const std::string& path, const QuadMesh2D& quads);
void write_quad_msh(const std::string& path, const QuadMesh2D& quads);
void write_quad_vtu(const std::string& path, const QuadMesh2D& quads,
                    VtkEncoding encoding = VtkEncoding::Binary);

struct QuadPanel {
  const QuadMesh2D* quads = nullptr;
  std::string title;  // drawn at the top left of the panel
};

// Each panel: the domain's triangles in light grey, the quad edges, the domain boundary,
// the domain's sharp corners as black squares, irregular interior vertices as dots
// (valence 3 red, 5 blue, other green). Panels are laid out left to right, each with the
// given long side in pixels. On a curved surface: the quads shaded in the fixed 3D view
// of the surface pictures (png_canvas.h), the boundary and the irregular interior
// vertices where the quads in front do not hide them (no corner squares).
void render_quads_png_2d(const std::string& path, const TriMesh2D& domain,
                         const TriTopology& topo, const std::vector<int>& corners,
                         const std::vector<QuadPanel>& panels, int long_side_px = 1600);

// Vertex valences (number of distinct edges) of a quad mesh.
std::vector<int> quad_valences(const QuadMesh2D& quads);
// 1 for vertices on an edge used by one quad only.
std::vector<char> quad_boundary_vertices(const QuadMesh2D& quads);

}  // namespace skewframe
