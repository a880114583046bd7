// gmsh .msh (4.1, ASCII) field file written through the gmsh SDK: the triangles as one
// discrete surface, followed by element data views u, v (3D vectors) and angle_deg,
// so that gmsh opens the mesh with the three views. The work happens in a GmshSession,
// in a temporary model; models, views and the options touched are restored afterwards.
#include <gmsh.h>

#include <map>

#include "skewframe/core/errors.h"
#include "skewframe/io/field_outputs_2d.h"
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

void write_msh(const std::string& path, const FieldView2D& view) {
  const TriMesh2D& mesh = view.mesh;
  const int nv = mesh.num_vertices(), nf = mesh.num_facets();
  TemporaryModel model;

  const int surface = gmsh::model::addDiscreteEntity(2);
  std::vector<std::size_t> node_tags(nv);
  std::vector<double> coords;
  coords.reserve(3 * std::size_t(nv));
  for (int i = 0; i < nv; ++i) {
    node_tags[i] = i + 1;
    const Vec3 p = mesh.plane.to3d(mesh.vertices[i]);
    coords.insert(coords.end(), {p.x(), p.y(), p.z()});
  }
  gmsh::model::mesh::addNodes(2, surface, node_tags, coords);
  std::vector<std::size_t> elem_tags(nf), elem_nodes;
  elem_nodes.reserve(3 * std::size_t(nf));
  for (int t = 0; t < nf; ++t) {
    elem_tags[t] = t + 1;
    for (int v : mesh.triangles[t]) elem_nodes.push_back(v + 1);
  }
  gmsh::model::mesh::addElementsByType(surface, 2, elem_tags, elem_nodes);

  auto add_view = [&](const char* name, int components, auto value_of) {
    std::vector<std::vector<double>> data(nf);
    for (int t = 0; t < nf; ++t) data[t] = value_of(t);
    const int tag = gmsh::view::add(name);
    model.views.push_back(tag);
    gmsh::view::addModelData(tag, 0, kModel, "ElementData", elem_tags, data, 0.0, components);
  };
  auto direction = [&](const Vec2& xb) {
    const Vec3 d = mesh.plane.dir3d(line_direction(xb));
    return std::vector<double>{d.x(), d.y(), d.z()};
  };
  add_view("u", 3, [&](int t) { return direction(view.field.ub[t]); });
  add_view("v", 3, [&](int t) { return direction(view.field.vb[t]); });
  add_view("angle_deg", 1, [&](int t) {
    return std::vector<double>{rad2deg(frame_acute_angle(view.field.ub[t], view.field.vb[t]))};
  });

  gmsh::option::setNumber("Mesh.MshFileVersion", 4.1);
  gmsh::option::setNumber("Mesh.Binary", 0);
  gmsh::option::setNumber("PostProcessing.SaveMesh", 0);  // the mesh is written once, first
  gmsh::write(path);
  for (int tag : model.views) gmsh::view::write(tag, path, /*append=*/true);
}

}  // namespace

void write_field_msh_2d(const std::string& path, const FieldView2D& view) {
  SKEWFRAME_CHECK(view.field.size() == view.mesh.num_facets());
  {  // Fail early, with the system's reason, when the file cannot be created.
    std::ofstream probe = open_output_file(path);
    close_output_file(probe, path);
  }
  GmshSession session;  // quiet gmsh, errors logged rather than thrown
  try {
    KeptGmshState kept;
    write_msh(path, view);
  } catch (const std::exception& e) {
    throw OutputError(path, std::string("gmsh: ") + e.what());
  } catch (...) {  // gmsh may throw non-standard values
    throw OutputError(path, "gmsh failed to write the file");
  }
  const std::vector<std::string> errors = session.errors();
  if (!errors.empty()) throw OutputError(path, "gmsh: " + errors.front());
}

}  // namespace skewframe
