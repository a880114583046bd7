// Test helpers that run the skewframe command (SKEWFRAME_CLI) and check what a failed
// run must guarantee (README "Bad input and exit codes"): the documented exit code, one
// line on stderr naming the file and the problem, no output folder, the input untouched.
#pragma once
#include <string>
#include <vector>

#include "support/test_domains.h"

namespace skewframe::test {

struct CliRun {
  int code = -1;    // exit code, -1 when killed by a signal
  std::string err;  // stderr
  std::string out;  // stdout
};

// Runs `cli args` with stderr and stdout captured in files of `dir`.
CliRun run_cli(const std::string& cli, const std::string& args, const TempDir& dir);

std::string read_bytes(const std::string& path);

// A skewframe process started in the background (fork + exec, its own process group so
// that a signal reaches only it), stderr into a file, stdin and stdout on /dev/null.
struct Background {
  int pid = -1;
  std::string err_path;
  std::string err() const;  // stderr so far
};
Background spawn_cli(const std::string& cli, const std::vector<std::string>& args, const std::string& err_path);
// Polls the process's stderr until it holds `text` (true) or timeout_s passes or the
// process ends (false).
bool wait_for_stderr(const Background& b, const std::string& text, double timeout_s);
// Waits for the process to end: its exit code, or -N when killed by signal N.
int wait_exit(const Background& b, double timeout_s = 600);

// The entries of a folder whose names start with ".skewframe" (staging folders).
std::vector<std::string> staging_left(const std::string& folder);

// A failing run and what it must satisfy.
struct BadRun {
  std::string args;                    // everything after the command name, -o included
  int code = 3;                        // expected exit code
  std::vector<std::string> message;    // substrings of the error line
  std::vector<std::string> inputs;     // files whose bytes must be unchanged
  std::string output;                  // the -o folder, which must not exist afterwards
};

// Runs the case and records every broken guarantee as a gtest failure (with `what` in
// the messages); returns the run.
CliRun expect_clean_failure(const std::string& cli, const BadRun& c, const TempDir& dir,
                            const std::string& what);

}  // namespace skewframe::test
