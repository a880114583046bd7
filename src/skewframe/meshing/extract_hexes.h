// Hex extraction from an integer-grid map (integer_grid_map_3d.h). A cut map (fields with
// singular edges) is extracted chart by chart: lattice points per tet in its own chart,
// joined across faces by the transitions, each cell assembled in the chart of a tet
// holding its centre by a walk over the tets whose images meet it (HexEx Sec. 4-5).
// For a cut-free map, as follows: the hex
// vertices are the integer lattice points inside the parametric images of the tets,
// mapped back to 3D by the barycentric coordinates of the tet holding them; every
// lattice cell whose centre lies inside the image and whose 8 corners exist is a hex.
// This is the injective, single-chart case of HexEx (Lyon, Bommes, Kobbelt, "HexEx:
// Robust Hexahedral Mesh Extraction", SIGGRAPH 2016, Sec. 4-5: vertex extraction per
// tet, then connection through the parametric neighbourhood), written by hand because no
// Debian package extracts hexes from a parametrization. Where the parametric image
// overlaps itself (a non-convex domain whose image folds over, not expected for a valid
// map), one lattice point may stand for several 3D points: vertices are keyed by the
// lattice point and the face-connected group of tets holding it (a region), and a cell
// takes, at each corner, the region's vertex nearest in 3D to the image of its centre.
// Points within `tolerance` (parametric units) of a tet count as inside it; the
// barycentric coordinates are then clamped to the tet, so lattice points on boundary
// faces land exactly on the boundary surface.
#pragma once
#include "skewframe/meshing/hex_mesh.h"
#include "skewframe/meshing/integer_grid_map_3d.h"

namespace skewframe {

struct HexExtraction3D {
  HexMesh mesh;
  std::vector<char> boundary_vertex;  // #V: the vertex lies on a boundary face of the tet mesh
  int lattice_points = 0;             // distinct (lattice point, region) vertices found
  int cells_inside = 0;               // lattice cells whose centre is inside the image
  int incomplete_cells = 0;           // of those, cells with a corner missing (no hex made)
};

HexExtraction3D extract_hexes_3d(const TetMesh& mesh, const TetTopology& topo, const GridMap3D& map,
                                 double tolerance = 1e-7);

}  // namespace skewframe
