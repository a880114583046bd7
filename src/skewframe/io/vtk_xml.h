// Internal: a small VTK XML writer shared by the .vtu / .vtp writers (2D and 3D fields,
// singularities, features, frames, quads). A document is one Piece of an
// UnstructuredGrid or a PolyData, made of sections (PointData, CellData, Points, Cells,
// Lines, Verts) of DataArrays; write() stores it as text or as zlib-compressed binary
// appended data (VtkEncoding). Throws OutputError when the file cannot be written.
#pragma once
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "skewframe/core/types.h"
#include "skewframe/io/vtk_encoding.h"

namespace skewframe::vtk {

inline constexpr int kVertex = 1;
inline constexpr int kLine = 3;
inline constexpr int kTriangle = 5;
inline constexpr int kQuad = 9;
inline constexpr int kTetra = 10;

enum class Type { Float64, Int64, Int32, UInt8 };

struct DataArray {
  std::string name;  // empty: no Name attribute
  Type type = Type::Float64;
  int components = 1;
  std::vector<double> reals;       // Float64 values
  std::vector<std::int64_t> ints;  // values of the integer types
  std::size_t size() const { return type == Type::Float64 ? reals.size() : ints.size(); }
};

struct Section {
  std::string tag;         // PointData, CellData, Points, Cells, Lines, Verts
  std::string attributes;  // e.g. Scalars="index" (may be empty)
  std::vector<DataArray> arrays;
};

class Document {
 public:
  // `kind`: "UnstructuredGrid" or "PolyData"; `piece`: the Piece's attributes in order,
  // e.g. {{"NumberOfPoints", 4}, {"NumberOfCells", 2}}.
  Document(std::string kind, std::vector<std::pair<std::string, long long>> piece);
  // Starts a section; the arrays added next go into it.
  Document& section(const std::string& tag, const std::string& attributes = "");
  Document& add(DataArray array);
  void write(const std::string& path, VtkEncoding encoding) const;

 private:
  std::string kind_;
  std::vector<std::pair<std::string, long long>> piece_;
  std::vector<Section> sections_;
};

// One value per item: value_of(i) for i in [0, n).
template <class ValueOf>
DataArray scalars(Type type, const char* name, int n, ValueOf value_of) {
  DataArray a{name ? name : "", type, 1, {}, {}};
  if (type == Type::Float64) {
    a.reals.reserve(n);
    for (int i = 0; i < n; ++i) a.reals.push_back(static_cast<double>(value_of(i)));
  } else {
    a.ints.reserve(n);
    for (int i = 0; i < n; ++i) a.ints.push_back(static_cast<std::int64_t>(value_of(i)));
  }
  return a;
}

// A 3-component Float64 array: vec_of(i) (a Vec3) for i in [0, n).
template <class VecOf>
DataArray vectors(const char* name, int n, VecOf vec_of) {
  DataArray a{name, Type::Float64, 3, {}, {}};
  a.reals.reserve(3 * static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const Vec3 v = vec_of(i);
    a.reals.insert(a.reals.end(), {v.x(), v.y(), v.z()});
  }
  return a;
}

// The connectivity and offsets arrays of `cells` cells, cell c having size_of(c)
// vertices vertex_of(c, 0..size-1); into the current section (Cells, Lines, Verts).
template <class SizeOf, class VertexOf>
void add_connectivity(Document& doc, int cells, SizeOf size_of, VertexOf vertex_of) {
  DataArray conn{"connectivity", Type::Int64, 1, {}, {}}, offsets{"offsets", Type::Int64, 1, {}, {}};
  offsets.ints.reserve(cells);
  std::int64_t offset = 0;
  for (int c = 0; c < cells; ++c) {
    const int n = size_of(c);
    for (int k = 0; k < n; ++k) conn.ints.push_back(vertex_of(c, k));
    offsets.ints.push_back(offset += n);
  }
  doc.add(std::move(conn));
  doc.add(std::move(offsets));
}

// The Cells section of an unstructured grid: connectivity, offsets and VTK types.
template <class SizeOf, class TypeOf, class VertexOf>
void add_cells(Document& doc, int cells, SizeOf size_of, TypeOf type_of, VertexOf vertex_of) {
  doc.section("Cells");
  add_connectivity(doc, cells, size_of, vertex_of);
  doc.add(scalars(Type::UInt8, "types", cells, type_of));
}

// `cells` cells of `n` vertices each, all of VTK type `vtk_type`.
template <class VertexOf>
void add_cells(Document& doc, int cells, int n, int vtk_type, VertexOf vertex_of) {
  add_cells(doc, cells, [n](int) { return n; }, [vtk_type](int) { return vtk_type; }, vertex_of);
}

// The Points section: point_of(i) (a Vec3) for i in [0, n).
template <class PointOf>
void add_points(Document& doc, int n, PointOf point_of) {
  doc.section("Points");
  doc.add(vectors("Points", n, point_of));
}

}  // namespace skewframe::vtk
