// GmshSession: scoped, serialized access to the gmsh SDK, whose state is global.
// The outermost session initializes gmsh quietly (no terminal output, errors only,
// errors logged instead of thrown or printed, no user config files) and finalizes it
// when it ends, so options set by one file or reader never leak into the next one and a
// failed read cannot leave gmsh in a broken state. Code that initializes gmsh itself
// calls set_initialized_elsewhere(true) (and false after its finalize()); sessions then
// use that gmsh, make it quiet for their lifetime and restore those options instead of
// finalizing. (gmsh 4.8 cannot be asked whether it is initialized: any API call before
// initialize() may exit the process.) Sessions on other threads wait; nested
// sessions on the same thread share the outer one.
// Any code calling gmsh:: functions should hold a GmshSession while doing so.
#pragma once
#include <cstddef>
#include <mutex>
#include <string>
#include <vector>

namespace skewframe {

class GmshSession {
 public:
  GmshSession();
  ~GmshSession();
  GmshSession(const GmshSession&) = delete;
  static void set_initialized_elsewhere(bool initialized);
  GmshSession& operator=(const GmshSession&) = delete;

  // Error messages gmsh logged since this session started, oldest first, without the
  // "Error: " prefix.
  std::vector<std::string> errors() const;
  // Throws InputError "FILE: gmsh could not VERB it: <gmsh's first error message>" if
  // gmsh logged an error.
  void throw_on_error(const std::string& file, const std::string& verb) const;
  // Always throws that InputError; `fallback` is the message if gmsh logged none.
  [[noreturn]] void fail(const std::string& file, const std::string& verb,
                         const std::string& fallback) const;

 private:
  std::unique_lock<std::recursive_mutex> lock_;
  std::size_t log_start_ = 0;
  // Outermost session only:
  bool owner_ = false;       // it initialized gmsh and finalizes it
  bool own_logger_ = false;  // it started gmsh's logger and stops it
  std::vector<double> saved_options_;  // when gmsh was initialized elsewhere
};

}  // namespace skewframe
