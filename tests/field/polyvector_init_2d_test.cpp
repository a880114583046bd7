// The PolyVector start of 2D fields (MATH.md sec. 8, first bullet): the constant skewed
// field of parallelograms found by one solve, exact fixed directions, the cross-field
// fallback where roots degenerate, pinned free components, and invariance under
// rotation and scaling.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <complex>

#include "skewframe/core/errors.h"
#include "skewframe/field/init_2d.h"
#include "skewframe/field/init_3d.h"
#include "skewframe/field/polyvector_init_2d.h"
#include "support/test_domains.h"

using namespace skewframe;

namespace {

struct Problem {
  TriMesh2D mesh;
  TriTopology topo;
  Constraints2D constraints;
  std::vector<FacetPair> pairs;
  int nf() const { return mesh.num_facets(); }
};

Problem problem(const RawMesh& raw, const ConstraintOptions2D& copt = {}) {
  Problem P;
  P.mesh = planar_tri_mesh(raw);
  P.topo = build_tri_topology(P.mesh);
  P.constraints = boundary_constraints_2d(P.mesh, P.topo, copt);
  P.pairs = facet_pairs_2d(P.mesh, P.topo, PairWeighting::Uniform);
  return P;
}

double energy(const Problem& P, const FrameField2D& F) {
  return SmoothnessEnergy2D(P.pairs, P.nf(), 1.5, FourierOptions{}).evaluate(pack_field_2d(F), nullptr);
}

FrameField2D cross_start(const Problem& P) {
  return init_field_2d(P.nf(), P.pairs, P.constraints, {InitKind::Smooth, 1});
}

PolyVectorStart2D pv_start(const Problem& P) { return polyvector_start_2d(P.nf(), P.pairs, P.constraints); }

RawMesh rotated(RawMesh m, double angle) {
  const Eigen::Matrix3d R = Eigen::AngleAxisd(angle, Vec3::UnitZ()).toRotationMatrix();
  for (auto& p : m.points) p = R * p;
  return m;
}

RawMesh scaled(RawMesh m, double s) {
  for (auto& p : m.points) p *= s;
  return m;
}

// The rhombus of test::parallelogram (sides along (1, 0) and (cos a, sin a)) stretched
// by `factor` along its first side: a parallelogram with the same angle and sides
// factor and 1 (the mesh's triangles are stretched with it).
RawMesh stretched(RawMesh m, double angle_deg, double factor) {
  const double c = std::cos(deg2rad(angle_deg)), s = std::sin(deg2rad(angle_deg));
  for (auto& p : m.points) {
    const double beta = p.y() / s, alpha = p.x() - beta * c;  // p = alpha (1,0) + beta (c,s)
    p = Vec3(factor * alpha + beta * c, beta * s, p.z());
  }
  return m;
}

std::complex<double> cx(const Vec2& v) { return {v.x(), v.y()}; }

// Distance between two frames as unordered pairs of double-angle vectors, the second
// rotated in the plane by `angle` (double angles turn by 2 angle).
double frame_distance(const Vec2& ua, const Vec2& va, const Vec2& ub, const Vec2& vb, double angle = 0) {
  const std::complex<double> r = std::polar(1.0, 2 * angle);
  const auto a = cx(ua), b = cx(va), c = r * cx(ub), d = r * cx(vb);
  return std::min(std::abs(a - c) + std::abs(b - d), std::abs(a - d) + std::abs(b - c));
}

}  // namespace

TEST(PolyVectorStart2D, ParallelogramsStartAtTheirConstantSkewedField) {
  // Every parallelogram's constant frame along its two sides meets all the conditions at
  // zero smoothness cost: the solve returns it, at any mesh size and in any position.
  struct Case {
    double angle;
    std::vector<double> h;
  };
  const std::vector<Case> cases = {{15, {0.04, 0.02, 0.01}},
                                   {30, {0.05, 0.025, 0.0125}},
                                   {45, {0.06, 0.03, 0.015}},
                                   {60, {0.06, 0.03, 0.015}}};
  const double rotation = deg2rad(17.0);
  for (const auto& cs : cases) {
    const double expected = deg2rad(std::min(cs.angle, 180 - cs.angle));
    for (double h : cs.h) {
      const RawMesh rh = test::rhombus(cs.angle, h);
      for (const bool stretch : {false, true}) {
        const std::string what = std::string(stretch ? "2:1 parallelogram " : "rhombus ") +
                                 std::to_string(cs.angle) + " deg, h = " + std::to_string(h);
        const Problem P = problem(rotated(stretch ? stretched(rh, cs.angle, 2.0) : rh, rotation));
        EXPECT_GE(P.nf(), 300) << what;
        EXPECT_LE(P.nf(), 10000) << what;
        // The obtuse corners of the 15 deg shape turn by 15 deg, below the default feature
        // angle: not sharp corners, their triangles hold one side's direction each.
        EXPECT_EQ(P.constraints.corner_vertices.size(), cs.angle < 30 ? 2u : 4u) << what;
        const auto S = pv_start(P);
        EXPECT_EQ(S.fallback_facets, 0) << what;
        const double e_cross = energy(P, cross_start(P)), e_pv = energy(P, S.field);
        EXPECT_GT(e_cross, 1.0) << what;
        EXPECT_LT(e_pv, 1e-8 * e_cross) << what;
        double worst = 0;
        for (int t = 0; t < P.nf(); ++t) {
          worst = std::max(worst, std::abs(frame_acute_angle(S.field.ub[t], S.field.vb[t]) - expected));
        }
        EXPECT_LT(worst, 1e-6) << what;
      }
    }
  }
}

