// The descents of the default optimizer (field/descend.h): the Riemannian L-BFGS and
// the Gauss-Newton (Levenberg-Marquardt) one. The parallel kernel they drive is E_s with
// its gradient (against the energies and finite differences); each lowers E_s at unit
// vectors to a point where the projected gradient meets its test, fixed directions never
// move, frames never become degenerate, the result does not depend on the thread count,
// and both reach the same minimum from the same start (planes, curved surfaces, 3D).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <random>

#include <Eigen/Geometry>

#include "skewframe/core/threads.h"
#include "skewframe/field/descend.h"
#include "skewframe/field/frame_field_3d.h"
#include "skewframe/field/pipeline_2d.h"
#include "skewframe/field/pipeline_3d.h"
#include "support/test_domains.h"
#include "support/surface_meshes.h"
#include "support/tet_domains.h"

using namespace skewframe;

namespace {

struct Case {
  MboProblem P;
  Eigen::VectorXd X;                   // a start off the minimum, unit directions
  std::vector<int> fixed_entries;
  std::shared_ptr<void> keep;          // owns what P's callbacks refer to
};

// A 2D case (planar or a curved surface) from the given start.
Case case_2d(TriMesh2D mesh, InitKind start) {
  FieldOptions2D o;
  o.mbo.max_iterations = 0;
  o.init.kind = start;
  auto R = std::make_shared<FieldResult2D>(compute_field_2d(std::move(mesh), o));
  auto E = std::make_shared<SmoothnessEnergy2D>(facet_pairs_2d(R->mesh, R->topo, o.weights), R->mesh.num_facets(), 1.5, o.fourier);
  Case c;
  c.P.dim = 2;
  for (int t = 0; t < R->mesh.num_facets(); ++t)
    for (int s = 0; s < 2; ++s) {
      if (s >= R->constraints.facets[t].count) c.P.free_slots.push_back(2 * t + s);
      else { c.fixed_entries.push_back(4 * t + 2 * s); c.fixed_entries.push_back(4 * t + 2 * s + 1); }
    }
  c.P.energy = [E](const Eigen::VectorXd& X, Eigen::VectorXd* g) { return E->evaluate(X, g); };
  c.P.model = E->model();
  c.P.degenerate = [](const double* x) {
    return Vec2(x[0], x[1]).normalized().dot(Vec2(x[2], x[3]).normalized()) > std::cos(deg2rad(20.0));
  };
  c.P.repair = [](double* x, int) { x[2] = -x[0]; x[3] = -x[1]; };
  c.X = pack_field_2d(R->initial);
  c.keep = std::make_shared<std::pair<decltype(R), decltype(E)>>(R, E);
  return c;
}

// The 2D plate from a random orthogonal start (far from any minimum).
Case plate_case(double h = 0.4, InitKind start = InitKind::RandomOrthogonal) {
  return case_2d(planar_tri_mesh(test::cad_plate(h)), start);
}

// The cube sphere (a closed surface: every pair transported) from a random start.
Case sphere_case(InitKind start = InitKind::RandomOrthogonal) {
  return case_2d(build_tri_mesh(test::cube_sphere(6)), start);
}

// The 3D twisted bar from a random orthogonal start.
Case bar_case(InitKind start = InitKind::RandomOrthogonal) {
  FieldOptions3D o;
  o.mbo.max_iterations = 0;
  o.continuation = 0;
  o.init.kind = start;
  auto R = std::make_shared<FieldResult3D>(compute_field_3d(build_tet_mesh(test::twisted_bar(0.4)), o));
  auto E = std::make_shared<SmoothnessEnergy3D>(facet_pairs_3d(R->mesh, R->topo, o.weights), R->mesh.num_facets(), 1.0);
  Case c;
  c.P.dim = 3;
  for (int k = 0; k < R->mesh.num_facets(); ++k)
    for (int i = 0; i < 3; ++i) {
      if (i >= R->constraints.facets[k].count) c.P.free_slots.push_back(3 * k + i);
      else for (int d = 0; d < 3; ++d) c.fixed_entries.push_back(9 * k + 3 * i + d);
    }
  c.P.energy = [E](const Eigen::VectorXd& X, Eigen::VectorXd* g) { return E->evaluate(X, g); };
  c.P.model = E->model();
  c.P.degenerate = [](const double* x) {
    return degenerate_frame_3d({Vec3(x[0], x[1], x[2]), Vec3(x[3], x[4], x[5]), Vec3(x[6], x[7], x[8])}, deg2rad(10.0));
  };
  c.X = pack_field_3d(R->initial);
  c.keep = std::make_shared<std::pair<decltype(R), decltype(E)>>(R, E);
  return c;
}

void check_kernel(const Case& c) {
  // The kernel's E_s and gradient are the energy's (free entries; fixed ones zero).
  const int vars = c.P.model.vars;
  GaussNewtonDiffusion k(c.P.model, static_cast<int>(c.X.size() / vars), c.P.dim, c.P.free_slots, {}, 0.0);
  Eigen::VectorXd gk, ge = Eigen::VectorXd::Zero(c.X.size());
  const double Ek = k.smoothness(c.X, &gk);
  const double Ee = c.P.energy(c.X, &ge);
  EXPECT_NEAR(Ek, Ee, 1e-11 * Ee);
  std::vector<char> fixed(c.X.size(), 0);
  for (int e : c.fixed_entries) fixed[e] = 1;
  for (Eigen::Index i = 0; i < c.X.size(); ++i) {
    if (fixed[i]) EXPECT_EQ(gk[i], 0.0);
    else EXPECT_NEAR(gk[i], ge[i], 1e-9 * (1 + std::abs(ge[i])));
  }
  // ... and the energy's gradient is the derivative (central differences, a few entries).
  int checked = 0;
  for (int s : c.P.free_slots) {
    if (++checked > 60) break;
    const int i = c.P.dim * s;
    Eigen::VectorXd a = c.X, b = c.X;
    a[i] += 1e-6;
    b[i] -= 1e-6;
    const double fd = (k.smoothness(a, nullptr) - k.smoothness(b, nullptr)) / 2e-6;
    EXPECT_NEAR(gk[i], fd, 1e-5 * (1 + std::abs(fd)));
  }
}

DescendOptions with_method(DescendMethod m) {
  DescendOptions o;
  o.method = m;
  return o;
}

DescendResult check_descent(const Case& c, DescendMethod method, bool far_start = true) {
  const DescendOptions o = with_method(method);
  const DescendResult D = descend(c.X, c.P, o, 0.0);
  if (far_start) EXPECT_LT(D.final_energy, 0.8 * D.initial_energy);
  EXPECT_EQ(D.stop_reason, "converged");
  EXPECT_LE(D.gradient_norm, o.gradient_tolerance * D.initial_gradient_norm);  // Newton: tighter still
  // Energies recorded per iteration never rise (Armijo line search), the last is the result.
  EXPECT_EQ(static_cast<int>(D.energies.size()), D.iterations);
  if (D.energies.empty()) return D;
  double prev = D.initial_energy;
  for (double e : D.energies) {
    EXPECT_LE(e, prev);
    prev = e;
  }
  EXPECT_DOUBLE_EQ(D.energies.back(), D.final_energy);
  EXPECT_NEAR(c.P.energy(D.X, nullptr), D.final_energy, 1e-9 * D.final_energy);
  // Fixed entries untouched; free directions unit; no degenerate frame.
  for (int e : c.fixed_entries) EXPECT_EQ(D.X[e], c.X[e]);
  for (int s : c.P.free_slots) EXPECT_NEAR(D.X.segment(c.P.dim * s, c.P.dim).norm(), 1.0, 1e-12);
  const int fv = c.P.dim * c.P.dim;
  for (Eigen::Index t = 0; t < D.X.size() / fv; ++t) EXPECT_FALSE(c.P.degenerate(D.X.data() + t * fv)) << "facet " << t;
  // The reported gradient norm is the projected gradient at the result (no facet held).
  if (D.held_facets == 0) EXPECT_NEAR(projected_gradient_norm(D.X, c.P), D.gradient_norm, 1e-9 * (1 + D.gradient_norm));
  return D;
}

// c started from X with every free direction turned by up to 0.05 rad about its first
// tangent direction (a fixed pseudo-random sequence from `seed`).
Case turned_start(const Case& c, const Eigen::VectorXd& X, std::uint32_t seed) {
  Case near = c;
  near.X = X;
  std::uint32_t state = seed;
  for (int s : c.P.free_slots) {
    state = state * 1664525u + 1013904223u;
    const double t = 0.05 * (static_cast<double>(state) / 4294967296.0 * 2 - 1);
    auto x = near.X.segment(c.P.dim * s, c.P.dim);
    if (c.P.dim == 2) {
      const Eigen::Vector2d v = x;
      x << std::cos(t) * v[0] - std::sin(t) * v[1], std::sin(t) * v[0] + std::cos(t) * v[1];
    } else {
      const Eigen::Vector3d v = x, axis = v.unitOrthogonal();
      x = std::cos(t) * v + std::sin(t) * axis.cross(v);
    }
  }
  return near;
}

// Each descent reaches a stationary point from a random start (not the same one: the
// energy is not convex, and the test |g| <= 1e-4 |g_0| is loose after a random start's
// large g_0). From near the minimum the Gauss-Newton descent finds from a smooth start
// (every free direction turned by up to 0.05 rad), both come back to it, within what
// their common stop test leaves (E within ~1e-6 of its limit).
void check_same_minimum(const Case& random_start, const Case& c) {
  for (DescendMethod m : {DescendMethod::Lbfgs, DescendMethod::GaussNewton}) {
    const DescendResult r = check_descent(random_start, m);
    EXPECT_EQ(r.factorizations > 0, m == DescendMethod::GaussNewton) << descent_name(m);
  }
  const DescendResult a = check_descent(c, DescendMethod::GaussNewton, false);
  const Case near = turned_start(c, a.X, 12345);
  for (DescendMethod m : {DescendMethod::Lbfgs, DescendMethod::GaussNewton}) {
    const DescendResult r = check_descent(near, m, false);
    EXPECT_NEAR(r.final_energy, a.final_energy, 1e-5 * a.final_energy) << descent_name(m);
  }
}

}  // namespace

