// Plain text field file: a '#' comment header describing the columns, then one line
// per facet: `facet ux uy uz vx vy vz angle_deg fixed` (3D unit directions, full
// precision).
#include "skewframe/core/errors.h"
#include "skewframe/io/field_outputs_2d.h"
#include "skewframe/io/output_error.h"

namespace skewframe {

void write_field_txt_2d(const std::string& path, const FieldView2D& view) {
  const TriMesh2D& mesh = view.mesh;
  const int nf = mesh.num_facets();
  SKEWFRAME_CHECK(view.field.size() == nf);
  SKEWFRAME_CHECK(view.constraints.facets.empty() ||
                  static_cast<int>(view.constraints.facets.size()) == nf);

  std::ofstream out = open_output_file(path);
  out << "# skewframe 2D frame field\n"
      << "# mesh: " << mesh.source << "\n"
      << "# facets: " << nf << "\n"
      << "# One line per facet, in the order of the input triangles. Columns:\n"
      << "#   facet      0-based facet id\n"
      << "#   ux uy uz   first frame direction, 3D unit vector (its sign is irrelevant)\n"
      << "#   vx vy vz   second frame direction, 3D unit vector (its sign is irrelevant)\n"
      << "#   angle_deg  acute angle between u and v, in degrees\n"
      << "#   fixed      number of directions fixed by constraints (0, 1 or 2)\n"
      << "# facet ux uy uz vx vy vz angle_deg fixed\n";
  out.precision(17);
  for (int t = 0; t < nf; ++t) {
    const Vec3 u = mesh.dir3d(t, line_direction(view.field.ub[t]));
    const Vec3 v = mesh.dir3d(t, line_direction(view.field.vb[t]));
    const double angle = rad2deg(frame_acute_angle(view.field.ub[t], view.field.vb[t]));
    const int fixed = view.constraints.facets.empty() ? 0 : view.constraints.facets[t].count;
    out << t << ' ' << u.x() << ' ' << u.y() << ' ' << u.z() << ' ' << v.x() << ' ' << v.y()
        << ' ' << v.z() << ' ' << angle << ' ' << fixed << '\n';
  }
  close_output_file(out, path);
}

}  // namespace skewframe
