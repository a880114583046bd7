#include "support/grid_mesh.h"

#include <cmath>

namespace skewframe::test {

TriMesh2D grid_mesh(int nx, int ny, Vec2 e1, Vec2 e2) {
  RawMesh raw;
  raw.source = "grid";
  for (int j = 0; j <= ny; ++j) {
    for (int i = 0; i <= nx; ++i) {
      const Vec2 p = (double(i) / nx) * e1 + (double(j) / ny) * e2;
      raw.points.emplace_back(p.x(), p.y(), 0.0);
    }
  }
  auto id = [&](int i, int j) { return j * (nx + 1) + i; };
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      const int a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
      if ((i + j) % 2 == 0) {
        raw.triangles.push_back({a, b, c});
        raw.triangles.push_back({a, c, d});
      } else {
        raw.triangles.push_back({a, b, d});
        raw.triangles.push_back({b, c, d});
      }
    }
  }
  return planar_tri_mesh(raw);
}

TriMesh2D polygon_fan(int n, int shift) {
  RawMesh raw;
  raw.source = "polygon";
  raw.points.emplace_back(0, 0, 0);
  for (int k = 0; k < n; ++k) raw.points.emplace_back(std::cos(2 * kPi * k / n), std::sin(2 * kPi * k / n), 0);
  for (int k = 0; k < n; ++k) {
    const int j = (k + shift) % n;
    raw.triangles.push_back({0, 1 + j, 1 + (j + 1) % n});
  }
  return planar_tri_mesh(raw);
}

}  // namespace skewframe::test
