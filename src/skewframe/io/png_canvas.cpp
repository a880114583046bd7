#include "skewframe/io/png_canvas.h"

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
