// Running the skewframe command from tests (see cli_run.h).
#include "support/cli_run.h"

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

namespace fs = std::filesystem;

namespace skewframe::test {

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

CliRun run_cli(const std::string& cli, const std::string& args, const TempDir& dir) {
  const std::string err = dir.file("cli_stderr.txt"), out = dir.file("cli_stdout.txt");
  const std::string cmd = cli + " " + args + " 2> " + err + " > " + out + " < /dev/null";
  const int status = std::system(cmd.c_str());
  CliRun r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.err = read_bytes(err);
  r.out = read_bytes(out);
  return r;
}

CliRun expect_clean_failure(const std::string& cli, const BadRun& c, const TempDir& dir,
                            const std::string& what) {
  std::map<std::string, std::string> before;
  for (const auto& f : c.inputs) before[f] = read_bytes(f);
  const CliRun r = run_cli(cli, c.args, dir);
  EXPECT_EQ(r.code, c.code) << what << ": " << c.args << "\n" << r.err;
  // One line: "skewframe: ..." ending in a newline, printable ASCII.
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << what << ":\n" << r.err;
  EXPECT_EQ(r.err.rfind("skewframe: ", 0), 0u) << what << ": " << r.err;
  EXPECT_TRUE(std::all_of(r.err.begin(), r.err.end(), [](char ch) {
    const auto u = static_cast<unsigned char>(ch);
    return ch == '\n' || (u >= 0x20 && u < 0x7f);
  })) << what << ": " << r.err;
  for (const auto& m : c.message) EXPECT_NE(r.err.find(m), std::string::npos) << what << ": want '" << m << "' in\n" << r.err;
  EXPECT_TRUE(r.out.empty()) << what << ": stdout: " << r.out;
  if (!c.output.empty()) {
    EXPECT_FALSE(fs::exists(c.output)) << what << ": output " << c.output << " left behind";
    for (const auto& e : fs::directory_iterator(fs::path(c.output).parent_path()))
      EXPECT_EQ(e.path().filename().string().find(".skewframe-partial"), std::string::npos)
          << what << ": staging folder left behind";
  }
  for (const auto& [f, bytes] : before) EXPECT_EQ(read_bytes(f), bytes) << what << ": input " << f << " changed";
  return r;
}

}  // namespace skewframe::test
