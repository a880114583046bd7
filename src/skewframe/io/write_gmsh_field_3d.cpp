// gmsh .msh (4.1, ASCII) file of a 3D field, written through the gmsh SDK by the shared
// field writer (gmsh_field_writer.h): the tets as one discrete volume (element type 4),
// followed by element data views u, v, w (unit 3D vectors) and min_angle_deg, so that
// gmsh opens the mesh with the four views. The caller's gmsh state is kept.
#include "skewframe/core/errors.h"
#include "skewframe/io/field_outputs_3d.h"
#include "skewframe/io/gmsh_field_writer.h"

namespace skewframe {

void write_field_msh_3d(const std::string& path, const FieldView3D& view) {
  const TetMesh& mesh = view.mesh;
  const int nv = mesh.num_vertices(), nk = mesh.num_facets();
  SKEWFRAME_CHECK(view.field.size() == nk);
  const auto& dirs = view.field.dirs;
  detail::MshField msh;
  msh.dim = 3;
  msh.element_type = 4;  // 4-node tetrahedron, same vertex order (positive volume)
  msh.coords.reserve(3 * std::size_t(nv));
  for (const Vec3& p : mesh.vertices) msh.coords.insert(msh.coords.end(), {p.x(), p.y(), p.z()});
  msh.num_elements = nk;
  msh.element_nodes.reserve(4 * std::size_t(nk));
  for (const Tet& k : mesh.tets)
    for (int v : k) msh.element_nodes.push_back(v + 1);
  const char* names[3] = {"u", "v", "w"};
  for (int i = 0; i < 3; ++i)
    msh.views.push_back({names[i], 3, [&dirs, i](int k) {
      const Vec3& d = dirs[k][i];
      return std::vector<double>{d.x(), d.y(), d.z()};
    }});
  msh.views.push_back({"min_angle_deg", 1, [&dirs](int k) {
    return std::vector<double>{min_frame_angle_deg_3d(dirs[k])};
  }});
  detail::write_field_msh(path, msh);
}

}  // namespace skewframe
