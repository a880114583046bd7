// A white RGB image drawn on with cairo and saved as a PNG: the canvas the 2D field,
// 3D field and quad renderers share (surface, context with round caps and joins,
// error reporting through OutputError).
#pragma once
#include <cairo.h>

#include <Eigen/Core>
#include <array>
#include <memory>
#include <string>
#include <vector>

namespace skewframe {

// The fixed view of the 3D pictures (tet meshes and surfaces): world -> view
// coordinates (x right, y up, z towards the viewer), an azimuth of -35 deg about z
// then a tilt of -62 deg about x.
Eigen::Matrix3d fixed_view_rotation();

// World -> pixel (x right, y down) and view depth (larger is nearer) of the fixed view.
struct ViewProjection {
  Eigen::Matrix3d R;
  double scale = 1, ox = 0, oy = 0;
  Eigen::Vector2d px(const Eigen::Vector3d& p) const {
    const Eigen::Vector3d q = R * p;
    return {ox + scale * q.x(), oy - scale * q.y()};
  }
  double depth(const Eigen::Vector3d& p) const { return (R * p).z(); }
};

// A coarse depth buffer: per pixel cell, the nearest depth of the triangles covering it.
class DepthGrid {
 public:
  DepthGrid(int w, int h, int cell);
  void add(const std::array<Eigen::Vector2d, 3>& p, const std::array<double, 3>& z);
  // True when a point at pixel p and depth z is not behind the surface by more than tol.
  bool visible(const Eigen::Vector2d& p, double z, double tol) const;

 private:
  int w_, h_, cell_;
  std::vector<double> z_;
};

// Fills the current path without antialiasing (then restores it): a pixel goes to the
// shape holding its centre, so triangles painted one by one leave no seam between
// neighbours, where an antialiased fill needed a stroke in the fill colour around each
// to hide them. For the shaded triangles of the 3D and surface pictures; their outlines
// are drawn antialiased.
inline void fill_seamless(cairo_t* cr) {
  cairo_set_antialias(cr, CAIRO_ANTIALIAS_NONE);
  cairo_fill(cr);
  cairo_set_antialias(cr, CAIRO_ANTIALIAS_DEFAULT);
}

class PngCanvas {
 public:
  // A width x height white canvas for `path`; throws OutputError if cairo cannot make it.
  PngCanvas(const std::string& path, int width, int height);
  cairo_t* cr() const { return cr_.get(); }
  // Writes the image to the path; throws OutputError with the reason on failure.
  void save() const;

 private:
  std::string path_;
  std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> surface_;
  std::unique_ptr<cairo_t, decltype(&cairo_destroy)> cr_;
};

}  // namespace skewframe
