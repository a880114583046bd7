// Legacy VTK reader (ASCII and big-endian BINARY), DATASET UNSTRUCTURED_GRID (POINTS,
// CELLS, CELL_TYPES) and POLYDATA (POINTS, VERTICES, LINES, POLYGONS, TRIANGLE_STRIPS).
// Cells are stored in the classic "n i1 .. in" layout or in the VTK 5.1 OFFSETS /
// CONNECTIVITY layout. Cell types: 1 vertex and 2 poly-vertex -> corners, 3 line and
// 4 poly-line -> lines, 5 triangle, 10 tetra (and their quadratic kinds by their
// corners); quads, pixels and polygons split into triangles (add_face, raw_mesh.h),
// triangle strips (6, and POLYDATA's TRIANGLE_STRIPS) into their triangles;
// other volume cells counted in ignored_volumes, other kinds as ignored (add_cell).
// FIELD and METADATA blocks are skipped; POINT_DATA / CELL_DATA end the reading.
// Hand-written on purpose: it reports the line of an error and is fuzzed, so it must
// never crash, hang or allocate more than the file size justifies.
#include <bit>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <string>

#include "skewframe/core/errors.h"
#include "skewframe/io/read_mesh.h"

namespace skewframe {

namespace {

using detail::TextCursor;

std::string upper(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return out;
}

std::uint64_t big_endian(const char* p, int width) {
  std::uint64_t v = 0;
  for (int i = 0; i < width; ++i) v = (v << 8) | static_cast<unsigned char>(p[i]);
  return v;
}

// Bytes per value of a VTK data type name in binary files (0: unsupported).
int type_width(std::string_view type) {
  const std::string t = upper(type);
  if (t == "UNSIGNED_CHAR" || t == "CHAR") return 1;
  if (t == "UNSIGNED_SHORT" || t == "SHORT") return 2;
  if (t == "UNSIGNED_INT" || t == "INT" || t == "FLOAT" || t == "VTKTYPEINT32") return 4;
  if (t == "UNSIGNED_LONG" || t == "LONG" || t == "DOUBLE" || t == "VTKTYPEINT64" ||
      t == "VTKTYPEUINT64")
    return 8;
  return 0;
}

// Cells as offsets into a connectivity array (both layouts end up like this).
struct CellBlock {
  std::vector<std::size_t> offsets{0};
  std::vector<int> conn;
  std::size_t size() const { return offsets.size() - 1; }
  std::size_t count(std::size_t c) const { return offsets[c + 1] - offsets[c]; }
  const int* nodes(std::size_t c) const { return conn.data() + offsets[c]; }
};

class VtkReader {
 public:
  VtkReader(std::string_view data, const std::string& name) : cur_(data, name, false) {
    mesh_.source = name;
  }

  RawMesh run() {
    header();
    while (!cur_.at_end()) {
      const std::string key = upper(cur_.next("section keyword"));
      if (key == "POINT_DATA" || key == "CELL_DATA") break;  // attributes: not needed
      if (key == "POINTS") points();
      else if (key == "CELLS" && grid_) cells_ = cell_block("CELLS");
      else if (key == "CELL_TYPES" && grid_) cell_types();
      else if (!grid_ && (key == "VERTICES" || key == "LINES" || key == "POLYGONS" ||
                          key == "TRIANGLE_STRIPS"))
        poly_section(key, cell_block(key.c_str()));
      else if (key == "FIELD") field();
      else if (key == "METADATA") metadata();
      else cur_.fail("unexpected keyword '" + detail::printable(key) + "'");
    }
    if (grid_ && cells_.size() > 0 && !typed_) cur_.fail("CELLS without CELL_TYPES");
    return std::move(mesh_);
  }

 private:
  void expect(std::string_view want, bool in_header = false) {
    const std::string_view tok = cur_.next(std::string(want).c_str());
    if (upper(tok) != upper(want))
      cur_.fail(std::string(in_header ? "not a legacy VTK file: " : "") + "expected '" + std::string(want) +
                "', got '" + detail::printable(tok) + "'");
  }

