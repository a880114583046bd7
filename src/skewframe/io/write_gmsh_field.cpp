// gmsh .msh (4.1, ASCII) field files: the elements as one discrete entity written
// through the gmsh SDK, followed by element data views written here, so that gmsh opens
// the mesh with its views. Here: the shared writer (gmsh_field_writer.h) and the 2D
// field (triangles as one discrete surface, views u, v as 3D vectors and angle_deg).
// The gmsh work happens in a GmshSession, in a temporary model; the models and the
// options touched are restored afterwards.
#include <gmsh.h>

#include <cerrno>
#include <cstring>
#include <map>

#include "skewframe/core/errors.h"
#include "skewframe/io/field_outputs_2d.h"
#include "skewframe/io/gmsh_field_writer.h"
#include "skewframe/io/gmsh_session.h"
#include "skewframe/io/output_error.h"

namespace skewframe {
namespace {

constexpr const char* kModel = "skewframe_field";

// Saves the file-format options this writer changes and the current model, and
// restores them: an enclosing GmshSession of the caller keeps its state.
class KeptGmshState {
 public:
  KeptGmshState() {
    for (const char* name : {"Mesh.MshFileVersion", "Mesh.Binary"})
      saved_[name] = get(name);
    gmsh::model::getCurrent(previous_model_);
  }
  ~KeptGmshState() {
    try {
      for (const auto& [name, value] : saved_) gmsh::option::setNumber(name, value);
      std::vector<std::string> models;
      gmsh::model::list(models);
      for (const std::string& m : models)
        if (m == previous_model_) { gmsh::model::setCurrent(m); break; }
    } catch (...) {
    }
  }
  KeptGmshState(const KeptGmshState&) = delete;
  KeptGmshState& operator=(const KeptGmshState&) = delete;

 private:
  static double get(const char* name) {
    double v = 0;
    gmsh::option::getNumber(name, v);
    return v;
  }
  std::map<std::string, double> saved_;
  std::string previous_model_;
};

// The temporary model, removed on scope exit.
struct TemporaryModel {
  TemporaryModel() { gmsh::model::add(kModel); }
  ~TemporaryModel() {
    try {
      gmsh::model::remove();  // the current model: nothing in between changes it
    } catch (...) {
    }
  }
};

// The mesh through gmsh (one discrete entity).
void write_mesh(const std::string& path, const detail::MshField& field) {
  const std::size_t nv = field.coords.size() / 3;
  const int ne = field.num_elements;
  TemporaryModel model;
  const int entity = gmsh::model::addDiscreteEntity(field.dim);
  std::vector<std::size_t> node_tags(nv);
  for (std::size_t i = 0; i < nv; ++i) node_tags[i] = i + 1;
  gmsh::model::mesh::addNodes(field.dim, entity, node_tags, field.coords);
  std::vector<std::size_t> elem_tags(ne);
  for (int t = 0; t < ne; ++t) elem_tags[t] = t + 1;
  gmsh::model::mesh::addElementsByType(entity, field.element_type, elem_tags,
                                       field.element_nodes);
  gmsh::option::setNumber("Mesh.MshFileVersion", 4.1);
  gmsh::option::setNumber("Mesh.Binary", 0);
  gmsh::write(path);
}

// The views, appended as $ElementData sections (MSH 4.1: one string tag, the name; one
// real tag, the time 0; three integer tags, the step 0, the components and the count),
// written here rather than by gmsh, whose view writer adds an $InterpolationScheme
// block (a P1 interpolation that does not belong to element-constant data).
void append_views(const std::string& path, const detail::MshField& field) {
  errno = 0;
  std::ofstream out(path, std::ios::out | std::ios::app);
  if (!out) throw OutputError(path, errno ? std::strerror(errno) : "cannot open file");
  out.imbue(std::locale(std::locale::classic(), new detail::ShortestDoublePut));
  for (const detail::MshElementView& v : field.views) {
    std::string name = v.name;
    for (char& c : name)
      if (c == '"') c = '\'';
    out << "$ElementData\n1\n\"" << name << "\"\n1\n0\n3\n0\n" << v.components << '\n'
        << field.num_elements << '\n';
    for (int t = 0; t < field.num_elements; ++t) {
      const std::vector<double> values = v.value_of(t);
      SKEWFRAME_CHECK(static_cast<int>(values.size()) == v.components);
      out << t + 1;
      for (double x : values) out << ' ' << x;
      out << '\n';
    }
    out << "$EndElementData\n";
  }
  close_output_file(out, path);
}

}  // namespace

void detail::write_field_msh(const std::string& path, const MshField& field) {
  SKEWFRAME_CHECK(field.coords.size() % 3 == 0);
  SKEWFRAME_CHECK(field.num_elements == 0 ||
                  field.element_nodes.size() % std::size_t(field.num_elements) == 0);
  {  // Fail early, with the system's reason, when the file cannot be created.
    std::ofstream probe = open_output_file(path);
    close_output_file(probe, path);
  }
  GmshSession session;  // quiet gmsh, errors logged rather than thrown
  try {
    KeptGmshState kept;
    write_mesh(path, field);
  } catch (const std::exception& e) {
    throw OutputError(path, std::string("gmsh: ") + e.what());
  } catch (...) {  // gmsh may throw non-standard values
    throw OutputError(path, "gmsh failed to write the file");
  }
  const std::vector<std::string> errors = session.errors();
  if (!errors.empty()) throw OutputError(path, "gmsh: " + errors.front());
  append_views(path, field);
}

void write_field_msh_2d(const std::string& path, const FieldView2D& view) {
  const TriMesh2D& mesh = view.mesh;
  const int nv = mesh.num_vertices(), nf = mesh.num_facets();
  SKEWFRAME_CHECK(view.field.size() == nf);
  detail::MshField msh;
  msh.dim = 2;
  msh.element_type = 2;  // 3-node triangle
  msh.coords.reserve(3 * std::size_t(nv));
  for (int v = 0; v < nv; ++v) {
    const Vec3 p = mesh.point3d(v);
    msh.coords.insert(msh.coords.end(), {p.x(), p.y(), p.z()});
  }
  msh.num_elements = nf;
  msh.element_nodes.reserve(3 * std::size_t(nf));
  for (const Tri& t : mesh.triangles)
    for (int v : t) msh.element_nodes.push_back(v + 1);
  auto direction = [&](int t, const Vec2& xb) {
    const Vec3 d = mesh.dir3d(t, line_direction(xb));
    return std::vector<double>{d.x(), d.y(), d.z()};
  };
  msh.views.push_back({"u", 3, [&](int t) { return direction(t, view.field.ub[t]); }});
  msh.views.push_back({"v", 3, [&](int t) { return direction(t, view.field.vb[t]); }});
  msh.views.push_back({"angle_deg", 1, [&](int t) {
    return std::vector<double>{rad2deg(frame_acute_angle(view.field.ub[t], view.field.vb[t]))};
  }});
  detail::write_field_msh(path, msh);
}

}  // namespace skewframe
