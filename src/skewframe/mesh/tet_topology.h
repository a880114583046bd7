// TetTopology: face and edge connectivity of a TetMesh.
//  - faces[f] = sorted vertex triple; face_tets[f] = {k0, k1} (k1 = -1 on the boundary)
//  - tet_faces[k][i] = the face opposite vertex i of tet k
//  - pairs: interior faces = the set E of adjacent tet pairs (MATH.md sec. 1)
//  - boundary_faces: boundary face ids; boundary_tri[j] is boundary_faces[j] oriented
//    with its normal pointing out of the domain, boundary_normal[j] its unit normal
//  - edges[e] = {a, b}, a < b; edge_tets[e] = tets around the edge, in cyclic order
//    (for an interior edge, consecutive tets share a face and the last shares a face
//    with the first; for a boundary edge the cycle is open and starts and ends at
//    tets with a boundary face on the edge); edge_boundary[e] = 1 when on the boundary
//    (some boundary face contains the edge). Rings run counter-clockwise about
//    a -> b (right-hand rule); an interior ring starts at its tet of smallest id. An
//    edge where the domain pinches (several fans) lists the fans one after another.
//  - ids (faces, edges) are numbered in order of first occurrence over the tets.
#pragma once
#include <vector>

#include "skewframe/core/types.h"
#include "skewframe/mesh/tet_mesh.h"

namespace skewframe {

struct TetTopology {
  std::vector<Tri> faces;
  std::vector<std::array<int, 2>> face_tets;
  std::vector<std::array<int, 4>> tet_faces;
  std::vector<int> pairs;
  std::vector<int> boundary_faces;
  std::vector<Tri> boundary_tri;
  std::vector<Vec3> boundary_normal;
  std::vector<Seg> edges;
  std::vector<std::vector<int>> edge_tets;
  std::vector<char> edge_boundary;
  std::vector<char> boundary_vertex;
  int num_components = 0;
  std::vector<int> component;  // per tet

  bool is_boundary_face(int f) const { return face_tets[f][1] < 0; }
  // V - E + F - T of the tet complex.
  int euler_characteristic() const;
};

// Throws InputError on non-manifold faces (shared by more than two tets) and on two
// tets lying on the same side of their common face (the mesh folds over itself).
TetTopology build_tet_topology(const TetMesh& mesh);

}  // namespace skewframe