TEST(PolyVectorStart2D, FixedDirectionsAreHeldExactly) {
  for (const RawMesh& raw : {test::cad_plate(0.3), test::disk(1.0, 0.1)}) {
    const Problem P = problem(raw);
    const auto S = pv_start(P);
    int checked = 0;
    for (int t = 0; t < P.nf(); ++t) {
      const auto& c = P.constraints.facets[t];
      if (c.count == 0) continue;
      EXPECT_LT((S.field.ub[t] - double_angle(c.dir[0])).norm(), 1e-12) << raw.source << " facet " << t;
      if (c.count == 2) EXPECT_LT((S.field.vb[t] - double_angle(c.dir[1])).norm(), 1e-12) << raw.source << " facet " << t;
      ++checked;
    }
    EXPECT_EQ(checked, P.constraints.constrained_facets());
    EXPECT_GT(checked, 0);
  }
}

TEST(PolyVectorStart2D, NoDegenerateFrameAndFallbackFacetsHoldTheCrossField) {
  // Fallback facets take the cross start's frame; all others keep their (skewed) roots,
  // none of them degenerate.
  for (const RawMesh& raw : {test::cad_plate(0.3), test::cad_plate(0.15), test::disk(1.0, 0.1),
                             test::disk(1.0, 0.04), test::equilateral_triangle(0.05)}) {
    const Problem P = problem(raw);
    const auto S = pv_start(P);
    const FrameField2D cross = cross_start(P);
    int as_cross = 0;
    double min_angle = 90;
    for (int t = 0; t < P.nf(); ++t) {
      ASSERT_TRUE(S.field.ub[t].allFinite() && S.field.vb[t].allFinite()) << raw.source << " facet " << t;
      EXPECT_NEAR(S.field.ub[t].norm(), 1.0, 1e-12);
      EXPECT_NEAR(S.field.vb[t].norm(), 1.0, 1e-12);
      const double angle = rad2deg(frame_acute_angle(S.field.ub[t], S.field.vb[t]));
      min_angle = std::min(min_angle, angle);
      EXPECT_GE(angle, 10.0) << raw.source << " facet " << t;
      if (P.constraints.facets[t].count < 2 && S.field.ub[t] == cross.ub[t] && S.field.vb[t] == cross.vb[t]) ++as_cross;
    }
    // The facets equal to the cross start (fully constrained ones aside) are the fallbacks.
    EXPECT_EQ(as_cross, S.fallback_facets) << raw.source;
    EXPECT_LT(S.fallback_facets, P.nf() / 100 + 2) << raw.source;
    EXPECT_LT(min_angle, 80.0) << raw.source;  // the start is skewed, not a cross field
  }
}

TEST(PolyVectorStart2D, RotatingTheDomainRotatesTheField) {
  for (const RawMesh& raw : {test::cad_plate(0.3), test::disk(1.0, 0.08), test::rhombus(30, 0.05)}) {
    const Problem P = problem(raw);
    const auto ref = pv_start(P);
    const double e_ref = energy(P, ref.field);
    for (double angle : {0.65, -2.1, kPi / 2}) {
      const Problem Q = problem(rotated(raw, angle));
      ASSERT_EQ(Q.nf(), P.nf());
      const auto S = pv_start(Q);
      EXPECT_EQ(S.fallback_facets, ref.fallback_facets);
      EXPECT_NEAR(energy(Q, S.field), e_ref, 1e-9 * std::max(e_ref, 1e-3)) << raw.source << " angle " << angle;
      double worst = 0;
      for (int t = 0; t < P.nf(); ++t) {
        worst = std::max(worst, frame_distance(S.field.ub[t], S.field.vb[t], ref.field.ub[t], ref.field.vb[t], angle));
      }
      EXPECT_LT(worst, 1e-9) << raw.source << " angle " << angle;
    }
  }
}

