// MEDIT / INRIA ASCII .mesh reader: MeshVersionFormatted, Dimension 2|3, Vertices
// (coordinates + ref), Edges (-> lines, ref -> line_tags), Triangles (ref ->
// triangle_tags), Quadrilaterals (each split into two triangles, add_face in
// raw_mesh.h), Tetrahedra, Corners (-> corners); Hexahedra, Prisms and Pyramids are
// counted in ignored_volumes; any other section (RequiredVertices, Ridges,
// Normals, ...) is skipped up to the next keyword; End stops. Indices are 1-based.
// Keywords are matched case-insensitively; '#' starts a comment.
// Hand-written on purpose: it reports the line of an error and is fuzzed, so it must
// never crash, hang or allocate more than the file size justifies.
#include <cctype>
#include <climits>
#include <string>

#include "skewframe/core/errors.h"
#include "skewframe/io/read_mesh.h"

namespace skewframe {

namespace {

using detail::TextCursor;

bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(a[i])) != std::tolower(static_cast<unsigned char>(b[i])))
      return false;
  return true;
}

bool is_numeric(std::string_view tok) {
  const char c = tok.empty() ? 'x' : tok[0];
  return (c >= '0' && c <= '9') || c == '-' || c == '+' || c == '.';
}

// Volume sections other than tetrahedra (not kept: ignored_volumes), with their vertex
// count per element.
int ignored_kind_size(std::string_view key) {
  if (iequals(key, "Hexahedra")) return 8;
  if (iequals(key, "Prisms")) return 6;
  if (iequals(key, "Pyramids")) return 5;
  return 0;
}

class MeditReader {
 public:
  MeditReader(std::string_view data, const std::string& name) : cur_(data, name, true) {
    mesh_.source = name;
  }

  RawMesh run() {
    while (!cur_.at_end()) {
      const std::string_view key = cur_.next("keyword");
      if (iequals(key, "End")) break;
      section(key);
    }
    if (dim_ == 0) cur_.fail("missing Dimension");
    return std::move(mesh_);
  }

 private:
  void section(std::string_view key) {
    if (iequals(key, "MeshVersionFormatted")) {
      const long long v = cur_.next_int("format version");
      if (v < 1 || v > 4) cur_.fail("unsupported MeshVersionFormatted " + std::to_string(v));
    } else if (iequals(key, "Dimension")) {
      const long long d = cur_.next_int("dimension");
      if (d != 2 && d != 3) cur_.fail("Dimension must be 2 or 3, got " + std::to_string(d));
      dim_ = static_cast<int>(d);
    } else if (iequals(key, "Vertices")) {
      if (dim_ == 0) cur_.fail("Vertices before Dimension");
      const long long n = count("vertices", 2 * (dim_ + 1));
      mesh_.points.reserve(mesh_.points.size() + static_cast<std::size_t>(n));
      for (long long i = 0; i < n; ++i) {
        Vec3 p(0, 0, 0);
        for (int k = 0; k < dim_; ++k) p[k] = cur_.next_real("vertex coordinate");
        cur_.next_int("vertex reference");
        mesh_.points.push_back(p);
      }
    } else if (iequals(key, "Edges")) {
      const long long n = count("edges", 6);
      for (long long i = 0; i < n; ++i) {
        mesh_.lines.push_back({vertex(), vertex()});
        mesh_.line_tags.push_back(ref());
      }
    } else if (iequals(key, "Triangles")) {
      const long long n = count("triangles", 8);
      for (long long i = 0; i < n; ++i) {
        mesh_.triangles.push_back({vertex(), vertex(), vertex()});
        mesh_.triangle_tags.push_back(ref());
      }
    } else if (iequals(key, "Quadrilaterals")) {
      const long long n = count("quadrilaterals", 10);
      for (long long i = 0; i < n; ++i) {
        const int q[4] = {vertex(), vertex(), vertex(), vertex()};
        add_face(mesh_, q, 4, true, ref());  // split into two triangles
      }
    } else if (iequals(key, "Tetrahedra")) {
      const long long n = count("tetrahedra", 10);
      for (long long i = 0; i < n; ++i) {
        mesh_.tets.push_back({vertex(), vertex(), vertex(), vertex()});
        ref();
      }
    } else if (iequals(key, "Corners")) {
      const long long n = count("corners", 2);
      for (long long i = 0; i < n; ++i) mesh_.corners.push_back(vertex());
    } else if (const int nodes = ignored_kind_size(key); nodes > 0) {
      const long long n = count("elements", 2 * (nodes + 1));
      for (long long i = 0; i < n * (nodes + 1); ++i) cur_.next_int("element entry");
      mesh_.ignored_volumes += static_cast<std::size_t>(n);
    } else if (!is_numeric(key)) {
      skip_numbers();  // a section we do not use
    } else {
      cur_.fail("expected a keyword, got '" + detail::printable(key) + "'");
    }
  }

  long long count(const char* what, std::size_t min_bytes) {
    const long long n = cur_.next_int("element count");
    cur_.check_count(n, min_bytes, what);
    return n;
  }

  int vertex() {
    const long long v = cur_.next_int("vertex index");
    const auto nv = static_cast<long long>(mesh_.points.size());
    if (v < 1 || v > nv)
      cur_.fail("vertex index " + std::to_string(v) + " out of range (1.." + std::to_string(nv) + ")");
    return static_cast<int>(v - 1);
  }

  int ref() {
    const long long r = cur_.next_int("reference");
    if (r < INT_MIN || r > INT_MAX) cur_.fail("reference " + std::to_string(r) + " out of range");
    return static_cast<int>(r);
  }

  void skip_numbers() {
    while (!cur_.at_end() && is_numeric(cur_.peek())) cur_.next("section data");
  }

  TextCursor cur_;
  RawMesh mesh_;
  int dim_ = 0;
};

}  // namespace

RawMesh parse_medit(std::string_view data, const std::string& name) {
  if (data.empty()) throw InputError(name + ": file is empty");
  return MeditReader(data, name).run();
}

}  // namespace skewframe
