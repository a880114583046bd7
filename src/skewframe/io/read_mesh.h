// Mesh readers. Every reader returns a RawMesh and throws InputError with a one-line
// message "FILE: [line N: ]problem" on bad input; none of them modifies its input.
//  - .msh (gmsh 2.2 / 4.x, ASCII and binary) and .geo (meshed) go through the gmsh SDK;
//  - .mesh (MEDIT), .obj, .off and .vtk (legacy unstructured grid / polydata, ASCII and
//    binary) are parsed here: the formats are small and these parsers report the line
//    of an error, which the SDK readers do not (hand-written on purpose).
#pragma once
#include <string>
#include <string_view>

#include "skewframe/mesh/raw_mesh.h"

namespace skewframe {

struct ReadOptions {
  // Target edge length for meshing CAD / .geo input; <= 0 keeps the file's own sizes
  // (or gmsh's default).
  double size = 0;
  // Dimension to mesh .geo input in (2 or 3).
  int dim = 2;
};

// Dispatches on the extension (case-insensitive). Unknown extension: InputError.
RawMesh read_mesh(const std::string& path, const ReadOptions& opt = {});

// Text/binary parsers on an in-memory buffer; `name` is used in error messages.
RawMesh parse_obj(std::string_view data, const std::string& name);
RawMesh parse_off(std::string_view data, const std::string& name);
RawMesh parse_medit(std::string_view data, const std::string& name);
RawMesh parse_vtk(std::string_view data, const std::string& name);

// gmsh SDK based.
RawMesh read_msh(const std::string& path);
RawMesh mesh_geo_file(const std::string& path, const ReadOptions& opt);
// Meshes .geo source text (written to a temporary file); for tests and generated domains.
RawMesh mesh_geo_source(const std::string& geo_source, const ReadOptions& opt,
                        const std::string& name = "<geo>");

}  // namespace skewframe
