// Test helpers: planar domains meshed by gmsh (built-in .geo kernel) with a target
// element size h, and a self-removing temporary directory.
#pragma once
#include <filesystem>
#include <string>

#include "skewframe/mesh/raw_mesh.h"

namespace skewframe::test {

RawMesh unit_square(double h);                       // [0,1]^2
RawMesh l_shape(double h);                           // [0,1]^2 minus [0.5,1]^2, area 0.75
RawMesh disk(double radius, double h);               // centred at the origin
RawMesh annulus(double r_in, double r_out, double h);
RawMesh equilateral_triangle(double h);              // side 1, base on the x axis
// Sides 1 and 1 from the origin, interior angle angle_deg there (area sin(angle)).
RawMesh parallelogram(double angle_deg, double h);
RawMesh rhombus(double angle_deg, double h);         // the same shape, named for clarity
// [0,w] x [0,h_rect] with a round hole of radius r in the middle (e.g. 10 x 5).
RawMesh rectangle_with_hole(double w, double h_rect, double r, double h);
// The CAD-like demo plate of data/plate.geo (about 10 x 6: sharp corners, a chamfer,
// an acute V notch, a round hole), meshed with size h.
RawMesh cad_plate(double h);
// Its .geo text with `h = <h>;` (data/plate.geo is this text with h = 0.15).
std::string cad_plate_geo(double h);
// The .geo text (built-in kernel) of a 2 x 1 rectangle with a round hole of radius 0.25
// centred at (1.4, 0.5), every point at mesh size h: the small 2D model of the CLI tests.
std::string plate_with_hole_geo(double h);
// Exact area of the plate (hole as a true circle).
double cad_plate_area();

// A fresh temporary directory, removed with its content when the object goes away.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

// Writes `content` (bytes as given) to dir/name and returns the file's path.
std::string write_temp_file(const TempDir& dir, const std::string& name, const std::string& content);

// Sum of |triangle area| of a planar (z = 0) mesh; and the smallest triangle area.
double total_area(const RawMesh& m);
double min_triangle_area(const RawMesh& m);

}  // namespace skewframe::test
