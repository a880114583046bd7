// The 2D quad meshing pipeline, for planar domains and curved surfaces, as one library call: integer-grid map of the frame field
// (integer_grid_map.h), extraction of its integer iso-lines (extract_quads.h), local
// smoothing next to poor quads (smooth_quads.h) and the
// quality measures (quad_quality.h). The CLI (`skewframe quad`) fills the options, calls
// this and writes.
#pragma once
#include <map>
#include <string>
#include <vector>

#include "skewframe/field/frame_field_2d.h"
#include "skewframe/meshing/extract_quads.h"
#include "skewframe/meshing/integer_grid_map.h"
#include "skewframe/meshing/quad_quality.h"

namespace skewframe {

struct QuadOptions2D {
  // Target quad edge length H; <= 0: 3 x the mean edge length of the triangle mesh.
  double edge_length = 0;
  bool smooth = true;  // smart Laplacian smoothing next to poor quads (smooth_quads.h), planar and on surfaces
  std::vector<int> feature_edges;  // surfaces: interior feature edges, on integer iso-lines
  // When a mesh is not all-quad or has a quad of scaled Jacobian below
  // min_scaled_jacobian, retry with H scaled by 0.95, 1.05, 0.9, 1.1, ... (at most
  // `attempts` runs in all) and keep the best.
  double min_scaled_jacobian = 0.05;
  int attempts = 7;
};

struct QuadResult2D {
  double edge_length = 0;            // H used
  double requested_edge_length = 0;  // H asked for (or the default)
  int attempts = 1;
  GridMap2D map;
  QuadExtraction2D extraction;
  QuadQuality2D quality;
  double mean_edge_length = 0;  // measured on the quad mesh
  int smoothing_moves = 0;
  std::map<std::string, double> timings_s;  // parametrization, extraction, quality
};

double mean_edge_length_2d(const TriMesh2D& mesh, const TriTopology& topo);

// All quads, none of scaled Jacobian below min_scaled_jacobian, every boundary vertex on
// the domain boundary (within 1e-6 H).
bool quad_mesh_is_valid(const QuadResult2D& r, double min_scaled_jacobian);

// The map's cones: its singular vertices (holonomy, interior; on a closed surface the
// CAD corners with an angle defect among them) and its boundary singular vertices.
int map_cones(const QuadResult2D& r);
// | irregular vertices of the mesh (interior and boundary) - cones |: each cone of a
// valid integer-grid map is one irregular vertex of its valence, so any other irregular
// vertex (or two cones on one point) comes from a fold, an unrounded translation or a
// region squashed nearly flat that the extraction resolved otherwise.
int spurious_irregular_vertices(const QuadResult2D& r);
// No folded triangle, no integer variable left fractional and no spurious irregular
// vertex. Each fold, and each cut whose iso-lines do not meet because its translation
// stayed at k + 1/2, leaves extraction repairs and spurious valence 3 / 5 pairs; a map
// with neither can still leave such pairs (the demo plate at H 0.7: one valence-3 and a
// seventh valence-5 vertex).
bool quad_map_is_clean(const QuadResult2D& r);

// Why no valid mesh was found, for the error message (the caller adds what to try):
// "no valid quad mesh at edge length H (best of N sizes: ...): the parametrization
// collapses", naming the faces that are not quads, the smallest scaled Jacobian, the fit
// (boundary distance; on a closed surface, quad vertices on open edges), the folds and
// unrounded variables of the best map and, when there are any, the triangles its
// constraints alone flatten, with where the first lies.
std::string quad_mesh_failure(const QuadResult2D& r, const TriTopology& topo);

// What a user of a valid mesh should be told (the command's stderr and report.json, the
// Python module's report): another size was used; no size gave a clean map
// (quad_map_is_clean: folds, unrounded translations or irregular vertices that are no
// cone; `singularities`: the field's count); the area differs from the triangulated domain's
// `domain_area` by more than 1% (flat quads on a curved surface).
std::vector<std::string> quad_mesh_warnings(const QuadResult2D& r, double domain_area, int singularities);

// The best attempt (see QuadOptions2D::attempts); the caller checks quad_mesh_is_valid.
QuadResult2D quad_mesh_2d(const TriMesh2D& mesh, const TriTopology& topo,
                          const FrameField2D& field, const std::vector<int>& corners,
                          const QuadOptions2D& opt);

// quad_mesh_2d for the command and the Python module: a valid mesh, or a NumericalError
// "SOURCE: no valid quad mesh ...; HINT" (quad_mesh_failure, or every size's solve
// failing). HINT: for a mesh of fewer than `coarse_below` triangles "the mesh has only N
// triangles: mesh it finer (SIZE_OPTION for .geo and CAD input)", else "try another
// EDGE_OPTION".
QuadResult2D quad_mesh_or_fail(const std::string& source, const TriMesh2D& mesh, const TriTopology& topo,
                               const FrameField2D& field, const std::vector<int>& corners, const QuadOptions2D& opt,
                               int coarse_below, const std::string& edge_option, const std::string& size_option);

}  // namespace skewframe
