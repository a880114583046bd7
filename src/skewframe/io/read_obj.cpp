// Wavefront OBJ reader: `v` (2 or 3 coordinates, a 4th `w` ignored), `f` polygons
// (triangles kept, larger polygons split into triangles: add_face, raw_mesh.h), `l` polylines -> line segments,
// `p` points -> corners; `i`, `i/t`, `i//n`, `i/t/n` and negative (relative) indices.
// Everything else (vt, vn, g, o, s, usemtl, ...) is skipped.
// Hand-written on purpose: it reports the line of an error and is fuzzed, so it must
// never crash, hang or allocate more than the file size justifies.
#include <string>

#include "skewframe/core/errors.h"
#include "skewframe/io/read_mesh.h"

namespace skewframe {

namespace {

using detail::TextCursor;

// The vertex part of `i[/t[/n]]`, as a 0-based index into the first `nv` vertices.
int obj_index(TextCursor& cur, std::string_view tok, std::size_t nv) {
  const long long v = cur.to_int(tok.substr(0, tok.find('/')), "vertex index");
  const long long n = static_cast<long long>(nv);
  const long long idx = v < 0 ? n + v : v - 1;  // negative: relative to the last vertex
  if (v == 0 || idx < 0 || idx >= n)
    cur.fail("vertex index " + std::to_string(v) + " out of range (" + std::to_string(n) +
             " vertices defined so far)");
  return static_cast<int>(idx);
}

std::vector<int> read_indices(TextCursor& cur, std::size_t nv) {
  std::vector<int> ids;
  std::string_view tok;
  while (cur.next_in_line(tok)) ids.push_back(obj_index(cur, tok, nv));
  return ids;
}

}  // namespace

RawMesh parse_obj(std::string_view data, const std::string& name) {
  if (data.empty()) throw InputError(name + ": file is empty");
  TextCursor cur(data, name, /*hash_comments=*/true);
  RawMesh mesh;
  mesh.source = name;
  while (!cur.at_end()) {
    const std::string_view key = cur.next("keyword");
    const int line = cur.line();
    if (key == "v") {
      Vec3 p(0, 0, 0);
      std::string_view tok;
      for (int k = 0; k < 3; ++k) {
        if (!cur.next_in_line(tok)) {
          if (k < 2) cur.fail_at(line, "vertex with fewer than 2 coordinates");
          break;
        }
        p[k] = cur.to_real(tok, "vertex coordinate");
      }
      mesh.points.push_back(p);
    } else if (key == "f") {
      const std::vector<int> ids = read_indices(cur, mesh.points.size());
      if (ids.size() < 3) cur.fail_at(line, "face with fewer than 3 vertices");
      add_face(mesh, ids.data(), ids.size());  // quads and polygons split into triangles
    } else if (key == "l") {
      const std::vector<int> ids = read_indices(cur, mesh.points.size());
      if (ids.size() < 2) cur.fail_at(line, "line with fewer than 2 vertices");
      for (std::size_t i = 0; i + 1 < ids.size(); ++i) mesh.lines.push_back({ids[i], ids[i + 1]});
    } else if (key == "p") {
      const std::vector<int> ids = read_indices(cur, mesh.points.size());
      mesh.corners.insert(mesh.corners.end(), ids.begin(), ids.end());
    }
    cur.skip_line();  // rest of the line: w, unknown statements' arguments, ...
  }
  return mesh;
}

}  // namespace skewframe
