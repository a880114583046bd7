// Running the skewframe command from tests (see cli_run.h).
#include "support/cli_run.h"

#include <gtest/gtest.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <thread>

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

std::string Background::err() const { return read_bytes(err_path); }

Background spawn_cli(const std::string& cli, const std::vector<std::string>& args, const std::string& err_path) {
  Background b;
  b.err_path = err_path;
  std::vector<std::string> all{cli};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::setpgid(0, 0);
    const int fd = ::open(err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int nul = ::open("/dev/null", O_RDWR);
    ::dup2(nul, 0);
    ::dup2(nul, 1);
    ::dup2(fd, 2);
    ::signal(SIGINT, SIG_DFL);
    ::signal(SIGTERM, SIG_DFL);
    ::execv(cli.c_str(), argv.data());
    ::_exit(127);
  }
  b.pid = pid;
  return b;
}

bool wait_for_stderr(const Background& b, const std::string& text, double timeout_s) {
  const auto t0 = std::chrono::steady_clock::now();
  for (;;) {
    if (b.err().find(text) != std::string::npos) return true;
    siginfo_t si{};
    // Ended? (WNOWAIT: not reaped, wait_exit still sees its status.)
    if (::waitid(P_PID, static_cast<id_t>(b.pid), &si, WEXITED | WNOHANG | WNOWAIT) == 0 && si.si_pid != 0)
      return b.err().find(text) != std::string::npos;
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > timeout_s) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

int wait_exit(const Background& b, double timeout_s) {
  const auto t0 = std::chrono::steady_clock::now();
  for (;;) {
    int st = 0;
    const pid_t w = ::waitpid(b.pid, &st, WNOHANG);
    if (w == b.pid) return WIFEXITED(st) ? WEXITSTATUS(st) : WIFSIGNALED(st) ? -WTERMSIG(st) : -1000;
    if (w < 0) return -1000;  // already reaped
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > timeout_s) {
      ::kill(b.pid, SIGKILL);
      ::waitpid(b.pid, &st, 0);
      return -2000;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

std::vector<std::string> staging_left(const std::string& folder) {
  std::vector<std::string> left;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(folder, ec))
    if (e.path().filename().string().rfind(".skewframe", 0) == 0) left.push_back(e.path().filename().string());
  return left;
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
