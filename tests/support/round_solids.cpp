// Round 3D test solids: OpenCASCADE .geo text meshed into tets with mesh_geo_source.
#include "support/round_solids.h"

#include <charconv>
#include <string>

#include "skewframe/io/read_mesh.h"

namespace skewframe::test {

namespace {

std::string num(double v) {
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

std::string cylinder_geo(int tag, double r, double height) {
  return "Cylinder(" + std::to_string(tag) + ") = {0, 0, 0, 0, 0, " + num(height) + ", " + num(r) + "};\n";
}

}  // namespace

RawMesh cylinder(double r, double height, double h) {
  const std::string geo = "SetFactory(\"OpenCASCADE\");\n" + cylinder_geo(1, r, height);
  return mesh_geo_source(geo, ReadOptions{h, 3}, "cylinder");
}

RawMesh tube(double r_in, double r_out, double height, double h) {
  const std::string geo = "SetFactory(\"OpenCASCADE\");\n" + cylinder_geo(1, r_out, height) +
                          cylinder_geo(2, r_in, height) +
                          "BooleanDifference(3) = {Volume{1}; Delete;}{Volume{2}; Delete;};\n";
  return mesh_geo_source(geo, ReadOptions{h, 3}, "tube");
}

}  // namespace skewframe::test
