// Splitting a mesh into its connected components (see components.h).
#include "skewframe/mesh/components.h"

#include "skewframe/core/errors.h"

namespace skewframe {

namespace {

// Facets of each component, in increasing order.
std::vector<std::vector<int>> facets_by_component(const std::vector<int>& component, int count) {
  std::vector<std::vector<int>> out(count);
  for (int f = 0; f < static_cast<int>(component.size()); ++f) {
    SKEWFRAME_CHECK(component[f] >= 0 && component[f] < count);
    out[component[f]].push_back(f);
  }
  return out;
}

// Local ids of the vertices of `cells` (in order of first use), rewriting `cells`.
template <class Cell>
std::vector<int> localize(std::vector<Cell>& cells, int num_vertices) {
  std::vector<int> local(num_vertices, -1), global;
  for (auto& c : cells)
    for (int& v : c) {
      if (local[v] < 0) {
        local[v] = static_cast<int>(global.size());
        global.push_back(v);
      }
      v = local[v];
    }
  return global;
}

}  // namespace

std::vector<Component2D> split_components_2d(const TriMesh2D& mesh, const TriTopology& topo) {
  std::vector<Component2D> out;
  for (auto& facets : facets_by_component(topo.component, topo.num_components)) {
    Component2D c;
    c.mesh.source = mesh.source;
    c.mesh.plane = mesh.plane;
    for (int f : facets) {
      c.mesh.triangles.push_back(mesh.triangles[f]);
      if (mesh.is_surface()) c.mesh.basis.push_back(mesh.basis[f]);
    }
    c.vertices = localize(c.mesh.triangles, mesh.num_vertices());
    for (int v : c.vertices) {
      c.mesh.vertices.push_back(mesh.vertices[v]);
      if (mesh.is_surface()) c.mesh.points.push_back(mesh.points[v]);
      c.mesh.raw_vertex.push_back(mesh.raw_vertex.empty() ? v : mesh.raw_vertex[v]);
    }
    c.facets = std::move(facets);
    out.push_back(std::move(c));
  }
  return out;
}

std::vector<Component3D> split_components_3d(const TetMesh& mesh, const TetTopology& topo) {
  std::vector<Component3D> out;
  for (auto& facets : facets_by_component(topo.component, topo.num_components)) {
    Component3D c;
    c.mesh.source = mesh.source;
    for (int k : facets) c.mesh.tets.push_back(mesh.tets[k]);
    c.vertices = localize(c.mesh.tets, mesh.num_vertices());
    for (int v : c.vertices) {
      c.mesh.vertices.push_back(mesh.vertices[v]);
      c.mesh.raw_vertex.push_back(mesh.raw_vertex.empty() ? v : mesh.raw_vertex[v]);
    }
    c.facets = std::move(facets);
    out.push_back(std::move(c));
  }
  return out;
}

}  // namespace skewframe
