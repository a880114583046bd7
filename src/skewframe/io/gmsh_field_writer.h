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

// The frames for gmsh: a list-based view "frames" (`View "frames" { SL(...){d, d}; }`)
// with one line segment per direction of each facet, through its centroid (both signs),
// valued by the direction index d (0 u, 1 v, 2 w); and the option file that gmsh merges
// after opening `msh_name` (it reads MSH_NAME.opt by itself): it hides the
// `vector_views` vector views of the .msh (the first ones; one-sided arrows), merges
// the frames file and sets its display. `segments`: per line, the two ends and d.
struct FrameSegment {
  double a[3], b[3];
  int direction;
};
void write_frames_pos(const std::string& path, const std::vector<FrameSegment>& segments);
void write_frames_opt(const std::string& path, int msh_views, int vector_views, int directions,
                      const std::string& pos_name);

}  // namespace skewframe::detail