TEST(Descend, KernelIsTheSmoothnessEnergyAndItsGradient2D) { check_kernel(plate_case()); }
TEST(Descend, KernelIsTheSmoothnessEnergyAndItsGradient3D) { check_kernel(bar_case()); }
TEST(Descend, ReachesAStationaryPointWithValidFrames2D) {
  check_same_minimum(plate_case(), plate_case(0.4, InitKind::PolyVector));
}
TEST(Descend, ReachesAStationaryPointWithValidFramesOnACurvedSurface) {
  check_same_minimum(sphere_case(), sphere_case(InitKind::Smooth));
}
TEST(Descend, ReachesAStationaryPointWithValidFrames3D) {
  check_same_minimum(bar_case(), bar_case(InitKind::Smooth));
}

TEST(Descend, RepairsDegenerateFramesItStartsFrom) {
  // A start whose free frames are all collapsed (vb = ub): repaired, then kept valid.
  Case c = plate_case();
  for (int t = 0; t < static_cast<int>(c.X.size() / 4); ++t) {
    if (std::find(c.P.free_slots.begin(), c.P.free_slots.end(), 2 * t + 1) == c.P.free_slots.end()) continue;
    c.X.segment<2>(4 * t + 2) = c.X.segment<2>(4 * t);
  }
  for (DescendMethod m : {DescendMethod::Lbfgs, DescendMethod::GaussNewton}) {
    const DescendResult D = descend(c.X, c.P, with_method(m), 0.0);
    EXPECT_GT(D.repaired_facets, 0);
    for (Eigen::Index t = 0; t < D.X.size() / 4; ++t) EXPECT_FALSE(c.P.degenerate(D.X.data() + 4 * t)) << "facet " << t;
  }
}

