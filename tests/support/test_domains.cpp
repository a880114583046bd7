// Test domains written as gmsh .geo text (built-in kernel, point sizes h) and meshed with
// mesh_geo_source; plus TempDir / write_temp_file and small area helpers.
#include "support/test_domains.h"

#include <stdlib.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "skewframe/io/read_mesh.h"

namespace skewframe::test {

namespace {

// Shortest text that reads back as exactly `v`.
std::string num(double v) {
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

// Emits .geo entities with unique tags; every point gets the mesh size `h`.
class Geo {
 public:
  explicit Geo(double h) { out_ << "h = " << num(h) << ";\n"; }
  int point(double x, double y) {
    out_ << "Point(" << next_ << ") = {" << num(x) << ", " << num(y) << ", 0, h};\n";
    return next_++;
  }
  int curve(const char* kind, const std::vector<int>& ids) { return entity(kind, ids); }
  // Closed polygon through the given corners; returns its curve loop.
  int polygon(const std::vector<std::pair<double, double>>& corners) {
    std::vector<int> pts, lines;
    for (const auto& [x, y] : corners) pts.push_back(point(x, y));
    for (std::size_t i = 0; i < pts.size(); ++i)
      lines.push_back(curve("Line", {pts[i], pts[(i + 1) % pts.size()]}));
    return entity("Curve Loop", lines);
  }
  // Circle of four arcs; returns its curve loop.
  int circle(double cx, double cy, double r) {
    const int c = point(cx, cy);
    const int p[4] = {point(cx + r, cy), point(cx, cy + r), point(cx - r, cy), point(cx, cy - r)};
    std::vector<int> arcs;
    for (int i = 0; i < 4; ++i) arcs.push_back(curve("Circle", {p[i], c, p[(i + 1) % 4]}));
    return entity("Curve Loop", arcs);
  }
  RawMesh mesh(const std::vector<int>& loops, const std::string& name) {
    entity("Plane Surface", loops);
    return mesh_geo_source(out_.str(), ReadOptions{}, name);
  }

 private:
  int entity(const char* kind, const std::vector<int>& ids) {
    out_ << kind << "(" << next_ << ") = {";
    for (std::size_t i = 0; i < ids.size(); ++i) out_ << (i ? ", " : "") << ids[i];
    out_ << "};\n";
    return next_++;
  }
  std::ostringstream out_;
  int next_ = 1;
};

// Keep identical to data/plate.geo after its `h = 0.15;` line (a test checks it).
constexpr const char* kPlateBody = R"(// Outer outline, counter-clockwise: sharp corners, a chamfer, a V notch.
Point(1) = {0, 0, 0, h};
Point(2) = {10, 0, 0, h};
Point(3) = {10, 5, 0, h};      // chamfer 1 x 1 at the top right corner
Point(4) = {9, 6, 0, h};
Point(5) = {6, 6, 0, h};       // V notch in the top side: 1 wide, 1.5 deep,
Point(6) = {5.5, 4.5, 0, h};   // opening angle about 36.9 degrees
Point(7) = {5, 6, 0, h};
Point(8) = {0, 6, 0, h};
Line(1) = {1, 2};
Line(2) = {2, 3};
Line(3) = {3, 4};
Line(4) = {4, 5};
Line(5) = {5, 6};
Line(6) = {6, 7};
Line(7) = {7, 8};
Line(8) = {8, 1};
Curve Loop(1) = {1, 2, 3, 4, 5, 6, 7, 8};

// Round hole of radius 1.25 centred at (3, 3), as four arcs.
Point(9) = {3, 3, 0, h};
Point(10) = {4.25, 3, 0, h};
Point(11) = {3, 4.25, 0, h};
Point(12) = {1.75, 3, 0, h};
Point(13) = {3, 1.75, 0, h};
Circle(9) = {10, 9, 11};
Circle(10) = {11, 9, 12};
Circle(11) = {12, 9, 13};
Circle(12) = {13, 9, 10};
Curve Loop(2) = {9, 10, 11, 12};

Plane Surface(1) = {1, 2};
)";

}  // namespace

RawMesh unit_square(double h) {
  Geo g(h);
  return g.mesh({g.polygon({{0, 0}, {1, 0}, {1, 1}, {0, 1}})}, "unit_square");
}

RawMesh l_shape(double h) {
  Geo g(h);
  return g.mesh({g.polygon({{0, 0}, {1, 0}, {1, 0.5}, {0.5, 0.5}, {0.5, 1}, {0, 1}})}, "l_shape");
}

RawMesh disk(double radius, double h) {
  Geo g(h);
  return g.mesh({g.circle(0, 0, radius)}, "disk");
}

RawMesh annulus(double r_in, double r_out, double h) {
  Geo g(h);
  const int outer = g.circle(0, 0, r_out);
  return g.mesh({outer, g.circle(0, 0, r_in)}, "annulus");
}

RawMesh equilateral_triangle(double h) {
  Geo g(h);
  return g.mesh({g.polygon({{0, 0}, {1, 0}, {0.5, std::sqrt(3.0) / 2}})}, "equilateral_triangle");
}

RawMesh parallelogram(double angle_deg, double h) {
  const double c = std::cos(deg2rad(angle_deg)), s = std::sin(deg2rad(angle_deg));
  Geo g(h);
  return g.mesh({g.polygon({{0, 0}, {1, 0}, {1 + c, s}, {c, s}})}, "parallelogram");
}

RawMesh rhombus(double angle_deg, double h) { return parallelogram(angle_deg, h); }

RawMesh rectangle_with_hole(double w, double h_rect, double r, double h) {
  Geo g(h);
  const int outer = g.polygon({{0, 0}, {w, 0}, {w, h_rect}, {0, h_rect}});
  return g.mesh({outer, g.circle(w / 2, h_rect / 2, r)}, "rectangle_with_hole");
}

std::string cad_plate_geo(double h) { return "h = " + num(h) + ";\n" + kPlateBody; }

std::string plate_with_hole_geo(double h) {
  return "h = " + num(h) + R"(;
Point(1) = {0, 0, 0, h}; Point(2) = {2, 0, 0, h}; Point(3) = {2, 1, 0, h}; Point(4) = {0, 1, 0, h};
Point(5) = {1.4, 0.5, 0, h}; Point(6) = {1.65, 0.5, 0, h}; Point(7) = {1.15, 0.5, 0, h};
Line(1) = {1, 2}; Line(2) = {2, 3}; Line(3) = {3, 4}; Line(4) = {4, 1};
Circle(5) = {6, 5, 7}; Circle(6) = {7, 5, 6};
Curve Loop(1) = {1, 2, 3, 4}; Curve Loop(2) = {5, 6};
Plane Surface(1) = {1, 2};
)";
}

