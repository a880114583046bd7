// Helpers shared by the skewframe subcommands (field, quad): option parsing, timing and
// the staging folder that keeps failed runs from leaving partial results.
#pragma once
#include <chrono>
#include <filesystem>
#include <map>
#include <string>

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

double seconds_since(std::chrono::steady_clock::time_point t);

// Writes into a fresh temporary folder beside OUTDIR (named `prefix` + the process id),
// then moves each file into OUTDIR on commit(): an interrupted or failed run leaves no
// partial result. The folder is removed when the object goes away.
class StagedOutput {
 public:
  explicit StagedOutput(const std::filesystem::path& out, const std::string& prefix = ".skewframe-partial-");
  ~StagedOutput();
  StagedOutput(const StagedOutput&) = delete;
  StagedOutput& operator=(const StagedOutput&) = delete;
  std::string path(const std::string& name) const { return (staging_ / name).string(); }
  void commit();

 private:
  std::filesystem::path out_, staging_;
};

}  // namespace skewframe::cli
