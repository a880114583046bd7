// Test surfaces (see surface_meshes.h).
#include "support/surface_meshes.h"

#include <cmath>
#include <cstdio>
#include <map>

namespace skewframe::test {

namespace {

// Grid points of the six faces of [-1,1]^3 (or [0,1]^3), shared along the cube's edges.
RawMesh cube_grid(int n, bool unit) {
  RawMesh m;
  m.source = unit ? "<cube>" : "<cube sphere>";
  std::map<std::array<long long, 3>, int> id;
  auto point = [&](std::array<int, 3> g) {
    std::array<long long, 3> key{g[0], g[1], g[2]};
    auto [it, inserted] = id.try_emplace(key, static_cast<int>(m.points.size()));
    if (inserted) {
      Vec3 p(g[0], g[1], g[2]);
      p /= n;  // in [0, 1]
      if (!unit) p = (2.0 * p - Vec3::Ones()).normalized();
      m.points.push_back(p);
    }
    return it->second;
  };
  for (int axis = 0; axis < 3; ++axis) {
    for (int side = 0; side < 2; ++side) {
      const int a = (axis + 1) % 3, b = (axis + 2) % 3;
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          auto g = [&](int di, int dj) {
            std::array<int, 3> q{};
            q[axis] = side * n;
            q[a] = i + di;
            q[b] = j + dj;
            return point(q);
          };
          const int p00 = g(0, 0), p10 = g(1, 0), p11 = g(1, 1), p01 = g(0, 1);
          // Alternating diagonals; orientation is made consistent by build_tri_mesh.
          if ((i + j) % 2 == 0) {
            m.triangles.push_back({p00, p10, p11});
            m.triangles.push_back({p00, p11, p01});
          } else {
            m.triangles.push_back({p00, p10, p01});
            m.triangles.push_back({p10, p11, p01});
          }
        }
    }
  }
  return m;
}

}  // namespace

RawMesh cube_sphere(int n) { return cube_grid(n, false); }
RawMesh cube_surface(int n) { return cube_grid(n, true); }

RawMesh torus(double R, double r, int nu, int nv) {
  RawMesh m;
  m.source = "<torus>";
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const double u = 2 * kPi * i / nu, v = 2 * kPi * j / nv;
      m.points.push_back({(R + r * std::cos(v)) * std::cos(u), (R + r * std::cos(v)) * std::sin(u), r * std::sin(v)});
    }
  auto id = [&](int i, int j) { return ((i + nu) % nu) * nv + (j + nv) % nv; };
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      m.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return m;
}

RawMesh open_cylinder(int n, int rows, double h) {
  RawMesh m;
  m.source = "<cylinder>";
  for (int j = 0; j <= rows; ++j)
    for (int i = 0; i < n; ++i) {
      const double a = 2 * kPi * i / n;
      m.points.push_back({std::cos(a), std::sin(a), h * j / rows});
    }
  auto id = [&](int i, int j) { return j * n + (i + n) % n; };
  for (int j = 0; j < rows; ++j)
    for (int i = 0; i < n; ++i) {
      m.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return m;
}

RawMesh bent_parallelogram(int nx, int ny, double radius) {
  // Rulings at angles k * dphi; the strip between two rulings is planar, of width d (the
  // chord). Row j (height j * hz) starts at ruling j: with hz = d tan 60 deg the slanted
  // sides run at 60 deg in the developed plane.
  RawMesh m;
  m.source = "<bent parallelogram>";
  const int rulings = nx + ny + 1;
  const double dphi = kPi / rulings;
  const double d = 2 * radius * std::sin(dphi / 2), hz = d * std::tan(deg2rad(60.0));
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) {
      const double a = (i + j) * dphi;
      m.points.push_back({radius * std::cos(a), radius * std::sin(a), j * hz});
    }
  auto id = [&](int i, int j) { return j * (nx + 1) + i; };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      // Cell (i, j): rulings i + j .. i + j + 2; each triangle spans two adjacent ones.
      m.triangles.push_back({id(i, j), id(i + 1, j), id(i, j + 1)});
      m.triangles.push_back({id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return m;
}

RawMesh transformed(const RawMesh& m, const Eigen::Matrix3d& Q, double scale, const Vec3& shift) {
  RawMesh out = m;
  for (Vec3& p : out.points) p = scale * (Q * p) + shift;
  return out;
}

TriMesh2D as_surface(const TriMesh2D& planar) {
  TriMesh2D m = planar;
  m.points.clear();
  for (int v = 0; v < planar.num_vertices(); ++v) m.points.push_back(planar.point3d(v));
  m.basis.resize(m.num_facets());
  for (int t = 0; t < m.num_facets(); ++t) {
    const auto& f = m.triangles[t];
    const Vec3 a = m.points[f[1]] - m.points[f[0]], b = m.points[f[2]] - m.points[f[0]];
    m.basis[t].n = a.cross(b).normalized();
    m.basis[t].e1 = a.normalized();
    m.basis[t].e2 = m.basis[t].n.cross(m.basis[t].e1);
  }
  return m;
}

std::string ascii_stl(const RawMesh& m) {
  std::string s = "solid test\n";
  for (const Tri& t : m.triangles) {
    s += "  facet normal 0 0 0\n    outer loop\n";
    for (int v : t) {
      char line[160];
      std::snprintf(line, sizeof line, "      vertex %.17g %.17g %.17g\n", m.points[v].x(), m.points[v].y(), m.points[v].z());
      s += line;
    }
    s += "    endloop\n  endfacet\n";
  }
  return s + "endsolid test\n";
}

}  // namespace skewframe::test
