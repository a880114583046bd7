// OBJ, gmsh and VTU writers of a 2D quad mesh (see quad_outputs_2d.h).
#include <map>
#include <set>

#include "skewframe/io/gmsh_field_writer.h"
#include "skewframe/io/output_error.h"
#include "skewframe/io/quad_outputs_2d.h"
#include "skewframe/io/vtk_xml.h"
#include "skewframe/meshing/quad_quality.h"

namespace skewframe {

std::vector<int> quad_valences(const QuadMesh2D& Q) {
  std::set<std::pair<int, int>> edges;
  for (const auto& q : Q.quads)
    for (int i = 0; i < 4; ++i) edges.insert({std::min(q[i], q[(i + 1) % 4]), std::max(q[i], q[(i + 1) % 4])});
  std::vector<int> val(Q.num_vertices(), 0);
  for (const auto& [a, b] : edges) { ++val[a]; ++val[b]; }
  return val;
}

std::vector<char> quad_boundary_vertices(const QuadMesh2D& Q) {
  std::map<std::pair<int, int>, int> count;
  for (const auto& q : Q.quads)
    for (int i = 0; i < 4; ++i) ++count[{std::min(q[i], q[(i + 1) % 4]), std::max(q[i], q[(i + 1) % 4])}];
  std::vector<char> b(Q.num_vertices(), 0);
  for (const auto& [e, c] : count) if (c == 1) b[e.first] = b[e.second] = 1;
  return b;
}

namespace {
double quad_sj(const QuadMesh2D& Q, int i) { return quad_scaled_jacobian(Q, i); }
}  // namespace

void write_quad_obj(const std::string& path, const QuadMesh2D& Q) {
  std::ofstream out = open_output_file(path);
  out.precision(17);
  out << "# skewframe quad mesh: " << Q.num_vertices() << " vertices, " << Q.num_quads() << " quads\n";
  for (int i = 0; i < Q.num_vertices(); ++i) {
    const Vec3 x = Q.point3d(i);
    out << "v " << x.x() << ' ' << x.y() << ' ' << x.z() << '\n';
  }
  for (const auto& q : Q.quads) out << "f " << q[0] + 1 << ' ' << q[1] + 1 << ' ' << q[2] + 1 << ' ' << q[3] + 1 << '\n';
  close_output_file(out, path);
}

void write_quad_msh(const std::string& path, const QuadMesh2D& Q) {
  detail::MshField msh;
  msh.dim = 2;
  msh.element_type = 3;  // 4-node quadrangle
  for (int i = 0; i < Q.num_vertices(); ++i) {
    const Vec3 x = Q.point3d(i);
    msh.coords.insert(msh.coords.end(), {x.x(), x.y(), x.z()});
  }
  for (const auto& q : Q.quads)
    for (int v : q) msh.element_nodes.push_back(static_cast<std::size_t>(v) + 1);
  msh.num_elements = Q.num_quads();
  msh.views.push_back({"scaled_jacobian", 1, [&Q](int i) { return std::vector<double>{quad_sj(Q, i)}; }});
  detail::write_field_msh(path, msh);
}

void write_quad_vtu(const std::string& path, const QuadMesh2D& Q, VtkEncoding encoding) {
  using namespace vtk;
  const int nv = Q.num_vertices(), nq = Q.num_quads();
  const auto val = quad_valences(Q);
  const auto bnd = quad_boundary_vertices(Q);
  Document doc("UnstructuredGrid", {{"NumberOfPoints", nv}, {"NumberOfCells", nq}});
  doc.section("PointData");
  doc.add(scalars(Type::Int32, "valence", nv, [&](int i) { return val[i]; }));
  doc.add(scalars(Type::UInt8, "boundary", nv, [&](int i) { return int(bnd[i]); }));
  doc.section("CellData");
  doc.add(scalars(Type::Float64, "scaled_jacobian", nq, [&](int i) { return quad_sj(Q, i); }));
  add_points(doc, nv, [&](int i) { return Q.point3d(i); });
  add_cells(doc, nq, 4, kQuad, [&](int c, int k) { return Q.quads[c][k]; });
  doc.write(path, encoding);
}

}  // namespace skewframe
