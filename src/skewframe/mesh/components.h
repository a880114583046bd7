// Connected components of a mesh as meshes of their own: facets joined through shared
// edges (2D, TriTopology::component) or faces (3D, TetTopology::component). The
// pipelines solve the MBO of each component separately (README "Bad input and exit
// codes": the stop rule and the explore phase's best iterate then hold per component,
// not for a sum in which a small component's energy is lost).
//  - Component2D/3D::mesh: the component's facets in increasing global order, its
//    vertices in order of first use; plane frame, source, raw_vertex and a surface's points and tangent bases carried over
//    (raw_vertex still indexes the RawMesh). Feature hints are not carried over.
//  - facets[i]: the global facet of local facet i; vertices[j]: the global vertex of
//    local vertex j.
#pragma once
#include <vector>

#include "skewframe/mesh/tet_mesh.h"
#include "skewframe/mesh/tet_topology.h"
#include "skewframe/mesh/tri_mesh.h"
#include "skewframe/mesh/tri_topology.h"

namespace skewframe {

struct Component2D {
  TriMesh2D mesh;
  std::vector<int> facets, vertices;
};

struct Component3D {
  TetMesh mesh;
  std::vector<int> facets, vertices;
};

// Components in the order of TriTopology::component / TetTopology::component (that
// of their smallest facet).
std::vector<Component2D> split_components_2d(const TriMesh2D& mesh, const TriTopology& topo);
std::vector<Component3D> split_components_3d(const TetMesh& mesh, const TetTopology& topo);

}  // namespace skewframe
