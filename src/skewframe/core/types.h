// Small shared vocabulary types.
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products of Vec3
#include <array>
#include <vector>

namespace skewframe {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Tri = std::array<int, 3>;
using Tet = std::array<int, 4>;
using Seg = std::array<int, 2>;

inline constexpr double kPi = 3.14159265358979323846;
inline double deg2rad(double d) { return d * kPi / 180.0; }
inline double rad2deg(double r) { return r * 180.0 / kPi; }

}  // namespace skewframe