TEST(PolyVectorStart2D, ScalingTheDomainKeepsTheField) {
  for (const RawMesh& raw : {test::cad_plate(0.3), test::disk(1.0, 0.08)}) {
    const Problem P = problem(raw);
    const auto ref = pv_start(P);
    const double e_ref = energy(P, ref.field);
    for (double s : {1e-3, 1e3}) {
      const Problem Q = problem(scaled(raw, s));
      ASSERT_EQ(Q.nf(), P.nf());
      const auto S = pv_start(Q);
      EXPECT_EQ(S.fallback_facets, ref.fallback_facets);
      EXPECT_NEAR(energy(Q, S.field), e_ref, 1e-9 * e_ref) << raw.source << " scale " << s;
      double worst = 0;
      for (int t = 0; t < P.nf(); ++t) {
        worst = std::max(worst, frame_distance(S.field.ub[t], S.field.vb[t], ref.field.ub[t], ref.field.vb[t]));
      }
      EXPECT_LT(worst, 1e-9) << raw.source << " scale " << s;
    }
  }
}

TEST(PolyVectorStart2D, InitFieldDispatchesToThePolyVectorStart) {
  const Problem P = problem(test::cad_plate(0.4));
  const auto S = pv_start(P);
  const FrameField2D F = init_field_2d(P.nf(), P.pairs, P.constraints, {InitKind::PolyVector, 1});
  EXPECT_EQ(F.ub, S.field.ub);
  EXPECT_EQ(F.vb, S.field.vb);
}

TEST(PolyVectorStart2D, ComponentsWithoutAConstraintAreCrossesAtTheXAxis) {
  // No constraint at all: every shift of a constant (s1, s2) is free; the pin makes the
  // solution the constant cross {0, 90 deg}.
  const Problem P = problem(test::disk(1.0, 0.2));
  Constraints2D none;
  none.facets.resize(P.nf());
  const auto S = polyvector_start_2d(P.nf(), P.pairs, none);
  EXPECT_EQ(S.fallback_facets, 0);
  for (int t = 0; t < P.nf(); ++t) EXPECT_LT(frame_distance(S.field.ub[t], S.field.vb[t], Vec2(1, 0), Vec2(-1, 0)), 1e-12);
}

TEST(PolyVectorStart2D, ComponentsWithOneFixedLineAreCrossesAroundIt) {
  // Every fixed direction the same line: s2 = s1 t - t^2 everywhere leaves a shift free;
  // the pin picks the cross containing t.
  const Problem P = problem(test::disk(1.0, 0.2));
  Constraints2D one;
  one.facets.resize(P.nf());
  const Vec2 d(std::cos(0.3), std::sin(0.3));
  for (int t = 0; t < P.nf(); t += 7) one.facets[t] = {1, {d, Vec2::Zero()}, ConstraintSource::User};
  const auto S = polyvector_start_2d(P.nf(), P.pairs, one);
  EXPECT_EQ(S.fallback_facets, 0);
  const Vec2 e(-d.y(), d.x());
  for (int t = 0; t < P.nf(); ++t) {
    EXPECT_LT(frame_distance(S.field.ub[t], S.field.vb[t], double_angle(d), double_angle(e)), 1e-9) << t;
  }
}

TEST(PolyVectorStart2D, SeveralComponentsEachGetTheirConstantField) {
  // A square beside a 60 deg rhombus: crosses in one, 60 deg frames in the other.
  RawMesh a = test::unit_square(0.1);
  const RawMesh b = test::rhombus(60, 0.1);
  const int offset = static_cast<int>(a.points.size());
  const int square_facets = static_cast<int>(a.triangles.size());
  for (Vec3 p : b.points) a.points.push_back(p + Vec3(3, 0, 0));
  for (auto f : b.triangles) a.triangles.push_back({f[0] + offset, f[1] + offset, f[2] + offset});
  for (int v : b.corners) a.corners.push_back(v + offset);
  const Problem P = problem(a);
  EXPECT_EQ(P.topo.num_components, 2);
  const auto S = pv_start(P);
  EXPECT_EQ(S.fallback_facets, 0);
  EXPECT_LT(energy(P, S.field), 1e-20 + 1e-8 * energy(P, cross_start(P)));
  for (int t = 0; t < P.nf(); ++t) {
    EXPECT_NEAR(rad2deg(frame_acute_angle(S.field.ub[t], S.field.vb[t])), t < square_facets ? 90.0 : 60.0, 1e-6);
  }
}

TEST(PolyVectorStart2D, AnEmptyTetMeshGivesAnEmptyStart) {
  // init_field_3d with InitKind::PolyVector is the 3D start (polyvector_init_3d_test).
  EXPECT_EQ(init_field_3d(TetMesh{}, TetTopology{}, {}, Constraints3D{}, {InitKind::PolyVector, 1}).size(), 0);
}