TEST(Descend, ResultDoesNotDependOnTheThreadCount) {
  const Case c = plate_case(0.16, InitKind::Smooth);  // large enough for the parallel sums
  for (DescendMethod m : {DescendMethod::Lbfgs, DescendMethod::GaussNewton}) {
    DescendResult a, b;
    {
      const ScopedThreads one(1);
      a = descend(c.X, c.P, with_method(m), 0.0);
    }
    {
      const ScopedThreads two(2);
      b = descend(c.X, c.P, with_method(m), 0.0);
    }
    EXPECT_EQ(a.iterations, b.iterations) << descent_name(m);
    EXPECT_EQ(a.final_energy, b.final_energy) << descent_name(m);
    EXPECT_TRUE(a.X == b.X) << descent_name(m);
  }
}

namespace {

// From near a minimum (the Gauss-Newton result turned by up to 0.05 rad per direction),
// the Newton steps (DescendOptions::exact_hessian: the Gauss-Newton matrix plus the
// residuals' second-order term) reach |g| <= 1e-9 |g_0| and the gradient norm falls
// superlinearly at the end (the last ratio under 1e-2); Gauss-Newton alone converges
// only linearly at these non-zero residual minima, so under the same test it needs
// more iterations. A wrong second-order term (sign, transport, a missing curvature
// term) leaves the ratio near a constant.
void check_newton_converges_quadratically(const Case& c) {
  DescendOptions o = with_method(DescendMethod::GaussNewton);
  const DescendResult a = descend(c.X, c.P, o, 0.0);
  const Case near = turned_start(c, a.X, 777);
  o.gradient_tolerance = o.newton_gradient_tolerance = 1e-9;
  o.energy_tolerance = 0;  // no "stalled" stop: only the gradient test ends the descent
  o.max_iterations = 200;
  const DescendResult newton = descend(near.X, near.P, o, 0.0);
  ASSERT_EQ(newton.stop_reason, "converged");
  ASSERT_GE(newton.gradient_norms.size(), 2u);
  const auto& gn = newton.gradient_norms;
  EXPECT_LT(gn.back() / gn[gn.size() - 2], 1e-2);
  EXPECT_LE(newton.iterations, 30);
  o.exact_hessian = false;
  const DescendResult gauss = descend(near.X, near.P, o, 0.0);
  EXPECT_GT(gauss.iterations, newton.iterations);
  if (gauss.stop_reason == "converged") EXPECT_NEAR(gauss.final_energy, newton.final_energy, 1e-8 * newton.final_energy);
}

}  // namespace

