// Reader of a 2D field.txt (see read_field_txt_2d.h).
#include "skewframe/io/read_field_txt_2d.h"

#include <cmath>
#include <sstream>

#include "skewframe/core/errors.h"
#include "skewframe/io/read_mesh.h"

namespace skewframe {

FrameField2D read_field_txt_2d(const std::string& path, const TriMesh2D& mesh) {
  const std::string data = read_file_contents(path);
  std::istringstream in(data);
  FrameField2D field;
  field.resize(mesh.num_facets());
  std::string line;
  int line_no = 0, count = 0;
  while (std::getline(in, line)) {
    ++line_no;
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    std::istringstream ls(line);
    long long facet = -1;
    double c[6];
    if (!(ls >> facet >> c[0] >> c[1] >> c[2] >> c[3] >> c[4] >> c[5])) {
      throw InputError(path + ": line " + std::to_string(line_no) + ": expected 'facet ux uy uz vx vy vz ...'");
    }
    if (facet != count) {
      throw InputError(path + ": line " + std::to_string(line_no) + ": facet " + std::to_string(facet) +
                       " where facet " + std::to_string(count) + " was expected");
    }
    if (count >= mesh.num_facets()) {
      throw InputError(path + ": line " + std::to_string(line_no) + ": more facets than the mesh's " +
                       std::to_string(mesh.num_facets()) + " (the field belongs to another mesh)");
    }
    for (double x : c) {
      if (!std::isfinite(x)) throw InputError(path + ": line " + std::to_string(line_no) + ": non-finite value");
    }
    const Vec3 u(c[0], c[1], c[2]), v(c[3], c[4], c[5]);
    const Vec2 u2 = mesh.local(count, u), v2 = mesh.local(count, v);
    if (!(u2.norm() > 1e-6) || !(v2.norm() > 1e-6)) {
      throw InputError(path + ": line " + std::to_string(line_no) + ": a direction is zero or not in the facet's plane");
    }
    field.ub[count] = double_angle(u2);
    field.vb[count] = double_angle(v2);
    ++count;
  }
  if (count != mesh.num_facets()) {
    throw InputError(path + ": " + std::to_string(count) + " facets, the mesh has " + std::to_string(mesh.num_facets()) +
                     " (the field belongs to another mesh: pass the mesh.msh of the same run)");
  }
  return field;
}

}  // namespace skewframe
