// On parallelograms the best field is known: the constant frame of the two side
// directions fits every boundary and corner constraint at zero energy. The default 2D
// optimizer must find it, whatever the skew, the mesh size, the placement and the
// scale of the domain: final energy at most 1e-8 of the orthogonal cross-field start's,
// no interior singularity, and every frame's acute angle the domain's to 1e-4 rad.
//
// Every corner is made sharp: a corner of a rhombus with angle A turns by A at its
// obtuse corners (180 - A interior), so at A = 15 deg the default feature angle of
// 30 deg would miss them; the sweep passes a feature angle of 10 deg, below every
// turning angle here, and checks that the four corners (and only they) are found.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <chrono>
#include <cmath>
#include <sstream>
#include <string>

#include "skewframe/field/pipeline_2d.h"
#include "skewframe/io/read_mesh.h"
#include "support/test_domains.h"

using namespace skewframe;

namespace {

// A parallelogram with sides `a` (along x) and `b` (at angle_deg from x), corners
// from the origin, gmsh's built-in kernel with point size h; then every point is
// rotated about z by rotate_deg and multiplied by `scale`.
RawMesh parallelogram(double angle_deg, double a, double b, double h, double rotate_deg = 0, double scale = 1) {
  const double c = std::cos(deg2rad(angle_deg)), s = std::sin(deg2rad(angle_deg));
  std::ostringstream g;
  g.precision(17);
  g << "h = " << h << ";\n"
    << "Point(1) = {0, 0, 0, h};\n"
    << "Point(2) = {" << a << ", 0, 0, h};\n"
    << "Point(3) = {" << a + b * c << ", " << b * s << ", 0, h};\n"
    << "Point(4) = {" << b * c << ", " << b * s << ", 0, h};\n"
    << "Line(1) = {1, 2}; Line(2) = {2, 3}; Line(3) = {3, 4}; Line(4) = {4, 1};\n"
    << "Curve Loop(5) = {1, 2, 3, 4};\nPlane Surface(6) = {5};\n";
  RawMesh m = mesh_geo_source(g.str(), ReadOptions{}, "parallelogram");
  const Eigen::Matrix3d R = Eigen::AngleAxisd(deg2rad(rotate_deg), Vec3::UnitZ()).toRotationMatrix();
  for (auto& p : m.points) p = scale * (R * p);
  return m;
}

// The mesh size that gives about n triangles on area A (gmsh: about 2.5 A / h^2).
double size_for(double area, double n) { return std::sqrt(2.5 * area / n); }

// The default options, on one thread: the tests share a two-core machine, and OpenMP
// threads that wait actively for a busy core slow the solver by orders of magnitude.
// Results do not depend on the thread count (cli_optimizer_test checks it).
FieldOptions2D options(double feature_angle_deg) {
  FieldOptions2D o;
  o.mbo.threads = 1;
  o.constraints.feature_angle_deg = feature_angle_deg;
  return o;
}

// E_s of the orthogonal cross-field start (InitKind::Smooth) on R's mesh and constraints.
double cross_field_start_energy(const FieldResult2D& R, const FieldOptions2D& o) {
  const auto pairs = facet_pairs_2d(R.mesh, R.topo, o.weights);
  const FrameField2D start = init_field_2d(R.mesh.num_facets(), pairs, R.constraints, InitOptions2D{InitKind::Smooth, 1});
  const SmoothnessEnergy2D energy(pairs, R.mesh.num_facets(), o.lambda, o.fourier);
  return energy.evaluate(pack_field_2d(start), nullptr);
}

struct Outcome {
  int triangles = 0;
  double final_energy = 0, cross_energy = 0, worst_angle_error = 0, seconds = 0;
};

// Runs the pipeline and checks the constant skewed field; returns what was measured.
Outcome expect_constant_field(const RawMesh& raw, double angle_deg, const FieldOptions2D& o, const std::string& what) {
  const auto t0 = std::chrono::steady_clock::now();
  const FieldResult2D R = compute_field_2d(planar_tri_mesh(raw), o);
  Outcome out;
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out.triangles = R.mesh.num_facets();
  out.final_energy = R.mbo.final_energy;
  out.cross_energy = cross_field_start_energy(R, o);
  EXPECT_EQ(R.constraints.corner_vertices.size(), 4u) << what;
  EXPECT_GT(out.cross_energy, 0.0) << what;
  EXPECT_LE(out.final_energy, 1e-8 * out.cross_energy)
      << what << ": E " << out.final_energy << ", cross-field start " << out.cross_energy << ", stop "
      << R.mbo.stop_reason;
  int interior = 0;
  for (const auto& s : R.singularities) interior += !s.boundary;
  EXPECT_EQ(interior, 0) << what;
  EXPECT_TRUE(R.singularities.empty()) << what << ": " << R.singularities.size() << " singularities";
  const double expected = deg2rad(angle_deg);
  int off = 0;
  for (int t = 0; t < R.field.size(); ++t) {
    const double err = std::abs(frame_acute_angle(R.field.ub[t], R.field.vb[t]) - expected);
    out.worst_angle_error = std::max(out.worst_angle_error, err);
    off += err > 1e-4;
  }
  EXPECT_EQ(off, 0) << what << ": " << off << " of " << R.field.size()
                    << " frames off the domain angle by more than 1e-4 rad (worst " << out.worst_angle_error << ")";
  EXPECT_EQ(R.stats.max_residual, 0.0) << what;
  std::printf("[ %s ] %d triangles: E %.3g (cross-field start %.4g, ratio %.3g), %zu singularities, worst angle "
              "error %.3g rad, stop %s, %.2f s\n",
              what.c_str(), out.triangles, out.final_energy, out.cross_energy, out.final_energy / out.cross_energy,
              R.singularities.size(), out.worst_angle_error, R.mbo.stop_reason.c_str(), out.seconds);
  return out;
}

}  // namespace

