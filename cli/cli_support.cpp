// Helpers shared by the skewframe subcommands (see cli_support.h).
#include "cli/cli_support.h"

#include <cmath>
#include <unistd.h>

#include "skewframe/io/output_error.h"

namespace fs = std::filesystem;

namespace skewframe::cli {

void parse_size(const std::string& text, ReadOptions& ro) {
  if (text.empty()) return;
  const bool relative = text.back() == '%';
  const std::string num = relative ? text.substr(0, text.size() - 1) : text;
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(num, &used);
  } catch (...) {
    used = 0;
  }
  if (used != num.size() || num.empty() || !std::isfinite(v) || !(v > 0)) {
    throw UsageError("--size must be a positive length or a percentage such as 2.5%, not '" + text + "'");
  }
  if (relative) ro.size_relative = v / 100; else ro.size = v;
}

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

StagedOutput::StagedOutput(const fs::path& out, const std::string& prefix) : out_(out) {
  const fs::path parent = fs::absolute(out).parent_path();
  std::error_code ec;
  fs::create_directories(parent, ec);
  staging_ = parent / (prefix + std::to_string(::getpid()));
  fs::remove_all(staging_, ec);
  if (!fs::create_directories(staging_, ec) || ec) {
    throw OutputError(out.string(), "cannot create the output folder (" + ec.message() + ")");
  }
}

StagedOutput::~StagedOutput() {
  std::error_code ec;
  fs::remove_all(staging_, ec);
}

void StagedOutput::commit() {
  std::error_code ec;
  fs::create_directories(out_, ec);
  if (!fs::is_directory(out_)) throw OutputError(out_.string(), "cannot create the output folder");
  for (const auto& e : fs::directory_iterator(staging_)) {
    fs::rename(e.path(), out_ / e.path().filename(), ec);
    if (ec) throw OutputError((out_ / e.path().filename()).string(), ec.message());
  }
}

}  // namespace skewframe::cli
