// gmsh .msh (4.1, ASCII) field files written through the gmsh SDK: the elements as one
// discrete entity, followed by element data views, so that gmsh opens the mesh with its
// views. Here: the shared writer (gmsh_field_writer.h) and the 2D field (triangles as
// one discrete surface, views u, v as 3D vectors and angle_deg). The work happens in a
// GmshSession, in a temporary model; models, views and the options touched are
// restored afterwards.
#include <gmsh.h>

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
    for (const char* name : {"Mesh.MshFileVersion", "Mesh.Binary", "PostProcessing.SaveMesh"})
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

// The temporary model and its views, removed on scope exit.
struct TemporaryModel {
  std::vector<int> views;
  TemporaryModel() { gmsh::model::add(kModel); }
  ~TemporaryModel() {
    try {
      for (int v : views) gmsh::view::remove(v);
      gmsh::model::remove();  // the current model: nothing in between changes it
    } catch (...) {
    }
  }
};

void write_msh(const std::string& path, const detail::MshField& field) {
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

  for (const detail::MshElementView& v : field.views) {
    std::vector<std::vector<double>> data(ne);
    for (int t = 0; t < ne; ++t) data[t] = v.value_of(t);
    const int tag = gmsh::view::add(v.name);
    model.views.push_back(tag);
    gmsh::view::addModelData(tag, 0, kModel, "ElementData", elem_tags, data, 0.0, v.components);
  }

  gmsh::option::setNumber("Mesh.MshFileVersion", 4.1);
  gmsh::option::setNumber("Mesh.Binary", 0);
  gmsh::option::setNumber("PostProcessing.SaveMesh", 0);  // the mesh is written once, first
  gmsh::write(path);
  for (int tag : model.views) gmsh::view::write(tag, path, /*append=*/true);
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
    write_msh(path, field);
  } catch (const std::exception& e) {
    throw OutputError(path, std::string("gmsh: ") + e.what());
  } catch (...) {  // gmsh may throw non-standard values
    throw OutputError(path, "gmsh failed to write the file");
  }
  const std::vector<std::string> errors = session.errors();
  if (!errors.empty()) throw OutputError(path, "gmsh: " + errors.front());
}

void write_field_msh_2d(const std::string& path, const FieldView2D& view) {
  const TriMesh2D& mesh = view.mesh;
  const int nv = mesh.num_vertices(), nf = mesh.num_facets();
  SKEWFRAME_CHECK(view.field.size() == nf);
  detail::MshField msh;
  msh.dim = 2;
  msh.element_type = 2;  // 3-node triangle
  msh.coords.reserve(3 * std::size_t(nv));
  for (const Vec2& q : mesh.vertices) {
    const Vec3 p = mesh.plane.to3d(q);
    msh.coords.insert(msh.coords.end(), {p.x(), p.y(), p.z()});
  }
  msh.num_elements = nf;
  msh.element_nodes.reserve(3 * std::size_t(nf));
  for (const Tri& t : mesh.triangles)
    for (int v : t) msh.element_nodes.push_back(v + 1);
  auto direction = [&](const Vec2& xb) {
    const Vec3 d = mesh.plane.dir3d(line_direction(xb));
    return std::vector<double>{d.x(), d.y(), d.z()};
  };
  msh.views.push_back({"u", 3, [&](int t) { return direction(view.field.ub[t]); }});
  msh.views.push_back({"v", 3, [&](int t) { return direction(view.field.vb[t]); }});
  msh.views.push_back({"angle_deg", 1, [&](int t) {
    return std::vector<double>{rad2deg(frame_acute_angle(view.field.ub[t], view.field.vb[t]))};
  }});
  detail::write_field_msh(path, msh);
}

}  // namespace skewframe