RawMesh cad_plate(double h) { return mesh_geo_source(cad_plate_geo(h), ReadOptions{}, "cad_plate"); }

double cad_plate_area() { return 10.0 * 6.0 - 0.5 - 0.75 - kPi * 1.25 * 1.25; }

TempDir::TempDir() {
  std::string templ = (std::filesystem::temp_directory_path() / "skewframe-test-XXXXXX").string();
  if (!mkdtemp(templ.data())) throw std::runtime_error("cannot create a temporary directory");
  path_ = templ;
}

TempDir::~TempDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

std::string write_temp_file(const TempDir& dir, const std::string& name, const std::string& content) {
  const std::string path = dir.file(name);
  std::ofstream out(path, std::ios::binary);
  out.write(content.data(), static_cast<std::streamsize>(content.size()));
  out.close();
  if (!out) throw std::runtime_error("cannot write " + path);
  return path;
}

namespace {
double signed_area(const RawMesh& m, const Tri& t) {
  const Vec3 a = m.points[t[1]] - m.points[t[0]], b = m.points[t[2]] - m.points[t[0]];
  return 0.5 * (a.x() * b.y() - a.y() * b.x());
}
}  // namespace

double total_area(const RawMesh& m) {
  double sum = 0;
  for (const Tri& t : m.triangles) sum += std::abs(signed_area(m, t));
  return sum;
}

double min_triangle_area(const RawMesh& m) {
  double least = INFINITY;
  for (const Tri& t : m.triangles) least = std::min(least, std::abs(signed_area(m, t)));
  return least;
}

}  // namespace skewframe::test
