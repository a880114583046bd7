// Helpers shared by the skewframe subcommands (field, quad): option parsing, timing and
// the staging folder that keeps failed runs from leaving partial results.
#pragma once
#include <chrono>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "skewframe/core/errors.h"
#include "skewframe/io/read_mesh.h"

namespace skewframe::cli {

// One of the named choices of an option; UsageError "unknown WHAT 'v'" otherwise.
template <class E>
E parse_choice(const std::string& v, const std::map<std::string, E>& m, const char* what) {
  auto it = m.find(v);
  if (it == m.end()) throw UsageError(std::string("unknown ") + what + " '" + v + "'");
  return it->second;
}

// --size: "" keeps the defaults, "P%" is relative to the bounding box diagonal, else an
// absolute length; anything else is a UsageError.
void parse_size(const std::string& text, ReadOptions& ro);

// Before a read that takes a while, one line on stderr (unless quiet): a model gmsh
// meshes, or a mesh file over 20 MB. Small meshes get none, so that a bad one's error
// stays the only line.
void announce_read(const std::string& input, bool quiet);

double seconds_since(std::chrono::steady_clock::time_point t);

// The output folder of a run, checked before any work and replaced whole at the end.
// The constructor refuses (OutputError, exit 3) an OUTDIR that is not a folder, that
// holds an input or the current folder, or that is not empty and holds no report.json
// (it does not look like a skewframe result) unless `force`; it then creates a fresh
// staging folder beside OUTDIR (named `prefix` + the process id) and writes a probe file
// into it, so that an unwritable place fails at once. commit() puts the staging folder
// in OUTDIR's place (the old folder is removed: no file of an earlier run remains). The
// staging folder is removed when the object goes away, and by an interrupt.
class StagedOutput {
 public:
  StagedOutput(const std::filesystem::path& out, const std::string& prefix, bool force,
               const std::vector<std::string>& inputs);
  ~StagedOutput();
  StagedOutput(const StagedOutput&) = delete;
  StagedOutput& operator=(const StagedOutput&) = delete;
  std::string path(const std::string& name) const { return (staging_ / name).string(); }
  void commit();

 private:
  std::filesystem::path out_, staging_;
  std::vector<std::filesystem::path> created_parents_;  // deepest last; removed (if empty) on failure
  bool committed_ = false;
};

}  // namespace skewframe::cli