TEST(OptimizerSkewed2D, RhombiAndParallelogramsReachTheConstantFieldAtEveryMeshSize) {
  // Rhombi (sides 1 and 1) and parallelograms (sides 1 and 2), each unrotated and
  // rotated by 23 deg, at about 300, 2,500 and 20,000 triangles.
  for (double angle : {15.0, 30.0, 45.0, 60.0}) {
    for (const auto& [b, rotate] : {std::pair{1.0, 0.0}, std::pair{1.0, 23.0}, std::pair{2.0, 0.0}, std::pair{2.0, 23.0}}) {
      const double area = b * std::sin(deg2rad(angle));
      int previous = 0;
      for (double n : {300.0, 2500.0, 20000.0}) {
        const double h = size_for(area, n);
        std::ostringstream what;
        what << angle << " deg, sides 1 x " << b << ", rotated " << rotate << " deg, h " << h;
        const Outcome o = expect_constant_field(parallelogram(angle, 1, b, h, rotate), angle, options(10), what.str());
        EXPECT_GT(o.triangles, previous) << what.str();
        previous = o.triangles;
      }
      EXPECT_GE(previous, 15000) << angle;  // the finest mesh is near 20k triangles
    }
  }
}

TEST(OptimizerSkewed2D, ScaleAndRotationChangeNothing) {
  // The same 30 deg parallelogram (sides 1 x 2) at about 2,500 triangles, rotated by
  // 23 deg, shrunk a thousandfold and grown a thousandfold.
  const double h = size_for(2 * std::sin(deg2rad(30.0)), 2500);
  for (double scale : {1e-3, 1e3}) {
    const std::string what = "30 deg, sides 1 x 2, rotated 23 deg, scaled x" + std::to_string(scale);
    expect_constant_field(parallelogram(30, 1, 2, h, 23, scale), 30, options(10), what);
  }
}

TEST(OptimizerSkewed2D, ThirtyDegreeRhombusAtH003WithTheDefaultOptions) {
  // The former failure (MATH.md sec. 8): from the cross field every solver stopped at
  // 463-682 with four singularities. Default options throughout, the feature angle
  // included (the 150 deg corners turn by exactly 30 deg: corners at the default).
  const RawMesh raw = test::rhombus(30, 0.03);
  const Outcome o = expect_constant_field(raw, 30, FieldOptions2D{}, "30 deg rhombus, h 0.03, default options");
  EXPECT_NEAR(o.triangles, 1390, 50);
}
