// The 2D quad meshing pipeline as one library call: integer-grid map of the frame field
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
  bool smooth = true;  // smart Laplacian smoothing next to poor quads (smooth_quads.h)
};

struct QuadResult2D {
  double edge_length = 0;  // H used
  GridMap2D map;
  QuadExtraction2D extraction;
  QuadQuality2D quality;
  double mean_edge_length = 0;  // measured on the quad mesh
  int smoothing_moves = 0;
  std::map<std::string, double> timings_s;  // parametrization, extraction, quality
};

double mean_edge_length_2d(const TriMesh2D& mesh, const TriTopology& topo);

// Throws NumericalError when the map folds so that extraction leaves a non-quad face or
// an inverted quad (the mesh would not be all-quad and valid).
QuadResult2D quad_mesh_2d(const TriMesh2D& mesh, const TriTopology& topo,
                          const FrameField2D& field, const std::vector<int>& corners,
                          const QuadOptions2D& opt);

}  // namespace skewframe
