// Mesh readers. Every reader returns a RawMesh and throws InputError with a one-line
// message "FILE: [line N: ]problem" on bad input; none of them modifies its input.
//  - .msh (gmsh 2.2 / 4.x, ASCII and binary) and .geo (meshed) go through the gmsh SDK;
//  - .mesh (MEDIT), .obj, .off, .vtk (legacy unstructured grid / polydata, ASCII and
//    binary) and .stl (ASCII and binary, vertices welded by position) are parsed here: the formats are small and these parsers report the line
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
  // Target edge length relative to the model's bounding box diagonal (used when size
  // is not set); <= 0: none. CAD files (.step .stp .brep .iges .igs) without either get
  // the default of default_cad_size (below).
  double size_relative = 0;
  // A .geo file meshed at its own sizes (neither size given) into fewer elements of the
  // meshed dimension than this is meshed again at the CAD default (default_cad_size),
  // and mesh_size_rule says so. The quad and hex commands set it: a mesh of a few dozen
  // triangles or tets has no room for the field's singularities. 0: never.
  int min_elements = 0;
};
// The min_elements of the quad and hex commands (and the Python quad()): the size
// warnings' threshold too (analysis/run_warnings.h).
constexpr int kMeshingMinElements = 1000;
// How mesh_size_rule begins for such a mesh (then the count, the threshold and the rule
// of the size used); analysis/run_warnings.h warns on it.
inline constexpr const char* kOwnSizesTooCoarse = "the .geo file's own sizes gave ";

// The default mesh size of a CAD model, from the model: 1/40 of its bounding box
// diagonal, refined so that its shortest curve gets at least two edges, then held
// within the element budget [kCadMinElements, kCadMaxElements] estimated from the
// model's volume (dim 3) or area (dim 2), and checked on the mesh itself: a mesh
// outside the budget by more than a quarter is made once more at the size its count
// calls for. `rule` says which of these decided.
constexpr int kCadMinElements = 5000, kCadMaxElements = 60000;
struct CadSize {
  double size = 0;
  std::string rule;
};
// From the model's measures (volume or area, bounding box diagonal, shortest curve
// length; <= 0 when unknown): the rule alone, so that it can be tested without gmsh.
CadSize default_cad_size(int dim, double measure, double diagonal, double shortest_curve);

// Sets ro.size or ro.size_relative from a size option's text: a positive length, or
// "P%" of the bounding box diagonal ("" leaves both). UsageError naming `option`.
void parse_mesh_size(const std::string& text, ReadOptions& ro, const std::string& option);

// Dispatches on the extension (case-insensitive). Unknown extension: InputError.
RawMesh read_mesh(const std::string& path, const ReadOptions& opt = {});

// Text/binary parsers on an in-memory buffer; `name` is used in error messages.
RawMesh parse_obj(std::string_view data, const std::string& name);
RawMesh parse_off(std::string_view data, const std::string& name);
RawMesh parse_medit(std::string_view data, const std::string& name);
RawMesh parse_vtk(std::string_view data, const std::string& name);
RawMesh parse_stl(std::string_view data, const std::string& name);  // read_stl.cpp

// gmsh SDK based.
RawMesh read_msh(const std::string& path);
RawMesh mesh_geo_file(const std::string& path, const ReadOptions& opt);
// Meshes .geo source text (written to a temporary file); for tests and generated domains.
RawMesh mesh_geo_source(const std::string& geo_source, const ReadOptions& opt,
                        const std::string& name = "<geo>");

// Throws InputError "FILE: problem" unless `path` names a readable, non-empty regular
// file; read_file_contents also returns its bytes.
void check_input_file(const std::string& path);
std::string read_file_contents(const std::string& path);

namespace detail {

// Token cursor shared by the hand-written parsers (implemented in read_mesh.cpp).
// Tokens are runs of non-blank bytes; with `hash_comments`, '#' starts a comment that
// runs to the end of the line. Every error is an InputError "NAME: line N: problem".
class TextCursor {
 public:
  TextCursor(std::string_view data, const std::string& name, bool hash_comments);
  // True when only blanks and comments are left.
  bool at_end();
  // Next token (InputError "unexpected end of file" if none); `what` names it in errors.
  std::string_view next(const char* what);
  // The next token without consuming it (empty at the end of the data).
  std::string_view peek();
  // Next token on the current line, false at the end of the line (not consumed).
  bool next_in_line(std::string_view& token);
  // Moves past the end of the current line.
  void skip_line();
  long long next_int(const char* what) { return to_int(next(what), what); }
  double next_real(const char* what) { return to_real(next(what), what); }
  // Number parsing with errors at the line of the last token; to_real rejects NaN / Inf.
  long long to_int(std::string_view token, const char* what) const;
  double to_real(std::string_view token, const char* what) const;
  // Throws unless `count` items of at least `min_bytes` each fit in what is left.
  void check_count(long long count, std::size_t min_bytes, const char* what);
  // Raw access for binary blocks; `take` throws if fewer than n bytes are left.
  std::string_view take(std::size_t n, const char* what);
  std::size_t remaining() const { return data_.size() - pos_; }
  int line() const { return token_line_; }
  const std::string& name() const { return name_; }
  [[noreturn]] void fail(const std::string& problem) const;
  [[noreturn]] void fail_at(int line, const std::string& problem) const;

 private:
  void skip_blanks(bool cross_lines);
  std::string_view data_;
  std::string name_;
  bool hash_comments_;
  std::size_t pos_ = 0;
  int line_ = 1;
  int token_line_ = 1;
};

// A token made safe to quote in a one-line message (control / non-ASCII bytes -> '?',
// shortened to 24 characters).
std::string printable(std::string_view token);

}  // namespace detail

}  // namespace skewframe
