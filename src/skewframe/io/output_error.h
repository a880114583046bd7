// OutputError: an output file could not be written. The message reads
// "PATH: cannot write: REASON". Also a small helper that opens a text output stream and
// one that checks it after writing, both throwing OutputError. The streams it opens write
// floating-point numbers in the shortest form that reads back to the same double
// (std::to_chars), whatever their precision: exact, and several times faster than
// printf-style formatting of 17 digits on large meshes.
#pragma once
#include <cerrno>
#include <charconv>
#include <cstring>
#include <fstream>
#include <locale>
#include <stdexcept>
#include <string>

namespace skewframe {

struct OutputError : std::runtime_error {
  OutputError(const std::string& path, const std::string& reason)
      : std::runtime_error(path + ": cannot write: " + reason) {}
};

namespace detail {
// num_put facet writing doubles (and floats, promoted) in their shortest round-trip form.
struct ShortestDoublePut : std::num_put<char> {
  iter_type do_put(iter_type out, std::ios_base& str, char fill, double v) const override {
    char buf[64];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    if (r.ec != std::errc()) return std::num_put<char>::do_put(out, str, fill, v);
    for (const char* p = buf; p != r.ptr; ++p) *out++ = *p;
    return out;
  }
};
}  // namespace detail

// Opens `path` for writing (truncating it); throws OutputError with the system's reason.
inline std::ofstream open_output_file(const std::string& path) {
  errno = 0;
  std::ofstream out(path, std::ios::out | std::ios::trunc);
  if (!out) throw OutputError(path, errno ? std::strerror(errno) : "cannot open file");
  out.imbue(std::locale(std::locale::classic(), new detail::ShortestDoublePut));
  return out;
}

// Flushes and closes a stream opened by open_output_file; throws OutputError on failure
// (e.g. a full disk).
inline void close_output_file(std::ofstream& out, const std::string& path) {
  errno = 0;
  out.flush();
  out.close();
  if (!out) throw OutputError(path, errno ? std::strerror(errno) : "write failed");
}

}  // namespace skewframe
