// repair_frame_3d (field/frame_repair_3d.h): the least change of a degenerate frame's
// free directions that makes it valid, the fixed directions kept bit for bit.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>

#include "skewframe/core/types.h"
#include "skewframe/field/frame_field_3d.h"
#include "skewframe/field/frame_repair_3d.h"

using namespace skewframe;

namespace {

using Frame = std::array<Vec3, 3>;

std::array<double, 9> pack(const Frame& f) {
  std::array<double, 9> x{};
  for (int i = 0; i < 3; ++i)
    for (int c = 0; c < 3; ++c) x[3 * i + c] = f[i][c];
  return x;
}

Frame unpack(const std::array<double, 9>& x) {
  return {Vec3(x[0], x[1], x[2]), Vec3(x[3], x[4], x[5]), Vec3(x[6], x[7], x[8])};
}

Vec3 at_angle(const Vec3& from, const Vec3& towards, double deg) {
  const Vec3 p = (towards - towards.dot(from) * from).normalized();
  return std::cos(deg2rad(deg)) * from + std::sin(deg2rad(deg)) * p;
}

bool degenerate(const Frame& f) { return degenerate_frame_3d(f, deg2rad(10.0)); }

}  // namespace

TEST(FrameRepair3D, AValidFrameIsNotChanged) {
  const Vec3 u = Vec3(1, 2, 3).normalized();
  const Frame f{u, at_angle(u, Vec3(0, 0, 1), 40), Vec3(0.3, -1, 0.2).normalized()};
  ASSERT_FALSE(degenerate(f));
  for (int fixed = 0; fixed < 3; ++fixed) {
    auto x = pack(f);
    repair_frame_3d(x.data(), fixed);
    EXPECT_EQ(x, pack(f)) << fixed << " fixed";
  }
}

TEST(FrameRepair3D, ANarrowPairIsOpenedToTheRepairAngleInItsOwnPlane) {
  // The free v 5 deg from the fixed u, w orthogonal to both: v turns away from u by
  // 7 deg, in the plane of u and v, and nothing else moves.
  const Vec3 u(1, 0, 0), w(0, 0, 1);
  for (double deg : {0.0, 0.5, 5.0, 9.9}) {
    const Vec3 v = deg > 0 ? at_angle(u, Vec3(0, 1, 0), deg) : Vec3(-u);
    const Frame f{u, v, w};
    ASSERT_TRUE(degenerate(f));
    auto x = pack(f);
    repair_frame_3d(x.data(), 1);
    const Frame r = unpack(x);
    EXPECT_FALSE(degenerate(r)) << deg;
    EXPECT_EQ(r[0], u) << deg;
    EXPECT_EQ(r[2], w) << deg;
    EXPECT_NEAR(rad2deg(line_angle_3d(r[0], r[1])), kRepairAngleDeg, 1e-9) << deg;
    EXPECT_NEAR(r[1].norm(), 1.0, 1e-12);
    EXPECT_NEAR(r[1].z(), 0.0, 1e-12) << deg << ": left the plane of u and v";
  }
}

TEST(FrameRepair3D, AFlatFrameIsTiltedOutOfThePlaneOfTheFixedPair) {
  // Pairwise 60 deg apart, all three in the plane z = 0: flat, though no pair is narrow.
  const Vec3 u(1, 0, 0), v = at_angle(u, Vec3(0, 1, 0), 60), w = at_angle(u, Vec3(0, 1, 0), 120);
  const Frame f{u, v, w};
  ASSERT_TRUE(degenerate(f));
  auto x = pack(f);
  repair_frame_3d(x.data(), 2);
  const Frame r = unpack(x);
  EXPECT_FALSE(degenerate(r));
  EXPECT_EQ(r[0], u);
  EXPECT_EQ(r[1], v);
  EXPECT_NEAR(rad2deg(std::asin(sin_to_plane(r[2], u, v))), kRepairAngleDeg, 1e-9);
  // Tilted, not turned: its projection on the plane keeps its direction.
  EXPECT_NEAR(Vec3(r[2].x(), r[2].y(), 0).normalized().dot(w), 1.0, 1e-12);
}

TEST(FrameRepair3D, RandomDegenerateFramesEndValidWithTheirFixedDirectionsKept) {
  // Frames made degenerate on purpose (a free direction near another line or near the
  // plane of the other two), with 0, 1 or 2 fixed directions; two fixed ones at least
  // 10 deg apart, as constraints are. Every repair ends valid, and moves a free
  // direction less than making it orthogonal would where one turn suffices.
  std::mt19937 rng(7);
  std::normal_distribution<double> g;
  std::uniform_real_distribution<double> unit(0, 1);
  auto random_unit = [&] { return Vec3(g(rng), g(rng), g(rng)).normalized(); };
  int tried = 0;
  for (int k = 0; k < 3000; ++k) {
    const int fixed = k % 3;
    Frame f{random_unit(), random_unit(), random_unit()};
    if (fixed == 2 && line_angle_3d(f[0], f[1]) < deg2rad(10.0)) continue;
    // Collapse the last direction onto the first, or into the plane of the other two.
    if (k % 2 == 0) {
      f[2] = at_angle(f[0], f[2], 9.9 * unit(rng));
    } else {
      const Vec3 n = f[0].cross(f[1]).normalized();
      f[2] = (f[2] - (f[2].dot(n) - 0.1 * (unit(rng) - 0.5)) * n).normalized();
    }
    if (!degenerate(f)) continue;
    ++tried;
    auto x = pack(f);
    repair_frame_3d(x.data(), fixed);
    const Frame r = unpack(x);
    ASSERT_FALSE(degenerate(r)) << "frame " << k << ", " << fixed << " fixed";
    for (int i = 0; i < fixed; ++i) ASSERT_EQ(r[i], f[i]) << "frame " << k;
    for (int i = 0; i < 3; ++i) ASSERT_NEAR(r[i].norm(), 1.0, 1e-12) << "frame " << k;
    if (fixed == 2) {
      // Only w could move, and by no more than the 90 deg of an orthogonal w.
      EXPECT_LT(line_angle_3d(r[2], f[2]), line_angle_3d(f[0].cross(f[1]), f[2]) + 1e-12) << "frame " << k;
    }
  }
  EXPECT_GT(tried, 2000) << "too few degenerate frames drawn: the test checks little";
}

TEST(FrameRepair3D, AFrameExactlyAsWideAsTheThresholdIsNotDegenerate) {
  // A 10 deg wedge's constraints fix two normals 10 deg apart (as lines); their computed
  // angle is 10 deg up to round-off either way. Such a frame is valid; 0.01 deg less is
  // not.
  int exact = 0;
  for (int k = 0; k < 360; ++k) {
    const double phi = deg2rad(k + 0.37);
    const Vec3 n1(0, -std::sin(phi), std::cos(phi)), n2(0, std::sin(phi + deg2rad(10.0)), -std::cos(phi + deg2rad(10.0)));
    const Vec3 x(1, 0, 0);
    exact += std::abs(line_angle_3d(n1, n2) - deg2rad(10.0)) > 0;
    EXPECT_FALSE(degenerate(Frame{n1, n2, x})) << k;
    const Vec3 n3(0, std::sin(phi + deg2rad(9.99)), -std::cos(phi + deg2rad(9.99)));
    EXPECT_TRUE(degenerate(Frame{n1, n3, x})) << k;
  }
  EXPECT_GT(exact, 0) << "every angle came out exact: the round-off case is not exercised";
}
