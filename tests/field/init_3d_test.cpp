// Initial 3D fields: the smooth octahedral start of Ray, Sokolov and Levy 2016 (band-4
// vectors, boundary family q = D(R_n)(h0 + c h4 + s h_-4), projection onto the nearest
// rotated reference frame) and the random starts of Desobry et al. Fig. 13; exact fixed
// directions (MATH.md secs. 4, 5).
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <random>
#include <unsupported/Eigen/MatrixFunctions>

#include "skewframe/field/constraints_3d.h"
#include "skewframe/field/init_3d.h"
#include "skewframe/io/read_mesh.h"
#include "skewframe/mesh/tet_mesh.h"
#include "skewframe/mesh/tet_topology.h"
#include "skewframe/representation/sh_3d.h"

using namespace skewframe;
using Mat3 = Eigen::Matrix3d;

namespace {

Mat3 random_rotation(std::mt19937_64& rng) {
  std::normal_distribution<double> g;
  Eigen::Vector4d a;
  for (int i = 0; i < 4; ++i) a[i] = g(rng);
  return Eigen::Quaterniond(a[0], a[1], a[2], a[3]).normalized().toRotationMatrix();
}

Vec3 random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> g;
  Vec3 v;
  for (int i = 0; i < 3; ++i) v[i] = g(rng);
  return v.normalized();
}

// Acute angle (deg) between two lines, accurate near 0 (unlike acos).
double line_gap_deg(const Vec3& a, const Vec3& b) {
  return rad2deg(std::atan2(a.cross(b).norm(), std::abs(a.dot(b))));
}

// Largest angle (deg) between a line of `lines` and the nearest direction of the frame.
double frame_gap_deg(const std::array<Vec3, 3>& frame, const std::array<Vec3, 3>& lines) {
  double worst = 0;
  for (const Vec3& l : lines) {
    double best = 90;
    for (const Vec3& d : frame) best = std::min(best, line_gap_deg(d, l));
    worst = std::max(worst, best);
  }
  return worst;
}

std::array<Vec3, 3> columns(const Mat3& Q) { return {Vec3(Q.col(0)), Vec3(Q.col(1)), Vec3(Q.col(2))}; }

// Both ways, so that three distinct lines must match three distinct lines.
double frames_gap_deg(const std::array<Vec3, 3>& a, const std::array<Vec3, 3>& b) {
  return std::max(frame_gap_deg(a, b), frame_gap_deg(b, a));
}

double axis_gap_deg(const Mat3& Q, const Vec3& n) {
  double best = 90;
  for (int k = 0; k < 3; ++k) best = std::min(best, line_gap_deg(Q.col(k), n));
  return best;
}

double orthonormality_error(const std::array<Vec3, 3>& f) {
  Mat3 M;
  for (int k = 0; k < 3; ++k) M.col(k) = f[k];
  return (M.transpose() * M - Mat3::Identity()).cwiseAbs().maxCoeff();
}

struct Domain {
  TetMesh mesh;
  TetTopology topo;
  Constraints3D constraints;
  std::vector<TetPair> pairs;
};

Domain make_domain(const RawMesh& raw) {
  Domain d;
  d.mesh = build_tet_mesh(raw);
  d.topo = build_tet_topology(d.mesh);
  d.constraints = boundary_constraints_3d(d.mesh, d.topo, {});
  d.pairs = facet_pairs_3d(d.mesh, d.topo, PairWeighting::Uniform);
  return d;
}

RawMesh box_mesh(double h) {
  return mesh_geo_source("SetFactory(\"OpenCASCADE\");\nBox(1) = {0, 0, 0, 1, 1, 1};\n",
                         ReadOptions{h, 3}, "box");
}

RawMesh ball_mesh(double h) {
  return mesh_geo_source("SetFactory(\"OpenCASCADE\");\nSphere(1) = {0, 0, 0, 1};\n",
                         ReadOptions{h, 3}, "ball");
}

// Shared coarse meshes (meshing is the slow part).
const RawMesh& box_raw() {
  static const RawMesh m = box_mesh(0.2);
  return m;
}

}  // namespace

