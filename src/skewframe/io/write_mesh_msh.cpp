// Plain mesh output through the shared gmsh writer (gmsh_field_writer.h) with no views.
#include "skewframe/io/write_mesh_msh.h"

#include "skewframe/io/gmsh_field_writer.h"

namespace skewframe {

void write_mesh_msh_2d(const std::string& path, const TriMesh2D& mesh) {
  detail::MshField msh;
  msh.dim = 2;
  msh.element_type = 2;
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    const Vec3 q = mesh.point3d(v);
    msh.coords.insert(msh.coords.end(), {q.x(), q.y(), q.z()});
  }
  for (const Tri& t : mesh.triangles) {
    for (int v : t) msh.element_nodes.push_back(static_cast<std::size_t>(v) + 1);
  }
  msh.num_elements = mesh.num_facets();
  detail::write_field_msh(path, msh);
}

void write_mesh_msh_3d(const std::string& path, const TetMesh& mesh) {
  detail::MshField msh;
  msh.dim = 3;
  msh.element_type = 4;
  for (const Vec3& q : mesh.vertices) msh.coords.insert(msh.coords.end(), {q.x(), q.y(), q.z()});
  for (const Tet& t : mesh.tets) {
    for (int v : t) msh.element_nodes.push_back(static_cast<std::size_t>(v) + 1);
  }
  msh.num_elements = mesh.num_facets();
  detail::write_field_msh(path, msh);
}

}  // namespace skewframe
