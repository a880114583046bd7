// See raw_mesh.h: splitting the faces of more than three corners into triangles.
#include "skewframe/mesh/raw_mesh.h"

namespace skewframe {

void add_face(RawMesh& mesh, const int* ids, std::size_t n, bool has_tags, int tag) {
  if (n < 3) {
    ++mesh.ignored_elements;
    return;
  }
  auto push = [&](int a, int b, int c) {
    mesh.triangles.push_back({a, b, c});
    if (has_tags) mesh.triangle_tags.push_back(tag);
  };
  if (n == 3) {
    push(ids[0], ids[1], ids[2]);
    return;
  }
  ++mesh.split_polygons;
  if (n == 4) {
    const int np = static_cast<int>(mesh.points.size());
    bool first = true;  // the diagonal 0-2
    if (ids[0] >= 0 && ids[1] >= 0 && ids[2] >= 0 && ids[3] >= 0 && ids[0] < np && ids[1] < np && ids[2] < np &&
        ids[3] < np) {
      const Vec3 &a = mesh.points[ids[0]], &b = mesh.points[ids[1]], &c = mesh.points[ids[2]], &d = mesh.points[ids[3]];
      const bool ok02 = (b - a).cross(c - a).dot((c - a).cross(d - a)) > 0;
      const bool ok13 = (c - b).cross(d - b).dot((d - b).cross(a - b)) > 0;
      first = ok02 ? !ok13 || (c - a).squaredNorm() <= (d - b).squaredNorm() : !ok13;
    }
    if (first) {
      push(ids[0], ids[1], ids[2]);
      push(ids[0], ids[2], ids[3]);
    } else {
      push(ids[1], ids[2], ids[3]);
      push(ids[1], ids[3], ids[0]);
    }
    return;
  }
  for (std::size_t k = 1; k + 1 < n; ++k) push(ids[0], ids[k], ids[k + 1]);
}

}  // namespace skewframe