TEST(Init3D, GeneratorsExponentiateToBand4Rotations) {
  const auto& L = band4_generators();
  for (int k = 0; k < 3; ++k) {
    EXPECT_LT((L[k] + L[k].transpose()).norm(), 1e-12);
    for (double th : {0.3, 1.1, -2.5}) {
      const Mat3 R = Eigen::AngleAxisd(th, Vec3::Unit(k)).toRotationMatrix();
      const Mat9 expL = (th * L[k]).exp();
      EXPECT_LT((expL - band4_rotation(R)).norm(), 1e-9) << "axis " << k << " angle " << th;
    }
  }
}

TEST(Init3D, BoundaryFamilyIsTheFramesWithTheNormalAsAxis) {
  const Vec9 ref = reference_octahedral_band4();
  std::mt19937_64 rng(7);
  std::vector<Vec3> normals = {Vec3::UnitZ(), -Vec3::UnitZ(), Vec3::UnitX(),
                               Vec3(1e-9, 0, -1).normalized(), Vec3(0, 0.3, -0.5).normalized()};
  for (int i = 0; i < 10; ++i) normals.push_back(random_unit(rng));
  for (const Vec3& n : normals) {
    const Mat3 Rn = rotation_z_to(n);
    EXPECT_LT((Rn * Vec3::UnitZ() - n).norm(), 1e-12);
    EXPECT_LT((Rn.transpose() * Rn - Mat3::Identity()).norm(), 1e-12);
    EXPECT_NEAR(Rn.determinant(), 1.0, 1e-12);
    for (double t : {0.0, 0.1, 0.5, 1.0, 2.0, -0.7, 3.0}) {
      const Mat3 frame = Rn * rotation_about_z(t);
      const Vec9 q = boundary_family_band4(n, std::cos(4 * t), std::sin(4 * t));
      EXPECT_LT((q - band4_rotation(frame) * ref).norm(), 1e-10 * ref.norm()) << "t " << t;
      // The unconstrained projection finds the same frame, which has n as an axis.
      const Mat3 P = project_to_octahedral_frame(q);
      EXPECT_LT(axis_gap_deg(P, n), 1e-5);
      EXPECT_LT(frames_gap_deg(columns(P), columns(frame)), 1e-5);
      // The projection within the family recovers it too (third column exactly n).
      const Mat3 B = project_to_boundary_family(n, q);
      EXPECT_LT((B.col(2) - n).norm(), 1e-12);
      EXPECT_LT(frames_gap_deg(columns(B), columns(frame)), 1e-6);
    }
  }
}

TEST(Init3D, BoundaryFamilyProjectionIsTheBestFrameWithTheNormalAsAxis) {
  // For an arbitrary q, no rotation about n does better than the projection.
  const Vec9 ref = reference_octahedral_band4();
  std::mt19937_64 rng(11);
  std::normal_distribution<double> g;
  for (int trial = 0; trial < 20; ++trial) {
    const Vec3 n = random_unit(rng);
    Vec9 q;
    for (int i = 0; i < 9; ++i) q[i] = g(rng);
    const Mat3 B = project_to_boundary_family(n, q);
    const double fb = (band4_rotation(B) * ref).dot(q);
    for (int s = 0; s < 90; ++s) {
      const double t = s * kPi / 180;  // the family has period pi/2
      const double f = (band4_rotation(rotation_z_to(n) * rotation_about_z(t)) * ref).dot(q);
      EXPECT_LE(f, fb + 1e-12);
    }
  }
}

TEST(Init3D, ProjectionRecoversRandomRotationsUpToOctahedralSymmetry) {
  const Vec9 ref = reference_octahedral_band4();
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g;
  for (int trial = 0; trial < 200; ++trial) {
    const Mat3 Q = random_rotation(rng);
    const Vec9 q = band4_rotation(Q) * ref;
    const Mat3 P = project_to_octahedral_frame(q);
    EXPECT_LT((P.transpose() * P - Mat3::Identity()).norm(), 1e-10);
    EXPECT_NEAR(P.determinant(), 1.0, 1e-10);
    EXPECT_LT(frames_gap_deg(columns(P), columns(Q)), 1e-5) << "trial " << trial;
    // Scale does not matter.
    EXPECT_LT(frames_gap_deg(columns(project_to_octahedral_frame(0.01 * q)), columns(Q)), 1e-5);
  }
  // Noisy vectors (noise 20% of |ref|): the projection is the global maximum (no worse
  // than a local ascent started at the true frame) and close to the true frame.
  double worst = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const Mat3 Q = random_rotation(rng);
    Vec9 noise;
    for (int i = 0; i < 9; ++i) noise[i] = g(rng);
    const Vec9 q = band4_rotation(Q) * ref + 0.2 * ref.norm() * noise.normalized();
    const Mat3 P = project_to_octahedral_frame(q);
    const Mat3 local = refine_octahedral_frame(q, Q);
    const double fP = (band4_rotation(P) * ref).dot(q), fL = (band4_rotation(local) * ref).dot(q);
    EXPECT_GE(fP, fL - 1e-9 * std::abs(fL)) << "trial " << trial;
    worst = std::max(worst, frames_gap_deg(columns(P), columns(Q)));
  }
  EXPECT_LT(worst, 8.0);  // measured 4.1
  RecordProperty("worst_noisy_gap_deg", std::to_string(worst));
}