  void header() {
    for (const char* w : {"#", "vtk", "DataFile", "Version"}) expect(w, true);
    cur_.skip_line();
    cur_.skip_line();  // title
    const std::string format = upper(cur_.next("ASCII or BINARY"));
    if (format != "ASCII" && format != "BINARY")
      cur_.fail("expected ASCII or BINARY, got '" + detail::printable(format) + "'");
    binary_ = format == "BINARY";
    expect("DATASET", true);
    const std::string kind = upper(cur_.next("dataset type"));
    if (kind != "UNSTRUCTURED_GRID" && kind != "POLYDATA")
      cur_.fail("unsupported DATASET '" + detail::printable(kind) +
                "' (expected UNSTRUCTURED_GRID or POLYDATA)");
    grid_ = kind == "UNSTRUCTURED_GRID";
  }

  // Count on a section line, checked against what is left of the file.
  std::size_t count(const char* what, std::size_t ascii_bytes, std::size_t binary_bytes) {
    const long long n = cur_.next_int(what);
    cur_.check_count(n, binary_ ? binary_bytes : ascii_bytes, what);
    return static_cast<std::size_t>(n);
  }

  // Integer values (ASCII tokens, or big-endian signed integers of `width` bytes).
  long long integer(int width, std::string_view& block, const char* what) {
    if (!binary_) return cur_.next_int(what);
    const std::uint64_t u = big_endian(block.data(), width);
    block.remove_prefix(width);
    if (width == 4) return static_cast<std::int32_t>(static_cast<std::uint32_t>(u));
    return static_cast<std::int64_t>(u);
  }

  std::string_view binary_block(std::size_t bytes, const char* what) {
    if (!binary_) return {};
    cur_.skip_line();  // the data starts after the section line
    return cur_.take(bytes, what);
  }

  void points() {
    const std::size_t n = count("points", 6, 12);
    const std::string_view type = cur_.next("point data type");
    const int width = type_width(type);
    if (binary_ && width != 4 && width != 8)
      cur_.fail("unsupported binary POINTS type '" + detail::printable(type) + "' (float or double)");
    const int line = cur_.line();
    std::string_view block = binary_block(3 * n * width, "POINTS");
    mesh_.points.reserve(n);
    for (std::size_t i = 0; i < n; ++i) {
      Vec3 p;
      for (int k = 0; k < 3; ++k) {
        if (!binary_) {
          p[k] = cur_.next_real("point coordinate");
          continue;
        }
        const std::uint64_t u = big_endian(block.data(), width);
        block.remove_prefix(width);
        p[k] = width == 4 ? std::bit_cast<float>(static_cast<std::uint32_t>(u)) : std::bit_cast<double>(u);
        if (!std::isfinite(p[k]))
          cur_.fail_at(line, "non-finite coordinate (NaN or Inf) at point " + std::to_string(i));
      }
      mesh_.points.push_back(p);
    }
  }

  int point_index(long long v, int line) {
    const auto n = static_cast<long long>(mesh_.points.size());
    if (v < 0 || v >= n)
      cur_.fail_at(line, "point index " + std::to_string(v) + " out of range (0.." +
                             std::to_string(n - 1) + ")");
    return static_cast<int>(v);
  }

  // "KEY n size" followed by either "n_i i1 .. i_n" records or OFFSETS / CONNECTIVITY.
  CellBlock cell_block(const char* key) {
    const int line = cur_.line();
    const long long n = cur_.next_int("cell count");
    const std::size_t size = count("cell entries", 2, 4);
    if (n < 0) cur_.fail_at(line, "negative cell count " + std::to_string(n));
    if (upper(cur_.peek()) == "OFFSETS") return offsets_block(key, n, size, line);
    if (static_cast<std::size_t>(n) > size)
      cur_.fail_at(line, std::string(key) + ": more cells than entries");
    CellBlock cells;
    std::string_view block = binary_block(size * 4, key);
    std::size_t read = 0;
    for (long long c = 0; c < n; ++c) {
      if (read >= size)  // no entry left for this cell's point count
        cur_.fail_at(line, std::string(key) + ": " + std::to_string(n) + " cells do not fit in " +
                               std::to_string(size) + " entries (cell " + std::to_string(c) + " has none)");
      const long long m = integer(4, block, "cell point count");
      const int mline = binary_ ? line : cur_.line();
      if (m < 0 || static_cast<std::size_t>(m) >= size - read)
        cur_.fail_at(mline, std::string(key) + ": cell " + std::to_string(c) + " has a bad point count " +
                                std::to_string(m) + " (entries do not add up to " + std::to_string(size) + ")");
      for (long long k = 0; k < m; ++k)
        cells.conn.push_back(point_index(integer(4, block, "point index"), binary_ ? line : cur_.line()));
      read += 1 + static_cast<std::size_t>(m);
      cells.offsets.push_back(cells.conn.size());
    }
    if (read != size)
      cur_.fail_at(line, std::string(key) + ": " + std::to_string(size) + " entries declared, " +
                             std::to_string(read) + " used");
    return cells;
  }

