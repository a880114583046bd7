// The frames as gmsh line segments (frames.pos) and the option file gmsh merges after
// field.msh (field.msh.opt), see gmsh_field_writer.h.
#include <cstdio>

#include "skewframe/core/errors.h"
#include "skewframe/io/field_outputs_2d.h"
#include "skewframe/io/field_outputs_3d.h"
#include "skewframe/io/gmsh_field_writer.h"
#include "skewframe/io/output_error.h"

namespace skewframe {

void detail::write_frames_pos(const std::string& path, const std::vector<FrameSegment>& segments) {
  std::ofstream out = open_output_file(path);
  out << "// skewframe: the frames, one segment per direction through each facet centroid\n"
         "// (value: 0 u, 1 v, 2 w)\n"
         "View \"frames\" {\n";
  char line[320];
  for (const FrameSegment& s : segments) {
    // 9 digits: plenty for a picture, and a third of the full-precision size.
    std::snprintf(line, sizeof line, "SL(%.9g,%.9g,%.9g,%.9g,%.9g,%.9g){%d,%d};\n", s.a[0], s.a[1], s.a[2], s.b[0],
                  s.b[1], s.b[2], s.direction, s.direction);
    out << line;
  }
  out << "};\n";
  close_output_file(out, path);
}

void detail::write_frames_opt(const std::string& path, int msh_views, int vector_views, int directions,
                              const std::string& pos_name) {
  std::ofstream out = open_output_file(path);
  out << "// gmsh reads this file after the .msh file of the same name: the frames as segments\n"
         "// through the facet centroids (" << pos_name << ", both signs) instead of the one-sided\n"
         "// arrows of the vector views, which are hidden (View > Visible shows them again).\n"
         "skewframe_first_view = PostProcessing.NbViews - " << msh_views << ";\n";
  for (int i = 0; i < vector_views; ++i)
    out << "View[skewframe_first_view + " << i << "].Visible = 0;\n";
  out << "Merge \"" << pos_name << "\";\n"
      << "View[PostProcessing.NbViews - 1].LineWidth = 2;\n"
      << "View[PostProcessing.NbViews - 1].ShowScale = 0;\n"
      << "View[PostProcessing.NbViews - 1].RangeType = 2;\n"
      << "View[PostProcessing.NbViews - 1].CustomMin = 0;\n"
      << "View[PostProcessing.NbViews - 1].CustomMax = " << directions - 1 << ";\n";
  close_output_file(out, path);
}

void write_frames_pos_2d(const std::string& path, const FieldView2D& view) {
  const TriMesh2D& mesh = view.mesh;
  SKEWFRAME_CHECK(view.field.size() == mesh.num_facets());
  std::vector<detail::FrameSegment> segments;
  segments.reserve(2 * std::size_t(mesh.num_facets()));
  for (int t = 0; t < mesh.num_facets(); ++t) {
    const double h = frame_segment_half_length_2d(mesh, t);
    for (int i = 0; i < 2; ++i) {
      const Vec2 d = line_direction(i == 0 ? view.field.ub[t] : view.field.vb[t]);
      const Vec3 a = mesh.at3d(t, -h * d), b = mesh.at3d(t, h * d);
      segments.push_back({{a.x(), a.y(), a.z()}, {b.x(), b.y(), b.z()}, i});
    }
  }
  detail::write_frames_pos(path, segments);
}

void write_frames_pos_3d(const std::string& path, const FieldView3D& view) {
  const TetMesh& mesh = view.mesh;
  SKEWFRAME_CHECK(view.field.size() == mesh.num_facets());
  std::vector<detail::FrameSegment> segments;
  segments.reserve(3 * std::size_t(mesh.num_facets()));
  for (int k = 0; k < mesh.num_facets(); ++k) {
    const double h = frame_segment_half_length_3d(mesh, k);
    const Vec3 c = mesh.centroid(k);
    for (int i = 0; i < 3; ++i) {
      const Vec3 a = c - h * view.field.dirs[k][i], b = c + h * view.field.dirs[k][i];
      segments.push_back({{a.x(), a.y(), a.z()}, {b.x(), b.y(), b.z()}, i});
    }
  }
  detail::write_frames_pos(path, segments);
}

}  // namespace skewframe
