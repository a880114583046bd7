// Test helper: reads the VTK XML files skewframe writes (.vtu, .vtp), in either
// encoding (text, or binary appended with zlib-compressed blocks and UInt64 headers),
// so that tests check the numbers whatever the encoding.
#pragma once
#include <string>
#include <vector>

namespace skewframe::test {

struct VtkArray {
  std::string section;  // PointData, CellData, Points, Cells, Lines, Verts
  std::string name, type, format;
  int components = 1;
  std::vector<double> values;
};

struct VtkFile {
  std::string xml;  // the XML text before the appended data (all of it for text files)
  std::vector<VtkArray> arrays;
  // The values of the first array named `name` (in `section` when given); empty if none.
  std::vector<double> operator()(const std::string& name, const std::string& section = "") const;
  const VtkArray* find(const std::string& name, const std::string& section = "") const;
};

// Parses `path`; a malformed file or block is a gtest failure (and empty arrays).
VtkFile read_vtk(const std::string& path);

}  // namespace skewframe::test
