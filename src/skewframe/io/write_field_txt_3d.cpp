// Plain text file of a 3D field: a '#' comment header describing the columns, then one
// line per tet: `facet ux uy uz vx vy vz wx wy wz min_angle_deg fixed` (unit directions,
// full precision).
#include "skewframe/core/errors.h"
#include "skewframe/io/field_outputs_3d.h"
#include "skewframe/io/output_error.h"

namespace skewframe {

void write_field_txt_3d(const std::string& path, const FieldView3D& view) {
  const TetMesh& mesh = view.mesh;
  const int nk = mesh.num_facets();
  SKEWFRAME_CHECK(view.field.size() == nk);
  SKEWFRAME_CHECK(view.constraints.facets.empty() ||
                  static_cast<int>(view.constraints.facets.size()) == nk);

  std::ofstream out = open_output_file(path);
  out << "# skewframe 3D frame field\n"
      << "# mesh: " << mesh.source << "\n"
      << "# tets: " << nk << "\n"
      << "# One line per tet, in the order of the input tets. Columns:\n"
      << "#   facet          0-based tet id\n"
      << "#   ux uy uz       first frame direction, unit vector (its sign is irrelevant)\n"
      << "#   vx vy vz       second frame direction, unit vector (its sign is irrelevant)\n"
      << "#   wx wy wz       third frame direction, unit vector (its sign is irrelevant)\n"
      << "#   min_angle_deg  smallest acute angle between two of the directions, in degrees\n"
      << "#   fixed          number of directions fixed by constraints (0 to 3)\n"
      << "# facet ux uy uz vx vy vz wx wy wz min_angle_deg fixed\n";
  out.precision(17);
  for (int k = 0; k < nk; ++k) {
    const auto& f = view.field.dirs[k];
    out << k;
    for (const Vec3& d : f) out << ' ' << d.x() << ' ' << d.y() << ' ' << d.z();
    const int fixed = view.constraints.facets.empty() ? 0 : view.constraints.facets[k].count;
    out << ' ' << min_frame_angle_deg_3d(f) << ' ' << fixed << '\n';
  }
  close_output_file(out, path);
}

}  // namespace skewframe
