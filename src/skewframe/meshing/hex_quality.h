// Quality and fit of a hex mesh against the tet mesh it was extracted from: the scaled
// Jacobian of every corner (the determinant of the three unit edge vectors leaving it,
// right-handed; a hex's value is the minimum over its 8 corners, as in Verdict's
// hex scaled Jacobian without the centre term), the volume (2 x 2 x 2 Gauss quadrature
// of the trilinear map, exact for it), the largest distance of the boundary hex vertices
// (those on a hex face used once) to the tet mesh's boundary triangles, the edge
// valences (interior edges of valence other than 4 are irregular) and conformity (a
// face shared by more than two hexes).
#pragma once
#include <map>
#include <utility>
#include <vector>

#include "skewframe/mesh/tet_mesh.h"
#include "skewframe/mesh/tet_topology.h"
#include "skewframe/meshing/hex_mesh.h"

namespace skewframe {

struct HexQuality3D {
  int hexes = 0, vertices = 0;
  double sj_min = 0, sj_mean = 0;
  std::vector<std::pair<double, int>> sj_histogram;  // (bin upper edge, count), bins of 0.1 over [-1, 1]
  int non_positive_corners = 0;                     // corners with scaled Jacobian <= 0
  double volume = 0, reference_volume = 0, volume_error = 0;  // |V - V_ref| / V_ref
  double boundary_distance = 0;      // largest distance of a boundary hex vertex to the input boundary
  int boundary_vertices = 0;
  int non_manifold_faces = 0;        // faces shared by more than two hexes
  std::map<int, int> interior_irregular_edges;  // valence -> count (valence != 4)
  std::map<int, int> boundary_edge_valence;     // valence -> count, all boundary edges
  int irregular_interior_edges() const {
    int n = 0;
    for (const auto& [v, c] : interior_irregular_edges) n += c;
    return n;
  }
};

// Minimum corner scaled Jacobian of hex h.
double hex_scaled_jacobian(const HexMesh& m, int h);
// Volume of hex h (trilinear map).
double hex_volume(const HexMesh& m, int h);
// Distance from p to the triangle (a, b, c).
double point_triangle_distance(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

HexQuality3D hex_quality_3d(const HexMesh& hexes, const TetMesh& mesh, const TetTopology& topo);

}  // namespace skewframe
