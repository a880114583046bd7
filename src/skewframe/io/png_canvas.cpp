#include "skewframe/io/png_canvas.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "skewframe/core/types.h"
#include "skewframe/io/output_error.h"

namespace skewframe {

namespace {

cairo_status_t write_to_file(void* file, const unsigned char* data, unsigned int length) {
  return std::fwrite(data, 1, length, static_cast<std::FILE*>(file)) == length ? CAIRO_STATUS_SUCCESS
                                                                                : CAIRO_STATUS_WRITE_ERROR;
}

}  // namespace

Eigen::Matrix3d fixed_view_rotation() {
  const double az = deg2rad(-35.0), tilt = deg2rad(-62.0);
  Eigen::Matrix3d rz, rx;
  rz << std::cos(az), -std::sin(az), 0, std::sin(az), std::cos(az), 0, 0, 0, 1;
  rx << 1, 0, 0, 0, std::cos(tilt), -std::sin(tilt), 0, std::sin(tilt), std::cos(tilt);
  return rx * rz;
}

DepthGrid::DepthGrid(int w, int h, int cell)
    : w_((w + cell - 1) / cell), h_((h + cell - 1) / cell), cell_(cell), z_(static_cast<std::size_t>(w_) * h_, -1e300) {}

void DepthGrid::add(const std::array<Vec2, 3>& p, const std::array<double, 3>& z) {
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  for (const Vec2& q : p) { x0 = std::min(x0, q.x()); x1 = std::max(x1, q.x()); y0 = std::min(y0, q.y()); y1 = std::max(y1, q.y()); }
  const double det = (p[1] - p[0]).x() * (p[2] - p[0]).y() - (p[1] - p[0]).y() * (p[2] - p[0]).x();
  if (std::abs(det) < 1e-12) return;
  for (int cy = std::max(0, int(y0 / cell_)); cy <= std::min(h_ - 1, int(y1 / cell_)); ++cy)
    for (int cx = std::max(0, int(x0 / cell_)); cx <= std::min(w_ - 1, int(x1 / cell_)); ++cx) {
      const Vec2 c((cx + 0.5) * cell_, (cy + 0.5) * cell_);
      const Vec2 d = c - p[0];
      const double b1 = (d.x() * (p[2] - p[0]).y() - d.y() * (p[2] - p[0]).x()) / det;
      const double b2 = ((p[1] - p[0]).x() * d.y() - (p[1] - p[0]).y() * d.x()) / det;
      if (b1 < -0.05 || b2 < -0.05 || b1 + b2 > 1.05) continue;
      double& zz = z_[static_cast<std::size_t>(cy) * w_ + cx];
      zz = std::max(zz, (1 - b1 - b2) * z[0] + b1 * z[1] + b2 * z[2]);
    }
}

bool DepthGrid::visible(const Vec2& p, double z, double tol) const {
  const int cx = int(p.x() / cell_), cy = int(p.y() / cell_);
  if (cx < 0 || cy < 0 || cx >= w_ || cy >= h_) return false;
  return z >= z_[static_cast<std::size_t>(cy) * w_ + cx] - tol;
}

PngCanvas::PngCanvas(const std::string& path, int width, int height)
    : path_(path),
      surface_(cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height), &cairo_surface_destroy),
      cr_(nullptr, &cairo_destroy) {
  if (cairo_surface_status(surface_.get()) != CAIRO_STATUS_SUCCESS)
    throw OutputError(path, cairo_status_to_string(cairo_surface_status(surface_.get())));
  cr_.reset(cairo_create(surface_.get()));
  cairo_set_line_cap(cr_.get(), CAIRO_LINE_CAP_ROUND);
  cairo_set_line_join(cr_.get(), CAIRO_LINE_JOIN_ROUND);
  cairo_set_source_rgb(cr_.get(), 1, 1, 1);
  cairo_paint(cr_.get());
}

void PngCanvas::save() const {
  cairo_surface_flush(surface_.get());
  errno = 0;
  std::FILE* file = std::fopen(path_.c_str(), "wb");
  if (!file) throw OutputError(path_, errno ? std::strerror(errno) : "cannot open file");
  const cairo_status_t status = cairo_surface_write_to_png_stream(surface_.get(), write_to_file, file);
  const bool closed = std::fclose(file) == 0;
  if (status != CAIRO_STATUS_SUCCESS) throw OutputError(path_, cairo_status_to_string(status));
  if (!closed) throw OutputError(path_, std::strerror(errno));
}

}  // namespace skewframe