TEST(Descend, NewtonStepsConvergeQuadratically2D) { check_newton_converges_quadratically(plate_case(0.4, InitKind::PolyVector)); }
TEST(Descend, NewtonStepsConvergeQuadraticallyOnACurvedSurface) { check_newton_converges_quadratically(sphere_case(InitKind::Smooth)); }
TEST(Descend, NewtonStepsConvergeQuadratically3D) { check_newton_converges_quadratically(bar_case(InitKind::Smooth)); }

namespace {

// The L-BFGS's preconditioner (a facet-graph Laplacian over the slots) couples each slot
// to the slot of the neighbour holding the same direction, with the sign that agrees
// (descend.cpp, match_slots). A frame's slots carry no order and 3D directions no sign,
// so relabelling them (per facet, a permutation of the free slots and, in 3D, a sign
// flip of each free direction) describes the same field: the descent must take the same
// steps. With the slots coupled by label instead, both cases here end elsewhere after
// the relabelling (2D: 178 against 565 iterations, E 548.47 against 561.31).
void check_labelling_does_not_matter(const Case& c) {
  Case relabelled = c;
  const int dim = c.P.dim, slots = c.P.model.vars / dim;
  std::vector<std::vector<int>> free_of(c.X.size() / c.P.model.vars);
  for (int s : c.P.free_slots) free_of[s / slots].push_back(s);
  std::uint32_t state = 2024;
  auto next = [&] { return state = state * 1664525u + 1013904223u; };
  int permuted = 0;
  for (const auto& f : free_of) {
    std::vector<Eigen::VectorXd> dirs;
    for (int s : f) dirs.push_back(c.X.segment(dim * s, dim));
    for (std::size_t k = dirs.size(); k > 1; --k) std::swap(dirs[k - 1], dirs[next() % k]);  // Fisher-Yates
    for (std::size_t k = 0; k < f.size(); ++k) {
      if (dim == 3 && (next() >> 16) % 2) dirs[k] = -dirs[k];
      permuted += !dirs[k].isApprox(c.X.segment(dim * f[k], dim));
      relabelled.X.segment(dim * f[k], dim) = dirs[k];
    }
  }
  ASSERT_GT(permuted, static_cast<int>(c.P.free_slots.size()) / 3) << "the relabelling changes too little to test";
  ASSERT_NEAR(c.P.energy(relabelled.X, nullptr), c.P.energy(c.X, nullptr), 1e-9 * c.P.energy(c.X, nullptr));
  const DescendOptions o = with_method(DescendMethod::Lbfgs);
  const DescendResult a = descend(c.X, c.P, o, 0.0), b = descend(relabelled.X, relabelled.P, o, 0.0);
  EXPECT_EQ(a.stop_reason, "converged");
  EXPECT_EQ(b.stop_reason, "converged");
  EXPECT_NEAR(b.iterations, a.iterations, 2);  // the same steps, up to round-off in the line search
  EXPECT_NEAR(b.final_energy, a.final_energy, 1e-7 * a.final_energy);
}

}  // namespace

