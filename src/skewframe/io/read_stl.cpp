// STL reader, ASCII and binary. Binary: an 80-byte header, a little-endian uint32
// triangle count n, then n records of 50 bytes (normal, three vertices as float32, a
// uint16 attribute); a file of exactly 84 + 50 n bytes is binary, whatever its header
// says (binary headers often start with "solid" too). ASCII: `solid [name]`, then facets
// `facet normal nx ny nz / outer loop / vertex x y z (three times) / endloop /
// endfacet`, then `endsolid [name]`; several solids in one file are read one after the
// other. Facet normals are ignored (the orientation comes from the vertex order and is
// made consistent later, TriMesh2D). STL stores every triangle's corners separately:
// vertices at exactly the same position are welded into one (-0 and +0 alike), and a
// triangle that then repeats a vertex (a sliver of zero width) is dropped, counted in
// RawMesh::ignored_elements. Errors are one-line InputErrors naming the file (and the
// line, in ASCII). Hand-written on purpose, like the other text readers: it must never
// crash, hang or allocate more than the file size justifies.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>
#include <string>

#include "skewframe/core/errors.h"
#include "skewframe/io/read_mesh.h"

namespace skewframe {

namespace {

class Welder {
 public:
  explicit Welder(RawMesh& m) : m_(m) {}
  int id(double x, double y, double z) {
    const std::array<double, 3> key{x + 0.0, y + 0.0, z + 0.0};  // -0 -> +0
    auto [it, inserted] = ids_.try_emplace(key, static_cast<int>(m_.points.size()));
    if (inserted) m_.points.push_back({key[0], key[1], key[2]});
    return it->second;
  }
  void triangle(const Tri& t) {
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) { ++m_.ignored_elements; return; }
    m_.triangles.push_back(t);
  }

 private:
  RawMesh& m_;
  std::map<std::array<double, 3>, int> ids_;
};

bool is_binary(std::string_view data) {
  if (data.size() < 84) return false;
  std::uint32_t n = 0;
  std::memcpy(&n, data.data() + 80, 4);  // little-endian hosts (x86, arm64)
  return data.size() == 84 + 50ull * n;
}

RawMesh parse_binary(std::string_view data, const std::string& name) {
  RawMesh m;
  m.source = name;
  std::uint32_t n = 0;
  std::memcpy(&n, data.data() + 80, 4);
  Welder weld(m);
  for (std::uint32_t k = 0; k < n; ++k) {
    const char* rec = data.data() + 84 + 50ull * k;
    float v[12];
    std::memcpy(v, rec, sizeof v);
    Tri t;
    for (int c = 0; c < 3; ++c) {
      const float* p = v + 3 + 3 * c;
      if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2])) {
        throw InputError(name + ": binary STL: triangle " + std::to_string(k) + " has a non-finite coordinate");
      }
      t[c] = weld.id(p[0], p[1], p[2]);
    }
    weld.triangle(t);
  }
  return m;
}

RawMesh parse_ascii(std::string_view data, const std::string& name) {
  RawMesh m;
  m.source = name;
  Welder weld(m);
  detail::TextCursor cur(data, name, false);
  auto expect = [&](std::string_view word) {
    const std::string_view tok = cur.next(std::string(word).c_str());
    if (tok != word) cur.fail("expected '" + std::string(word) + "', found '" + detail::printable(tok) + "'");
  };
  while (!cur.at_end()) {
    expect("solid");
    cur.skip_line();  // the solid's name
    for (;;) {
      const std::string_view tok = cur.next("'facet' or 'endsolid'");
      if (tok == "endsolid") {
        cur.skip_line();
        break;
      }
      if (tok != "facet") cur.fail("expected 'facet' or 'endsolid', found '" + detail::printable(tok) + "'");
      expect("normal");
      for (int c = 0; c < 3; ++c) (void)cur.next_real("normal component");
      expect("outer");
      expect("loop");
      Tri t;
      for (int c = 0; c < 3; ++c) {
        const std::string_view v = cur.next("'vertex'");
        if (v != "vertex") {
          cur.fail(v == "endloop" ? "a facet with " + std::to_string(c) + " vertices (STL facets are triangles)"
                                  : "expected 'vertex', found '" + detail::printable(v) + "'");
        }
        const double x = cur.next_real("x"), y = cur.next_real("y"), z = cur.next_real("z");
        t[c] = weld.id(x, y, z);
      }
      const std::string_view end = cur.next("'endloop'");
      if (end == "vertex") cur.fail("a facet with more than 3 vertices (STL facets are triangles)");
      if (end != "endloop") cur.fail("expected 'endloop', found '" + detail::printable(end) + "'");
      expect("endfacet");
      weld.triangle(t);
    }
  }
  return m;
}

}  // namespace

RawMesh parse_stl(std::string_view data, const std::string& name) {
  if (is_binary(data)) return parse_binary(data, name);
  std::size_t i = 0;
  while (i < data.size() && static_cast<unsigned char>(data[i]) <= ' ') ++i;
  if (data.substr(i, 5) != "solid") {
    throw InputError(name + ": not an STL file (neither ASCII, starting with 'solid', nor binary, 84 + 50 x " +
                     "the triangle count bytes long: the file has " + std::to_string(data.size()) + " bytes)");
  }
  return parse_ascii(data, name);
}

}  // namespace skewframe
