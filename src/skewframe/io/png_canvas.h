// A white RGB image drawn on with cairo and saved as a PNG: the canvas the 2D field,
// 3D field and quad renderers share (surface, context with round caps and joins,
// error reporting through OutputError).
#pragma once
#include <cairo.h>

#include <Eigen/Core>
#include <memory>
#include <string>

namespace skewframe {

// The fixed view of the 3D pictures (tet meshes and surfaces): world -> view
// coordinates (x right, y up, z towards the viewer), an azimuth of -35 deg about z
// then a tilt of -62 deg about x.
Eigen::Matrix3d fixed_view_rotation();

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
