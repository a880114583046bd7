// Curved triangle surfaces built by the tests themselves (no gmsh), as RawMesh input for
// build_tri_mesh: closed and open, genus 0 and 1, developable and not.
#pragma once
#include <string>
#include <functional>

#include "skewframe/mesh/raw_mesh.h"
#include "skewframe/mesh/tri_mesh.h"

namespace skewframe::test {

// The unit sphere as a cube with an n x n grid per face, projected radially (12 n^2
// triangles; chi = 2).
RawMesh cube_sphere(int n);
// The surface of the cube [0,1]^3 with an n x n grid per face (12 n^2 triangles): 12 sharp
// edges, 8 corners.
RawMesh cube_surface(int n);
// A torus of radii R (tube centre) and r, nu x nv quads split in two (chi = 0).
RawMesh torus(double R, double r, int nu, int nv);
// The triangles of m as an ASCII STL file's text (normals written as 0 0 0).
std::string ascii_stl(const RawMesh& m);
// An open cylinder of radius 1 and height h, n segments around, m rows (chi = 0). Its
// triangles lie on the planar strips of an n-sided prism: exactly developable.
RawMesh open_cylinder(int n, int m, double h);
// A parallelogram of angle 60 deg (nx cells along its base, ny rows) bent onto a prism of
// radius `radius` whose faces each hold whole triangles: every row is shifted by one
// strip, so the surface is exactly developable and the parallelogram's constant skewed
// field is parallel on it. Base and slanted sides are equal in cell count only.
RawMesh bent_parallelogram(int nx, int ny, double radius);

// The same points moved by x -> scale * Q x + shift (a rigid motion and a scaling).
RawMesh transformed(const RawMesh& m, const Eigen::Matrix3d& Q, double scale, const Vec3& shift);

// A planar mesh written in surface form (points and per-facet tangent bases, e1 along
// each facet's first edge): every pair then has a non-zero connection angle although the
// domain is flat.
TriMesh2D as_surface(const TriMesh2D& planar);

}  // namespace skewframe::test
