// OutputError: an output file could not be written. The message reads
// "PATH: cannot write: REASON". Also a small helper that opens a text output stream and
// one that checks it after writing, both throwing OutputError.
#pragma once
#include <cerrno>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <string>

namespace skewframe {

struct OutputError : std::runtime_error {
  OutputError(const std::string& path, const std::string& reason)
      : std::runtime_error(path + ": cannot write: " + reason) {}
};

// Opens `path` for writing (truncating it); throws OutputError with the system's reason.
inline std::ofstream open_output_file(const std::string& path) {
  errno = 0;
  std::ofstream out(path, std::ios::out | std::ios::trunc);
  if (!out) throw OutputError(path, errno ? std::strerror(errno) : "cannot open file");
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
