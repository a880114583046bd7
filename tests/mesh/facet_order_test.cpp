// The breadth-first facet order of mesh/facet_order.h, and the 2D pipeline's hand-back of
// its per-facet results in the input's order.
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>

#include "skewframe/field/pipeline_2d.h"
#include "skewframe/field/pipeline_3d.h"
#include "skewframe/mesh/facet_order.h"
#include "skewframe/mesh/tri_topology.h"
#include "support/test_domains.h"
#include "support/tet_domains.h"

namespace skewframe {
namespace {

// A random permutation of 0 .. n-1.
std::vector<int> shuffled_ids(std::size_t n, unsigned seed) {
  std::vector<int> perm(n);
  std::iota(perm.begin(), perm.end(), 0);
  std::mt19937 rng(seed);
  std::shuffle(perm.begin(), perm.end(), rng);
  return perm;
}

std::vector<std::pair<int, int>> adjacent_facets(const TriMesh2D& mesh) {
  const TriTopology topo = build_tri_topology(mesh);
  std::vector<std::pair<int, int>> out;
  for (int e : topo.pairs) out.emplace_back(topo.edge_tris[e][0], topo.edge_tris[e][1]);
  return out;
}

TEST(FacetOrder, BreadthFirstIsAPermutationThatGrowsEachComponentFromItsLowestFacet) {
  // Two components (0-1-2 and 3-4) and an isolated facet 5.
  const std::vector<std::pair<int, int>> pairs = {{2, 1}, {0, 2}, {4, 3}};
  const std::vector<int> order = breadth_first_order(6, pairs);
  EXPECT_EQ(order, (std::vector<int>{0, 2, 1, 3, 4, 5}));
}

TEST(FacetOrder, EveryFacetButAComponentsFirstFollowsANeighbour) {
  const TriMesh2D mesh = planar_tri_mesh(test::cad_plate(0.2));
  const auto pairs = adjacent_facets(mesh);
  const int nf = mesh.num_facets();
  const std::vector<int> order = breadth_first_order(nf, pairs);
  std::vector<int> sorted = order;
  std::sort(sorted.begin(), sorted.end());
  std::vector<int> ids(nf);
  std::iota(ids.begin(), ids.end(), 0);
  ASSERT_EQ(sorted, ids);
  std::vector<int> rank(nf);
  for (int k = 0; k < nf; ++k) rank[order[k]] = k;
  // Breadth first: each facet's rank exceeds that of its earliest neighbour, which the
  // search expanded to reach it; only the root (facet 0, one component) has none before.
  std::vector<int> earliest(nf, nf);
  for (const auto& [i, j] : pairs) {
    earliest[i] = std::min(earliest[i], rank[j]);
    earliest[j] = std::min(earliest[j], rank[i]);
  }
  EXPECT_EQ(order[0], 0);
  for (int t = 0; t < nf; ++t)
    if (t != 0) EXPECT_LT(earliest[t], rank[t]) << t;
  // gather and scatter are inverse.
  std::vector<int> values(nf);
  std::iota(values.begin(), values.end(), 100);
  EXPECT_EQ(scatter(gather(values, order), order), values);
  EXPECT_EQ(gather(values, order)[3], 100 + order[3]);
}

TEST(FacetOrder, ThePipelineReturnsEveryPerFacetResultInTheInputsOrder) {
  // The plate's triangles shuffled: the same domain. Boundary facets hold their own edge
  // exactly (max_residual 0, measured against the input's constraints), the field has
  // the reported energy over the input's pairs, and each facet's energy density is its
  // share of those pairs.
  RawMesh raw = test::cad_plate(0.25);
  const std::vector<int> perm = shuffled_ids(raw.triangles.size(), 7);
  raw.triangles = gather(raw.triangles, perm);
  if (!raw.triangle_tags.empty()) raw.triangle_tags = gather(raw.triangle_tags, perm);
  const FieldResult2D R = compute_field_2d(planar_tri_mesh(raw), FieldOptions2D{});
  EXPECT_EQ(R.stats.max_residual, 0.0);
  for (int t = 0; t < R.mesh.num_facets(); ++t) {
    const auto& c = R.constraints.facets[t];
    if (c.count == 0) continue;
    const Vec2 d = double_angle(c.dir[0]);
    EXPECT_TRUE((R.field.ub[t] - d).norm() < 1e-12 || (R.field.vb[t] - d).norm() < 1e-12) << t;
  }
  const auto pairs = facet_pairs_2d(R.mesh, R.topo, PairWeighting::Uniform);
  const SmoothnessEnergy2D energy(pairs, R.mesh.num_facets(), FieldOptions2D{}.lambda, FieldOptions2D{}.fourier);
  const double E = energy.evaluate(pack_field_2d(R.field), nullptr);
  EXPECT_NEAR(E, R.mbo.final_energy, 1e-9 * E);
  const std::vector<double> density = energy.facet_density(pack_field_2d(R.field));
  ASSERT_EQ(R.energy_density.size(), density.size());
  for (std::size_t t = 0; t < density.size(); ++t) EXPECT_NEAR(R.energy_density[t], density[t], 1e-9 * E) << t;
}

TEST(FacetOrder, The3DPipelineReturnsEveryPerTetResultInTheInputsOrder) {
  // A twisted bar's tets shuffled: every boundary face's normal held, the reported
  // energy and each tet's energy density over the input's own pairs.
  RawMesh raw = test::twisted_bar(0.35);
  raw.tets = gather(raw.tets, shuffled_ids(raw.tets.size(), 3));
  const FieldResult3D R = compute_field_3d(build_tet_mesh(raw), FieldOptions3D{});
  EXPECT_LT(R.stats.max_residual, 1e-12);
  for (int k = 0; k < R.mesh.num_facets(); ++k) {
    const auto& c = R.constraints.facets[k];
    for (int i = 0; i < c.count; ++i) {
      double best = 0;
      for (const Vec3& d : R.field.dirs[k]) best = std::max(best, std::abs(d.dot(c.dir[i].normalized())));
      EXPECT_NEAR(best, 1.0, 1e-12) << k;
    }
  }
  const auto pairs = facet_pairs_3d(R.mesh, R.topo, PairWeighting::Uniform);
  const SmoothnessEnergy3D energy(pairs, R.mesh.num_facets(), FieldOptions3D{}.lambda);
  const Eigen::VectorXd X = pack_field_3d(R.field);
  const double E = energy.evaluate(X, nullptr);
  EXPECT_NEAR(E, R.mbo.final_energy, 1e-9 * E);
  const std::vector<double> density = energy.facet_density(X);
  ASSERT_EQ(R.energy_density.size(), density.size());
  for (std::size_t k = 0; k < density.size(); ++k) EXPECT_NEAR(R.energy_density[k], density[k], 1e-9 * E) << k;
}

}  // namespace
}  // namespace skewframe