  // VTK 5.1 layout: the section line gave the number of offsets (cells + 1) and of
  // connectivity entries.
  CellBlock offsets_block(const char* key, long long n_off, std::size_t n_conn, int line) {
    cur_.next("OFFSETS");
    const int width = array_type("OFFSETS");
    cur_.check_count(n_off, binary_ ? width : 2, "offsets");
    std::string_view block = binary_block(static_cast<std::size_t>(n_off) * width, "OFFSETS");
    std::vector<long long> offsets;
    offsets.reserve(static_cast<std::size_t>(n_off));
    for (long long i = 0; i < n_off; ++i) offsets.push_back(integer(width, block, "offset"));
    expect("CONNECTIVITY");
    const int cwidth = array_type("CONNECTIVITY");
    cur_.check_count(static_cast<long long>(n_conn), binary_ ? cwidth : 2, "connectivity entries");
    block = binary_block(n_conn * cwidth, "CONNECTIVITY");
    CellBlock cells;
    cells.conn.reserve(n_conn);
    for (std::size_t i = 0; i < n_conn; ++i)
      cells.conn.push_back(point_index(integer(cwidth, block, "point index"), binary_ ? line : cur_.line()));
    if (offsets.empty() && n_conn == 0) return cells;
    if (offsets.empty() || offsets.front() != 0 || offsets.back() != static_cast<long long>(n_conn))
      cur_.fail_at(line, std::string(key) + ": OFFSETS must start at 0 and end at the connectivity size");
    for (std::size_t i = 1; i < offsets.size(); ++i) {
      if (offsets[i] < offsets[i - 1]) cur_.fail_at(line, std::string(key) + ": decreasing OFFSETS");
      cells.offsets.push_back(static_cast<std::size_t>(offsets[i]));
    }
    return cells;
  }

  int array_type(const char* what) {
    const std::string_view type = cur_.next("array type");
    const int width = type_width(type);
    if (width != 4 && width != 8)
      cur_.fail(std::string(what) + ": unsupported integer type '" + detail::printable(type) + "'");
    return width;
  }

  void cell_types() {
    const int line = cur_.line();
    const std::size_t n = count("cell types", 2, 4);
    if (n != cells_.size())
      cur_.fail_at(line, "CELL_TYPES count " + std::to_string(n) + " differs from the CELLS count " +
                             std::to_string(cells_.size()));
    std::string_view block = binary_block(n * 4, "CELL_TYPES");
    for (std::size_t c = 0; c < n; ++c) {
      const long long type = integer(4, block, "cell type");
      add_cell(type, c, binary_ ? line : cur_.line());
    }
    typed_ = true;
  }

  // VTK cell types: 1/2 vertex / poly-vertex, 3/4 line / poly-line, 5 triangle, 6 strip, 7 polygon,
  // 8 pixel, 9 quad, 10 tetrahedron; the quadratic 22 triangle, 23 quad, 24 tetrahedron
  // and 28 biquadratic quad by their corner points (listed first); the volume cells 11
  // voxel, 12 hexahedron, 13 wedge, 14 pyramid, 15 / 16 pentagonal / hexagonal prism, 25
  // / 29 quadratic / triquadratic hexahedron, 26 quadratic wedge, 27 quadratic pyramid,
  // 32 / 33 biquadratic wedges, 42 polyhedron are counted in ignored_volumes.
  static bool is_volume_cell(long long type) {
    switch (type) {
      case 11: case 12: case 13: case 14: case 15: case 16: case 25: case 26: case 27: case 29: case 32: case 33: case 42:
        return true;
      default:
        return false;
    }
  }