TEST(Init3D, NearestRotationToFixedDirections) {
  std::mt19937_64 rng(5);
  for (int trial = 0; trial < 20; ++trial) {
    const Mat3 Q = random_rotation(rng);
    // Exact orthonormal data, signs flipped: the same lines.
    const std::array<Vec3, 3> d = {Vec3(Q.col(0)), Vec3(-Q.col(1)), Vec3(Q.col(2))};
    for (int count : {2, 3}) {
      const Mat3 R = nearest_rotation_to_directions(d, count);
      EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
      EXPECT_LT(frames_gap_deg(columns(R), columns(Q)), 1e-6);
    }
    // Two directions at 60 deg: the rotation splits the difference symmetrically.
    const Vec3 a = Q.col(0), b = std::cos(kPi / 3) * Q.col(0) + std::sin(kPi / 3) * Q.col(1);
    const Mat3 R = nearest_rotation_to_directions({a, b, Vec3::Zero()}, 2);
    EXPECT_NEAR(rad2deg(line_angle_3d(R.col(0), a)), 15.0, 1e-9);
    EXPECT_NEAR(rad2deg(line_angle_3d(R.col(1), b)), 15.0, 1e-9);
    EXPECT_LT(rad2deg(line_angle_3d(R.col(2), Q.col(2))), 1e-9);
  }
}

TEST(Init3D, ApplyConstraintsFixesDirectionsAndCompletesDegenerateFrames) {
  std::mt19937_64 rng(9);
  FrameField3D F;
  Constraints3D C;
  const Vec3 n = random_unit(rng), m = random_unit(rng), l = random_unit(rng);
  const Vec3 p = (m - m.dot(n) * n).normalized();  // perpendicular to n
  const Mat3 Q = random_rotation(rng);
  auto add = [&](std::array<Vec3, 3> field, std::vector<Vec3> fixed) {
    F.dirs.push_back(field);
    FacetConstraint3D c;
    c.count = static_cast<int>(fixed.size());
    for (int i = 0; i < c.count; ++i) c.dir[i] = fixed[i];
    C.facets.push_back(c);
  };
  const std::array<Vec3, 3> skewed = {Vec3(Q.col(0)), Vec3((Q.col(0) + Q.col(1)).normalized()),
                                      Vec3((Q.col(1) + Q.col(2)).normalized())};
  add(columns(Q), {});                                          // 0 free: untouched
  add(skewed, {Q.col(0)});                                      // 1: keeps its skewed others
  add({n, n, n}, {n});                                          // 2: degenerate, completed
  const Vec3 t = (n.cross(p) + 0.3 * n).normalized();           // transversal to (n, p)
  add({(n + 0.1 * l).normalized(), m, (m + 1e-3 * l).normalized()}, {n});  // 3: two nearly equal lines
  add({p, t, n}, {n, p});                                       // 4: keeps the transversal one
  add({n, p, (n + p).normalized()}, {n, p});                    // 5: coplanar, cross product
  add(columns(Q), {n, m, l});                                   // 6: all fixed
  const FrameField3D before = F;
  apply_constraints_3d(F, C);

  for (int k = 0; k < F.size(); ++k)
    for (int i = 0; i < C.facets[k].count; ++i) EXPECT_LT((F.dirs[k][i] - C.facets[k].dir[i].normalized()).norm(), 1e-15);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(F.dirs[0][i], before.dirs[0][i]);
  EXPECT_LT((F.dirs[1][1] - skewed[1]).norm(), 1e-15);
  EXPECT_LT((F.dirs[1][2] - skewed[2]).norm(), 1e-15);
  for (int k : {2, 3}) {
    EXPECT_LT(orthonormality_error(F.dirs[k]), 1e-12) << k;
  }
  // Tet 3: the completed pair is the orthonormal pair around n closest to the field's.
  {
    const Vec3 a = F.dirs[3][1], b = F.dirs[3][2];
    double best = 1e9;
    const Mat3 Rn = rotation_z_to(n);
    for (int s = 0; s < 3600; ++s) {
      const double t = s * kPi / 1800;
      for (double sign : {1.0, -1.0}) {
        const Vec3 e1 = Rn * Vec3(std::cos(t), std::sin(t), 0), e2 = sign * Rn * Vec3(-std::sin(t), std::cos(t), 0);
        const Vec3 l1 = before.dirs[3][1] - before.dirs[3][1].dot(n) * n;
        const Vec3 l2 = before.dirs[3][2] - before.dirs[3][2].dot(n) * n;
        best = std::min(best, (e1 - l1).squaredNorm() + (e2 - l2).squaredNorm());
      }
    }
    const Vec3 l1 = before.dirs[3][1] - before.dirs[3][1].dot(n) * n;
    const Vec3 l2 = before.dirs[3][2] - before.dirs[3][2].dot(n) * n;
    EXPECT_LE((a - l1).squaredNorm() + (b - l2).squaredNorm(), best + 1e-5);
  }
  EXPECT_LT((F.dirs[4][2] - t).norm(), 1e-15);  // the field's most transversal one
  EXPECT_LT(rad2deg(line_angle_3d(F.dirs[5][2], n.cross(p))), 1e-9);
  EXPECT_LT((F.dirs[6][2] - l).norm(), 1e-15);
}

