// Helpers shared by the skewframe subcommands (see cli_support.h).
#include "cli/cli_support.h"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <unistd.h>

#include "cli/run_control.h"
#include "skewframe/io/output_error.h"

namespace fs = std::filesystem;

namespace skewframe::cli {

void parse_size(const std::string& text, ReadOptions& ro) { parse_mesh_size(text, ro, "--size"); }

void announce_read(const std::string& input, bool quiet) {
  if (quiet) return;
  std::error_code ec;
  if (!fs::is_regular_file(input, ec)) return;  // the reader's one-line error follows
  std::string ext = fs::path(input).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  for (const char* e : {".geo", ".step", ".stp", ".brep", ".iges", ".igs"}) {
    if (ext == e) {
      std::fprintf(stderr, "skewframe: reading %s: meshing the model with gmsh ...\n", input.c_str());
      return;
    }
  }
  const auto size = fs::file_size(input, ec);
  if (!ec && size > 20u * 1024 * 1024)
    std::fprintf(stderr, "skewframe: reading %s (%.0f MB) ...\n", input.c_str(), static_cast<double>(size) / (1024.0 * 1024.0));
}

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

namespace {

// Whether `inner` is `outer` or lies inside it (both absolute, normalized).
bool inside(const fs::path& inner, const fs::path& outer) {
  auto i = inner.begin();
  for (auto o = outer.begin(); o != outer.end(); ++o, ++i) {
    if (o->empty()) continue;
    if (i == inner.end() || *i != *o) return false;
  }
  return true;
}

fs::path normal(const fs::path& p) {
  std::error_code ec;
  fs::path c = fs::weakly_canonical(fs::absolute(p), ec);
  if (ec) c = fs::absolute(p).lexically_normal();
  if (!c.empty() && c.filename().empty()) c = c.parent_path();  // no trailing '/'
  return c;
}

}  // namespace

StagedOutput::StagedOutput(const fs::path& out, const std::string& prefix, bool force,
                           const std::vector<std::string>& inputs)
    : out_(normal(out)) {
  const std::string name = out.string();
  std::error_code ec;
  const fs::path cwd = normal(fs::current_path(ec));
  if (out_ == out_.root_path() || inside(cwd, out_)) {
    throw OutputError(name, "it is the current folder or holds it, and a run replaces its output folder whole: choose another -o");
  }
  for (const auto& in : inputs) {
    if (!in.empty() && inside(normal(in), out_)) {
      throw OutputError(name, "it holds the input " + in + ", and a run replaces its output folder whole: choose another -o");
    }
  }
  const fs::file_status st = fs::status(out_, ec);
  if (fs::exists(st)) {
    if (!fs::is_directory(st)) throw OutputError(name, "it exists and is not a folder");
    const bool empty = fs::is_empty(out_, ec);
    if (ec) throw OutputError(name, "cannot list the folder (" + ec.message() + ")");
    if (!empty && !fs::exists(out_ / "report.json") && !force) {
      throw OutputError(name, "the folder is not empty and holds no report.json, so it is not a skewframe result; "
                              "a run replaces its output folder whole: give --force to replace it, or choose another -o");
    }
  }
  const fs::path parent = out_.parent_path();
  for (fs::path p = parent; !p.empty() && !fs::exists(p, ec); p = p.parent_path()) {
    created_parents_.insert(created_parents_.begin(), p);
    if (p == p.parent_path()) break;
  }
  fs::create_directories(parent, ec);
  staging_ = parent / (prefix + std::to_string(::getpid()));
  fs::remove_all(staging_, ec);
  ec.clear();
  if (!fs::create_directories(staging_, ec) || ec) {
    const std::string why = ec ? ec.message() : "cannot create it";
    for (auto it = created_parents_.rbegin(); it != created_parents_.rend(); ++it) fs::remove(*it, ec);
    throw OutputError(name, "cannot create the output folder (" + why + ")");
  }
  register_staging(staging_);
  // A probe: the folder may be creatable and still refuse files (e.g. no space left).
  try {
    const std::string probe = path(".write-test");
    std::ofstream f = open_output_file(probe);
    f << "skewframe\n";
    close_output_file(f, probe);
    fs::remove(probe, ec);
  } catch (const OutputError& e) {
    fs::remove_all(staging_, ec);
    unregister_staging(staging_);
    for (auto it = created_parents_.rbegin(); it != created_parents_.rend(); ++it) fs::remove(*it, ec);
    throw OutputError(name, std::string("cannot write files in the output folder (") + e.what() + ")");
  }
}

StagedOutput::~StagedOutput() {
  std::error_code ec;
  if (!committed_) {
    fs::remove_all(staging_, ec);
    for (auto it = created_parents_.rbegin(); it != created_parents_.rend(); ++it) fs::remove(*it, ec);
  }
  unregister_staging(staging_);
}

void StagedOutput::commit() {
  std::error_code ec;
  lock_commit();
  struct Unlock {
    ~Unlock() { unlock_commit(); }
  } unlock;
  const fs::path old = out_.parent_path() / (".skewframe-old-" + std::to_string(::getpid()));
  const bool had = fs::exists(out_, ec);
  if (had) {
    fs::remove_all(old, ec);
    fs::rename(out_, old, ec);
    if (ec) throw OutputError(out_.string(), "cannot move the previous result aside (" + ec.message() + ")");
  }
  fs::rename(staging_, out_, ec);
  if (ec) {
    std::error_code ec2;
    if (had) fs::rename(old, out_, ec2);
    throw OutputError(out_.string(), "cannot move the result into place (" + ec.message() + ")");
  }
  committed_ = true;
  unregister_staging(staging_);
  if (had) fs::remove_all(old, ec);
}

}  // namespace skewframe::cli
