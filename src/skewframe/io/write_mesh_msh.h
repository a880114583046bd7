// The mesh a field was computed on, as a plain gmsh .msh (4.1) file (no views), so that
// a run on a CAD model leaves the mesh its field belongs to.
#pragma once
#include <string>

#include "skewframe/mesh/tet_mesh.h"
#include "skewframe/mesh/tri_mesh.h"

namespace skewframe {

void write_mesh_msh_2d(const std::string& path, const TriMesh2D& mesh);
void write_mesh_msh_3d(const std::string& path, const TetMesh& mesh);

}  // namespace skewframe