TEST(Init3D, PairWeights) {
  const Domain d = make_domain(box_raw());
  const auto uni = facet_pairs_3d(d.mesh, d.topo, PairWeighting::Uniform);
  const auto geo = facet_pairs_3d(d.mesh, d.topo, PairWeighting::Geometric);
  ASSERT_EQ(uni.size(), d.topo.pairs.size());
  ASSERT_EQ(geo.size(), d.topo.pairs.size());
  for (std::size_t e = 0; e < uni.size(); ++e) {
    const int f = d.topo.pairs[e];
    EXPECT_EQ(uni[e].w, 1.0);
    EXPECT_EQ(geo[e].i, d.topo.face_tets[f][0]);
    EXPECT_EQ(geo[e].j, d.topo.face_tets[f][1]);
    const Tri& t = d.topo.faces[f];
    const double area = 0.5 * (d.mesh.vertices[t[1]] - d.mesh.vertices[t[0]])
                                  .cross(d.mesh.vertices[t[2]] - d.mesh.vertices[t[0]]).norm();
    EXPECT_NEAR(geo[e].w, area / (d.mesh.centroid(geo[e].i) - d.mesh.centroid(geo[e].j)).norm(), 1e-12);
  }
}

TEST(Init3D, SmoothInitOfABoxIsTheAxisAlignedFrame) {
  const Domain d = make_domain(box_raw());
  ASSERT_GT(d.mesh.num_facets(), 200);
  for (PairWeighting pw : {PairWeighting::Uniform, PairWeighting::Geometric}) {
    const auto pairs = facet_pairs_3d(d.mesh, d.topo, pw);
    const FrameField3D F = init_field_3d(d.mesh, d.topo, pairs, d.constraints, {InitKind::Smooth, 1});
    ASSERT_EQ(F.size(), d.mesh.num_facets());
    double worst = 0;
    for (int k = 0; k < F.size(); ++k) {
      worst = std::max(worst, frames_gap_deg(F.dirs[k], columns(Mat3::Identity())));
      EXPECT_LT(orthonormality_error(F.dirs[k]), 1e-9);
    }
    EXPECT_LT(worst, 1.0);
  }
}

TEST(Init3D, SmoothInitWithoutConstraintsIsConstant) {
  // No constrained tet: the first tet is pinned to the reference frame, the rest follow.
  Domain d = make_domain(box_raw());
  for (auto& c : d.constraints.facets) c = FacetConstraint3D{};
  const FrameField3D F = init_field_3d(d.mesh, d.topo, d.pairs, d.constraints, {InitKind::Smooth, 1});
  double worst = 0;
  for (const auto& f : F.dirs) worst = std::max(worst, frames_gap_deg(f, columns(Mat3::Identity())));
  EXPECT_LT(worst, 1e-6);
}