TEST(Descend, LbfgsDoesNotDependOnHowTheSlotsAreLabelled2D) { check_labelling_does_not_matter(plate_case(0.3, InitKind::PolyVector)); }
TEST(Descend, LbfgsDoesNotDependOnHowTheSlotsAreLabelled3D) { check_labelling_does_not_matter(bar_case(InitKind::Smooth)); }
TEST(Descend, LbfgsDoesNotDependOnHowTheSlotsAreLabelledOnACurvedSurface) { check_labelling_does_not_matter(sphere_case(InitKind::PolyVector)); }

// MboProblem::factor_order only renumbers the Gauss-Newton descent's unknowns for the
// factorization: from near a minimum (the descent's result turned by up to 0.05 rad),
// the facets reversed or shuffled reach the same minimum as facet order, to the
// tolerance of its stop test.
TEST(Descend, GaussNewtonDoesNotDependOnTheFactorOrder) {
  const Case c = plate_case(0.3, InitKind::PolyVector);
  const DescendOptions o = with_method(DescendMethod::GaussNewton);
  const DescendResult a = descend(c.X, c.P, o, 0.0);
  const Case near = turned_start(c, a.X, 31);
  const DescendResult ref = descend(near.X, near.P, o, 0.0);
  ASSERT_EQ(ref.stop_reason, "converged");
  const int nf = static_cast<int>(near.X.size() / 4);
  std::vector<int> reversed(nf), shuffled(nf);
  for (int t = 0; t < nf; ++t) reversed[t] = nf - 1 - t;
  std::iota(shuffled.begin(), shuffled.end(), 0);
  std::mt19937 rng(5);
  std::shuffle(shuffled.begin(), shuffled.end(), rng);
  for (const auto& order : {reversed, shuffled}) {
    MboProblem P = near.P;
    P.factor_order = order;
    const DescendResult r = descend(near.X, P, o, 0.0);
    EXPECT_EQ(r.stop_reason, "converged");
    EXPECT_NEAR(r.final_energy, ref.final_energy, 1e-9 * ref.final_energy);
    EXPECT_LT((r.X - ref.X).lpNorm<Eigen::Infinity>(), 1e-4);
  }
}
