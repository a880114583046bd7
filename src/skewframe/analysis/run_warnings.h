// The warnings a field run deserves (report.json "warnings", printed on stderr by the
// command): meshes too coarse or too large, degenerate frames, stops before a
// stationarity test held, boundary alignment replaced by user constraints, boundary
// directions a facet could not hold. Shared by the command and the Python module, so
// that both report the same texts.
#pragma once
#include <string>
#include <vector>

#include "skewframe/field/mbo.h"
#include "skewframe/field/pipeline_2d.h"
#include "skewframe/field/pipeline_3d.h"
#include "skewframe/mesh/raw_mesh.h"

namespace skewframe {

// What reading the mesh changed or left out (RawMesh): faces of more than 3 corners
// split into triangles (dim 2: the field lives on the triangles), elements of kinds not
// read, and a model meshed again at a finer size (remesh_warnings, from its mesh_size
// and mesh_size_rule). `input` names the file.
std::vector<std::string> input_warnings(const std::string& input, const RawMesh& raw, int dim);

// Under 1,000 or over 200,000 facets (dim 2: triangles, 3: tetrahedra).
std::vector<std::string> size_warnings(int dim, long facets);

// A .geo file meshed again because its own sizes gave too few elements
// (ReadOptions::min_elements; its mesh_size_rule starts with "the .geo file's own sizes
// gave"): one warning naming the input and the size used; none otherwise.
std::vector<std::string> remesh_warnings(const std::string& input, double mesh_size, const std::string& rule);

// From a finished run; `input` names the file in the constraint warnings. The stop
// reason warnings depend on the solver that ran and the iteration cap in effect.
std::vector<std::string> result_warnings_2d(const FieldResult2D& R, const std::string& input, MboSolver solver,
                                            int max_iterations);
std::vector<std::string> result_warnings_3d(const FieldResult3D& R, const std::string& input, MboSolver solver,
                                            int max_iterations);

}  // namespace skewframe
