// Internal helpers shared by the VTK XML UnstructuredGrid writers (2D and 3D): the file
// header and footer, DataArray tags, 3-vectors, and the Cells section (connectivity,
// offsets, types) for cells of a fixed or a varying number of vertices. ASCII only; the
// caller sets the stream's precision.
#pragma once
#include <ostream>

#include "skewframe/core/types.h"

namespace skewframe::vtu {

inline constexpr int kVertex = 1;
inline constexpr int kLine = 3;
inline constexpr int kTriangle = 5;
inline constexpr int kTetra = 10;

inline void write_header(std::ostream& out, int points, int cells) {
  out << "<?xml version=\"1.0\"?>\n"
      << "<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
      << "  <UnstructuredGrid>\n"
      << "    <Piece NumberOfPoints=\"" << points << "\" NumberOfCells=\"" << cells << "\">\n";
}

inline void write_footer(std::ostream& out) {
  out << "    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n";
}

// `name` may be null (no Name attribute); NumberOfComponents is written when > 1.
inline void open_array(std::ostream& out, const char* type, const char* name, int components) {
  out << "        <DataArray type=\"" << type << "\"";
  if (name) out << " Name=\"" << name << "\"";
  if (components > 1) out << " NumberOfComponents=\"" << components << "\"";
  out << " format=\"ascii\">\n";
}

inline void close_array(std::ostream& out) { out << "        </DataArray>\n"; }

inline void write_vec3(std::ostream& out, const Vec3& p) {
  out << "          " << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
}

// A whole one-value-per-item DataArray: `value_of(i)` for i in [0, n).
template <class ValueOf>
void write_scalars(std::ostream& out, const char* type, const char* name, int n,
                   ValueOf value_of) {
  open_array(out, type, name, 1);
  for (int i = 0; i < n; ++i) out << "          " << value_of(i) << '\n';
  close_array(out);
}

// A whole 3-component Float64 DataArray: `vec_of(i)` for i in [0, n).
template <class VecOf>
void write_vectors(std::ostream& out, const char* name, int n, VecOf vec_of) {
  open_array(out, "Float64", name, 3);
  for (int i = 0; i < n; ++i) write_vec3(out, vec_of(i));
  close_array(out);
}

// The Cells section for cells of varying size: cell c has size_of(c) vertices
// vertex_of(c, 0..size-1) and VTK type type_of(c).
template <class SizeOf, class TypeOf, class VertexOf>
void write_cells(std::ostream& out, int cells, SizeOf size_of, TypeOf type_of,
                 VertexOf vertex_of) {
  out << "      <Cells>\n";
  open_array(out, "Int64", "connectivity", 1);
  for (int c = 0; c < cells; ++c) {
    out << "         ";
    for (int k = 0, n = size_of(c); k < n; ++k) out << ' ' << vertex_of(c, k);
    out << '\n';
  }
  close_array(out);
  open_array(out, "Int64", "offsets", 1);
  long long offset = 0;
  for (int c = 0; c < cells; ++c) out << "          " << (offset += size_of(c)) << '\n';
  close_array(out);
  open_array(out, "UInt8", "types", 1);
  for (int c = 0; c < cells; ++c) out << "          " << type_of(c) << '\n';
  close_array(out);
  out << "      </Cells>\n";
}

// The Cells section for `cells` cells of `n` vertices each, all of VTK type `vtk_type`.
template <class VertexOf>
void write_cells(std::ostream& out, int cells, int n, int vtk_type, VertexOf vertex_of) {
  write_cells(
      out, cells, [n](int) { return n; }, [vtk_type](int) { return vtk_type; }, vertex_of);
}

}  // namespace skewframe::vtu