TEST(Init3D, SmoothInitOfARotatedBoxIsTheRotatedAxes) {
  std::mt19937_64 rng(2024);
  const Mat3 R = random_rotation(rng);
  RawMesh raw = box_raw();
  for (Vec3& p : raw.points) p = R * p + Vec3(0.3, -2, 5);
  const Domain d = make_domain(raw);
  const FrameField3D F = init_field_3d(d.mesh, d.topo, d.pairs, d.constraints, {InitKind::Smooth, 1});
  double worst = 0;
  for (int k = 0; k < F.size(); ++k) worst = std::max(worst, frames_gap_deg(F.dirs[k], columns(R)));
  EXPECT_LT(worst, 1.0);
}

TEST(Init3D, FixedDirectionsExactAndFramesOrthonormal) {
  const Domain box = make_domain(box_raw());
  const Domain ball = make_domain(ball_mesh(0.35));
  for (const Domain* d : {&box, &ball}) {
    for (InitKind kind : {InitKind::Smooth, InitKind::RandomOrthogonal, InitKind::Random}) {
      const FrameField3D F = init_field_3d(d->mesh, d->topo, d->pairs, d->constraints, {kind, 17});
      ASSERT_EQ(F.size(), d->mesh.num_facets());
      int constrained = 0;
      for (int k = 0; k < F.size(); ++k) {
        const auto& c = d->constraints.facets[k];
        constrained += c.count > 0;
        for (int i = 0; i < c.count; ++i) EXPECT_LT((F.dirs[k][i] - c.dir[i]).norm(), 1e-12);
        for (const Vec3& x : F.dirs[k]) EXPECT_NEAR(x.norm(), 1.0, 1e-12);
        if (kind != InitKind::Random) EXPECT_LT(orthonormality_error(F.dirs[k]), 1e-9) << "kind " << int(kind) << " tet " << k;
      }
      EXPECT_GT(constrained, 0);
    }
  }
}

TEST(Init3D, SmoothInitOfACylinderHasItsAxisAsAFrameAxis) {
  // Caps fix z, the lateral surface the radial normal: the family of the lateral tets
  // contains the frames with z as an axis, and the solve picks them.
  const Domain d = make_domain(mesh_geo_source(
      "SetFactory(\"OpenCASCADE\");\nCylinder(1) = {0, 0, 0, 0, 0, 2, 1};\n", ReadOptions{0.25, 3}, "cylinder"));
  const FrameField3D F = init_field_3d(d.mesh, d.topo, d.pairs, d.constraints, {InitKind::Smooth, 1});
  double worst = 0;
  for (const auto& f : F.dirs) {
    double best = 90;
    for (const Vec3& x : f) best = std::min(best, line_gap_deg(x, Vec3::UnitZ()));
    worst = std::max(worst, best);
  }
  EXPECT_LT(worst, 5.0);
}

TEST(Init3D, SmoothInitOfABallIsSmoothAwayFromItsSingularities) {
  // A sanity check of the whole chain on a curved boundary: boundary tets have their
  // normal as an axis, and most neighbouring frames are close.
  const Domain d = make_domain(ball_mesh(0.3));
  const FrameField3D F = init_field_3d(d.mesh, d.topo, d.pairs, d.constraints, {InitKind::Smooth, 1});
  int close = 0;
  for (const auto& p : d.pairs) close += frames_gap_deg(F.dirs[p.i], F.dirs[p.j]) < 15.0;
  EXPECT_GT(close, 0.85 * static_cast<double>(d.pairs.size()));
}

TEST(Init3D, DeterministicForASeed) {
  const Domain d = make_domain(box_raw());
  for (InitKind kind : {InitKind::Smooth, InitKind::RandomOrthogonal, InitKind::Random}) {
    const FrameField3D a = init_field_3d(d.mesh, d.topo, d.pairs, d.constraints, {kind, 5});
    const FrameField3D b = init_field_3d(d.mesh, d.topo, d.pairs, d.constraints, {kind, 5});
    const FrameField3D c = init_field_3d(d.mesh, d.topo, d.pairs, d.constraints, {kind, 6});
    bool differs = false;
    for (int k = 0; k < a.size(); ++k) {
      for (int i = 0; i < 3; ++i) {
        EXPECT_EQ(a.dirs[k][i], b.dirs[k][i]);
        differs |= a.dirs[k][i] != c.dirs[k][i];
      }
    }
    EXPECT_EQ(differs, kind != InitKind::Smooth);
  }
}
