// Internal: the gmsh .msh (4.1, ASCII) field writer shared by the 2D and 3D writers.
// One discrete entity of dimension `dim` carrying all nodes and elements of one gmsh
// element type, then one ElementData view per entry of `views`, in order (no
// $InterpolationScheme: the data are constant per element). The mesh is written in a
// GmshSession on a temporary model; models, views and the options touched are restored
// afterwards. Throws OutputError when the file cannot be written or gmsh fails.
#pragma once
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace skewframe::detail {

struct MshElementView {
  std::string name;
  int components = 1;
  std::function<std::vector<double>(int)> value_of;  // element index (0-based) -> values
};

struct MshField {
  int dim = 2;                              // 2: a surface, 3: a volume
  int element_type = 2;                     // gmsh element type: 2 triangle, 4 tetrahedron
  std::vector<double> coords;               // x y z per node; node tags are 1, 2, ...
  std::vector<std::size_t> element_nodes;   // 1-based node tags, element after element
  int num_elements = 0;                     // element tags are 1, 2, ...
  std::vector<MshElementView> views;
};

void write_field_msh(const std::string& path, const MshField& field);

}  // namespace skewframe::detail
