// The files of a field run, as `skewframe field` writes them (README "Outputs"), but
// report.json (its timings and memory are the caller's): one call per dimension, into
// an existing folder. Throws OutputError when a file cannot be written.
#pragma once
#include <string>
#include <utility>
#include <vector>

#include "skewframe/field/pipeline_2d.h"
#include "skewframe/field/pipeline_3d.h"
#include "skewframe/io/vtk_encoding.h"

namespace skewframe {

struct FieldFileOptions {
  int png_px = 1600;                        // long side of field.png
  VtkEncoding vtk = VtkEncoding::Binary;    // .vtu / .vtp encoding
};

// 2D: field.vtu, frames.vtp, singularities.vtu, features.vtu, result.pvd, mesh.msh,
// field.msh, field.msh.opt, frames.pos, field.txt, field.png. Returns the names written,
// in that order.
std::vector<std::string> write_field_files_2d(const std::string& dir, const FieldResult2D& result,
                                              const FieldFileOptions& opt = {});
// 3D: the same with singular_edges.vtu in place of singularities.vtu.
std::vector<std::string> write_field_files_3d(const std::string& dir, const FieldResult3D& result,
                                              const FieldFileOptions& opt = {});

// A ParaView collection (.pvd) of the given (block name, file name) data sets, one part
// each, opened together as one multiblock data set.
void write_pvd(const std::string& path, const std::vector<std::pair<std::string, std::string>>& datasets);

}  // namespace skewframe
