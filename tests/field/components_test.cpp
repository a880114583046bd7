// Disconnected domains are solved component by component: a mesh of two disjoint
// domains gives, on each, the frames of that domain computed alone, and report.json
// lists one solve per component.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "skewframe/field/pipeline_2d.h"
#include "skewframe/field/pipeline_3d.h"
#include "skewframe/io/report_json.h"
#include "skewframe/mesh/components.h"
#include "support/test_domains.h"
#include "support/tet_domains.h"

using namespace skewframe;

namespace {

// `b` shifted by `shift`, appended to `a` (ids of b's points offset).
RawMesh disjoint_union(const RawMesh& a, RawMesh b, const Vec3& shift) {
  RawMesh u = a;
  const int off = static_cast<int>(a.points.size());
  for (auto& p : b.points) u.points.push_back(p + shift);
  for (auto t : b.triangles) {
    for (int& v : t) v += off;
    u.triangles.push_back(t);
  }
  for (auto t : b.tets) {
    for (int& v : t) v += off;
    u.tets.push_back(t);
  }
  u.lines.clear();
  u.corners.clear();
  u.line_tags.clear();
  u.triangle_tags.clear();
  if (b.tets.empty() && a.tets.empty()) u.tets.clear();
  return u;
}

RawMesh plain(RawMesh m) {  // no CAD hints: the same feature rule on the union and alone
  m.lines.clear();
  m.corners.clear();
  m.line_tags.clear();
  m.triangle_tags.clear();
  return m;
}

}  // namespace

TEST(Components, SplitKeepsFacetsAndVertices) {
  const RawMesh u = disjoint_union(plain(test::unit_square(0.3)), plain(test::rhombus(40, 0.3)), Vec3(5, 0, 0));
  const TriMesh2D m = planar_tri_mesh(u);
  const TriTopology topo = build_tri_topology(m);
  ASSERT_EQ(topo.num_components, 2);
  const auto comps = split_components_2d(m, topo);
  ASSERT_EQ(comps.size(), 2u);
  int total = 0;
  for (const auto& c : comps) {
    total += c.mesh.num_facets();
    for (std::size_t i = 0; i < c.facets.size(); ++i)
      for (int k = 0; k < 3; ++k) EXPECT_EQ(c.vertices[c.mesh.triangles[i][k]], m.triangles[c.facets[i]][k]);
    EXPECT_EQ(build_tri_topology(c.mesh).num_components, 1);
  }
  EXPECT_EQ(total, m.num_facets());
}

TEST(Components, TwoDisjointDomains2DSolveAsEachAlone) {
  const RawMesh a = plain(test::l_shape(0.12)), b = plain(test::disk(0.6, 0.15));
  const RawMesh u = disjoint_union(a, b, Vec3(3, 0.2, 0));
  FieldOptions2D opt;
  const FieldResult2D Ru = compute_field_2d(planar_tri_mesh(u), opt);
  RawMesh bs = b;
  for (auto& p : bs.points) p += Vec3(3, 0.2, 0);
  const FieldResult2D Ra = compute_field_2d(planar_tri_mesh(a), opt), Rb = compute_field_2d(planar_tri_mesh(bs), opt);
  ASSERT_EQ(Ru.mesh.num_facets(), Ra.mesh.num_facets() + Rb.mesh.num_facets());
  ASSERT_EQ(Ru.component_solves.size(), 2u);
  double worst = 0;
  for (int t = 0; t < Ru.mesh.num_facets(); ++t) {
    const bool first = t < Ra.mesh.num_facets();
    const FieldResult2D& R = first ? Ra : Rb;
    const int s = first ? t : t - Ra.mesh.num_facets();
    worst = std::max({worst, (Ru.field.ub[t] - R.field.ub[s]).norm(), (Ru.field.vb[t] - R.field.vb[s]).norm()});
  }
  EXPECT_LT(worst, 1e-6);
  EXPECT_NEAR(Ru.mbo.final_energy, Ra.mbo.final_energy + Rb.mbo.final_energy,
              1e-9 * (1 + Ru.mbo.final_energy));
  EXPECT_EQ(Ru.component_solves[0].facets, Ra.mesh.num_facets());
  EXPECT_EQ(Ru.component_solves[0].iterations, static_cast<int>(Ra.mbo.iterations.size()));
  EXPECT_EQ(Ru.component_solves[1].iterations, static_cast<int>(Rb.mbo.iterations.size()));
  EXPECT_EQ(Ru.singularities.size(), Ra.singularities.size() + Rb.singularities.size());
  const auto j = report_2d(Ru, nlohmann::json::object());
  EXPECT_EQ(j["components"], 2);
  ASSERT_EQ(j["component_solves"].size(), 2u);
  EXPECT_EQ(j["component_solves"][1]["facets"], Rb.mesh.num_facets());
  EXPECT_EQ(j["mbo"]["iterations"].get<std::size_t>(),
            std::max(Ra.mbo.iterations.size(), Rb.mbo.iterations.size()));
}

TEST(Components, TwoDisjointDomains3DSolveAsEachAlone) {
  const RawMesh a = plain(test::sheared_box(70, 0.35)), b = plain(test::extruded_rhombus(50, 0.35, 0.6));
  const Vec3 shift(4, 0, 0);
  const RawMesh u = disjoint_union(a, b, shift);
  RawMesh bs = b;
  for (auto& p : bs.points) p += shift;
  FieldOptions3D opt;
  opt.mbo.max_iterations = 60;
  const FieldResult3D Ru = compute_field_3d(build_tet_mesh(u), opt);
  const FieldResult3D Ra = compute_field_3d(build_tet_mesh(a), opt), Rb = compute_field_3d(build_tet_mesh(bs), opt);
  ASSERT_EQ(Ru.mesh.num_facets(), Ra.mesh.num_facets() + Rb.mesh.num_facets());
  ASSERT_EQ(Ru.component_solves.size(), 2u);
  double worst = 0;
  for (int k = 0; k < Ru.mesh.num_facets(); ++k) {
    const bool first = k < Ra.mesh.num_facets();
    const FieldResult3D& R = first ? Ra : Rb;
    const int s = first ? k : k - Ra.mesh.num_facets();
    for (int i = 0; i < 3; ++i) {
      // Directions are sign-free and unordered: the closest of the other frame's three.
      double d = 1e9;
      for (int j = 0; j < 3; ++j)
        d = std::min({d, (Ru.field.dirs[k][i] - R.field.dirs[s][j]).norm(),
                      (Ru.field.dirs[k][i] + R.field.dirs[s][j]).norm()});
      worst = std::max(worst, d);
    }
  }
  EXPECT_LT(worst, 1e-4);
  EXPECT_NEAR(Ru.mbo.final_energy, Ra.mbo.final_energy + Rb.mbo.final_energy,
              1e-6 * (1 + Ru.mbo.final_energy));
  const auto j = report_3d(Ru, nlohmann::json::object());
  EXPECT_EQ(j["components"], 2);
  ASSERT_EQ(j["component_solves"].size(), 2u);
  EXPECT_EQ(j["component_solves"][0]["facets"], Ra.mesh.num_facets());
}
