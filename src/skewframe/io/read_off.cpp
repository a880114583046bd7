// Object File Format (OFF) reader: headers OFF / COFF / NOFF / CNOFF / STOFF (a missing
// header is tolerated), '#' comments, "nv nf ne" counts, one vertex per line (x y z,
// anything after it on the line such as colours or normals is ignored), faces
// "n i1 .. in [colour]" with 0-based indices: triangles kept, quads and larger polygons
// split into triangles (add_face, raw_mesh.h), faces of fewer than 3 corners counted as
// ignored. The edge count is read and ignored.
// Hand-written on purpose: it reports the line of an error and is fuzzed, so it must
// never crash, hang or allocate more than the file size justifies.
#include <string>
#include <vector>

#include "skewframe/core/errors.h"
#include "skewframe/io/read_mesh.h"

namespace skewframe {

namespace {

// "OFF" with optional ST / C / N prefixes (texture, colour, normal per vertex).
bool is_off_header(std::string_view tok) {
  if (tok.size() < 3 || tok.substr(tok.size() - 3) != "OFF") return false;
  std::string_view prefix = tok.substr(0, tok.size() - 3);
  for (std::string_view p : {"ST", "C", "N"})
    if (prefix.substr(0, p.size()) == p) prefix.remove_prefix(p.size());
  return prefix.empty();
}

bool starts_like_number(std::string_view tok) {
  return !tok.empty() && ((tok[0] >= '0' && tok[0] <= '9') || tok[0] == '+' || tok[0] == '-');
}

}  // namespace

RawMesh parse_off(std::string_view data, const std::string& name) {
  if (data.empty()) throw InputError(name + ": file is empty");
  detail::TextCursor cur(data, name, /*hash_comments=*/true);
  RawMesh mesh;
  mesh.source = name;

  std::string_view first = cur.next("OFF header");
  long long nv = 0;
  if (is_off_header(first)) {
    nv = cur.next_int("vertex count");
  } else if (first.find("OFF") != std::string_view::npos) {
    cur.fail("unsupported OFF variant '" + detail::printable(first) + "' (only 3D OFF/COFF/NOFF/STOFF)");
  } else if (starts_like_number(first)) {
    nv = cur.to_int(first, "vertex count");
  } else {
    cur.fail("not an OFF file: expected the header 'OFF', got '" + detail::printable(first) + "'");
  }
  const long long nf = cur.next_int("face count");
  const long long ne = cur.next_int("edge count");
  if (ne < 0) cur.fail("negative edge count " + std::to_string(ne));
  cur.skip_line();

  cur.check_count(nv, 6, "vertices");  // "x y z\n": at least 6 bytes each
  mesh.points.reserve(static_cast<std::size_t>(nv));
  for (long long i = 0; i < nv; ++i) {
    Vec3 p;
    for (int k = 0; k < 3; ++k) p[k] = cur.next_real("vertex coordinate");
    mesh.points.push_back(p);
    cur.skip_line();
  }

  cur.check_count(nf, 4, "faces");  // "1 a\n": at least 4 bytes each
  std::vector<int> face;
  for (long long f = 0; f < nf; ++f) {
    const long long n = cur.next_int("face size");
    const int line = cur.line();
    if (n < 1) cur.fail("bad face size " + std::to_string(n));
    cur.check_count(n, 2, "face vertices");
    face.clear();
    for (long long k = 0; k < n; ++k) {
      const long long id = cur.next_int("vertex index");
      if (id < 0 || id >= nv)
        cur.fail("vertex index " + std::to_string(id) + " out of range (0.." + std::to_string(nv - 1) + ")");
      face.push_back(static_cast<int>(id));
    }
    if (cur.line() != line) cur.fail_at(line, "face spans several lines (too few indices?)");
    add_face(mesh, face.data(), face.size());  // quads and polygons split into triangles
    cur.skip_line();
  }
  return mesh;
}

}  // namespace skewframe
