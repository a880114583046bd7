// Reader of a 3D field.txt (see read_field_txt_3d.h).
#include "skewframe/io/read_field_txt_3d.h"

#include <cmath>
#include <sstream>

#include "skewframe/core/errors.h"
#include "skewframe/io/read_mesh.h"

namespace skewframe {

FrameField3D read_field_txt_3d(const std::string& path, const TetMesh& mesh) {
  const std::string data = read_file_contents(path);
  std::istringstream in(data);
  FrameField3D field;
  field.dirs.resize(mesh.num_facets());
  std::string line;
  int line_no = 0, count = 0;
  while (std::getline(in, line)) {
    ++line_no;
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    const std::string where = path + ": line " + std::to_string(line_no) + ": ";
    std::istringstream ls(line);
    long long facet = -1;
    double c[9];
    if (!(ls >> facet >> c[0] >> c[1] >> c[2] >> c[3] >> c[4] >> c[5] >> c[6] >> c[7] >> c[8])) {
      throw InputError(where + "expected 'facet ux uy uz vx vy vz wx wy wz ...'");
    }
    if (facet != count) {
      throw InputError(where + "tet " + std::to_string(facet) + " where tet " + std::to_string(count) + " was expected");
    }
    if (count >= mesh.num_facets()) {
      throw InputError(where + "more tets than the mesh's " + std::to_string(mesh.num_facets()) + " (the field belongs to another mesh)");
    }
    for (double x : c) {
      if (!std::isfinite(x)) throw InputError(where + "non-finite value");
    }
    for (int d = 0; d < 3; ++d) {
      const Vec3 v(c[3 * d], c[3 * d + 1], c[3 * d + 2]);
      if (!(v.norm() > 1e-6)) throw InputError(where + "a direction is zero");
      field.dirs[count][d] = v.normalized();
    }
    ++count;
  }
  if (count != mesh.num_facets()) {
    throw InputError(path + ": " + std::to_string(count) + " tets, the mesh has " + std::to_string(mesh.num_facets()) +
                     " (the field belongs to another mesh: pass the mesh.msh of the same run)");
  }
  return field;
}

}  // namespace skewframe