  void add_cell(long long type, std::size_t c, int line) {
    const std::size_t m = cells_.count(c);
    const int* v = cells_.nodes(c);
    const int expected = type == 1 ? 1 : type == 3 ? 2 : type == 5 ? 3 : type == 10 ? 4 : type == 8 || type == 9 ? 4
                         : type == 22 ? 6 : type == 23 ? 8 : type == 24 ? 10 : type == 28 ? 9 : 0;
    if (expected > 0 && m != static_cast<std::size_t>(expected))
      cur_.fail_at(line, "cell " + std::to_string(c) + " of type " + std::to_string(type) + " has " +
                             std::to_string(m) + " points, expected " + std::to_string(expected));
    if (type == 1 || type == 2) mesh_.corners.insert(mesh_.corners.end(), v, v + m);
    else if (type == 3 || type == 4) add_polyline(v, m);
    else if (type == 5 || type == 22) mesh_.triangles.push_back({v[0], v[1], v[2]});
    else if (type == 10 || type == 24) mesh_.tets.push_back({v[0], v[1], v[2], v[3]});
    else if (type == 7) add_face(mesh_, v, m);
    else if (type == 6) add_strip(v, m);
    else if (type == 9 || type == 23 || type == 28) add_face(mesh_, v, 4);
    else if (type == 8) { const int q[4] = {v[0], v[1], v[3], v[2]}; add_face(mesh_, q, 4); }  // pixel: 0 1 3 2 around
    else if (is_volume_cell(type)) ++mesh_.ignored_volumes;
    else ++mesh_.ignored_elements;
  }

  // A triangle strip of m points: triangles (k, k+1, k+2), every second one turned to
  // keep the strip's orientation; triangles that repeat a point (a strip's restarts)
  // are left out. Counted with the split polygons when it makes more than one triangle.
  void add_strip(const int* v, std::size_t m) {
    if (m < 3) {
      ++mesh_.ignored_elements;
      return;
    }
    for (std::size_t k = 0; k + 2 < m; ++k) {
      const int a = v[k % 2 ? k + 1 : k], b = v[k % 2 ? k : k + 1], c = v[k + 2];
      if (a != b && b != c && a != c) mesh_.triangles.push_back({a, b, c});
    }
    if (m > 3) ++mesh_.split_polygons;
  }

  void add_polyline(const int* v, std::size_t m) {
    if (m < 2) ++mesh_.ignored_elements;
    for (std::size_t k = 0; k + 1 < m; ++k) mesh_.lines.push_back({v[k], v[k + 1]});
  }

  void poly_section(const std::string& key, const CellBlock& cells) {
    for (std::size_t c = 0; c < cells.size(); ++c) {
      const int* v = cells.nodes(c);
      const std::size_t m = cells.count(c);
      if (key == "VERTICES") mesh_.corners.insert(mesh_.corners.end(), v, v + m);
      else if (key == "LINES") add_polyline(v, m);
      else if (key == "POLYGONS") add_face(mesh_, v, m);  // quads and polygons split into triangles
      else if (key == "TRIANGLE_STRIPS") add_strip(v, m);
      else ++mesh_.ignored_elements;
    }
  }

  // FIELD name n, then n arrays "name components tuples type" + values.
  void field() {
    cur_.next("field name");
    const std::size_t arrays = count("field arrays", 8, 8);
    for (std::size_t a = 0; a < arrays; ++a) {
      cur_.next("array name");
      const std::size_t comps = count("array components", 1, 1);
      const std::size_t tuples = count("array tuples", 1, 1);
      const std::string_view type = cur_.next("array type");
      const int width = type_width(type);
      if (comps > 0 && tuples > cur_.remaining() / comps) cur_.fail("array larger than the file (truncated file?)");
      const std::size_t values = comps * tuples;
      if (binary_) {
        if (width == 0) cur_.fail("unsupported FIELD array type '" + detail::printable(type) + "'");
        cur_.check_count(static_cast<long long>(values), width, "array values");
        binary_block(values * width, "FIELD array");
      } else {
        cur_.check_count(static_cast<long long>(values), 2, "array values");
        for (std::size_t i = 0; i < values; ++i) cur_.next("array value");
      }
    }
  }

  // METADATA ... ends at the first blank line.
  void metadata() {
    cur_.skip_line();
    std::string_view tok;
    while (cur_.next_in_line(tok)) cur_.skip_line();
  }

  TextCursor cur_;
  RawMesh mesh_;
  bool binary_ = false;
  bool grid_ = true;
  bool typed_ = false;
  CellBlock cells_;
};

}  // namespace

RawMesh parse_vtk(std::string_view data, const std::string& name) {
  if (data.empty()) throw InputError(name + ": file is empty");
  return VtkReader(data, name).run();
}

}  // namespace skewframe
