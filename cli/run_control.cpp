// Command line, interrupts, warnings and progress of a skewframe run (see run_control.h).
#include "cli/run_control.h"

#include "skewframe/core/temp_files.h"

#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <mutex>
#include <thread>

#ifndef SKEWFRAME_VERSION
#define SKEWFRAME_VERSION "unknown"
#endif

namespace fs = std::filesystem;

namespace skewframe::cli {

namespace {

std::vector<std::string> g_argv;
std::time_t g_started = 0;

std::atomic<int> g_signal{0};
std::atomic<bool> g_save{false}, g_optimizing{false}, g_stop{false}, g_live_line{false};
std::atomic<bool> g_aborting{false};  // abort_run has begun: the process is ending
std::mutex g_state;   // g_staging, g_hook
std::mutex g_commit;  // held during a commit
std::vector<fs::path> g_staging;
std::function<void()> g_hook;

void say(const char* s) {
  const std::size_t n = std::char_traits<char>::length(s);
  [[maybe_unused]] ssize_t r = ::write(2, s, n);
}

[[noreturn]] void abort_run(int sig) {
  g_aborting.store(true);
  std::function<void()> hook;
  {
    std::lock_guard<std::mutex> l(g_state);
    hook = g_hook;
  }
  if (hook) hook();
  g_commit.lock();  // never unlocked: the process ends here
  std::vector<fs::path> staging;
  {
    std::lock_guard<std::mutex> l(g_state);
    staging = g_staging;
  }
  for (const auto& p : staging) {
    // The main thread may still be writing into it: retry until it is gone.
    for (int k = 0; k < 50; ++k) {
      std::error_code ec;
      fs::remove_all(p, ec);
      if (!fs::exists(p, ec)) break;
      ::usleep(20000);
    }
  }
  for (const std::string& f : temp_files()) {
    std::error_code ec;
    fs::remove(f, ec);
  }
  if (g_live_line.load()) say("\n");
  say(sig == SIGTERM ? "skewframe: terminated (SIGTERM): no result written\n"
                     : "skewframe: interrupted (SIGINT): no result written\n");
  ::_exit(128 + sig);
}

void watch(sigset_t set) {
  for (;;) {
    int sig = 0;
    if (sigwait(&set, &sig) != 0) continue;
    const bool first = g_signal.load() == 0;
    g_signal.store(sig);
    if (first && g_save.load() && g_optimizing.load()) {
      g_stop.store(true);
      if (g_live_line.load()) say("\n");
      say("skewframe: interrupted: stopping the optimizer and writing the best field so far (interrupt again to abort)\n");
      continue;
    }
    abort_run(sig);
  }
}

}  // namespace

const char* version() { return SKEWFRAME_VERSION; }

void set_invocation(int argc, char** argv) {
  g_argv.assign(argv, argv + argc);
  g_started = std::time(nullptr);
}

const std::vector<std::string>& invocation() { return g_argv; }

std::string started_at_utc() {
  std::tm tm{};
  const std::time_t t = g_started ? g_started : std::time(nullptr);
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

void start_signal_watch() {
  sigset_t set;
  sigemptyset(&set);
  for (int sig : {SIGINT, SIGTERM}) {
    struct sigaction old {};
    sigaction(sig, nullptr, &old);
    if (old.sa_handler != SIG_IGN) sigaddset(&set, sig);  // keep what the shell ignores ignored
  }
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  std::thread(watch, set).detach();
}

void set_save_on_interrupt(bool save) { g_save.store(save); }
void set_optimizing(bool optimizing) { g_optimizing.store(optimizing); }
bool stop_requested() { return g_stop.load(); }

void park_if_aborting() {
  if (!g_aborting.load()) return;
  for (;;) ::usleep(100000);
}

int interrupt_exit_code() {
  const int s = g_signal.load();
  return s ? 128 + s : 0;
}

void register_staging(const fs::path& p) {
  std::lock_guard<std::mutex> l(g_state);
  g_staging.push_back(p);
}

void unregister_staging(const fs::path& p) {
  std::lock_guard<std::mutex> l(g_state);
  for (auto it = g_staging.begin(); it != g_staging.end(); ++it) {
    if (*it == p) {
      g_staging.erase(it);
      return;
    }
  }
}

void set_abort_hook(std::function<void()> hook) {
  std::lock_guard<std::mutex> l(g_state);
  g_hook = std::move(hook);
}

void lock_commit() { g_commit.lock(); }
void unlock_commit() { g_commit.unlock(); }

void Warnings::add(const std::string& w) {
  list_.push_back(w);
  if (!quiet_) {
    if (g_live_line.exchange(false)) std::fputc('\n', stderr);
    std::fprintf(stderr, "skewframe: warning: %s\n", w.c_str());
  }
}

std::string human_seconds(double s) {
  char buf[64];
  if (s < 1) std::snprintf(buf, sizeof buf, "under 1 s");
  else if (s < 90) std::snprintf(buf, sizeof buf, "%.0f s", s);
  else if (s < 5400) std::snprintf(buf, sizeof buf, "%.0f min", s / 60);
  else std::snprintf(buf, sizeof buf, "%.1f h", s / 3600);
  return buf;
}

// Measured (docs/benchmarks.md, "Current figures", 2 cores): the 2D optimize phase of the
// bench plate 0.53 s at 10k triangles, 2.46 s at 35k, 10.4 s at 95k (about 0.07 ms per
// triangle near 36k, growing as n^1.3), in 78 to 109 iterations. 3D: 1.2 ms per tet at
// 13k tets growing as n^1.2 (the continuation's three runs included), which fits the CAD
// parts of 30k to 59k tets (23 to 75 s, 0.4 to 0.9 of the estimate) while the 13k
// bench blocks (2.4 to 5 s) run 3 to 7 times faster than it says.
Progress::Progress(bool quiet, int dim, long facets, bool continuation, int max_iterations)
    : quiet_(quiet), tty_(::isatty(2) == 1), dim_(dim), continuation_(continuation) {
  const double n = static_cast<double>(facets);
  estimate_s_ = dim == 2 ? 7e-5 * n * std::pow(n / 36000.0, 0.3) : 1.2e-3 * n * std::pow(n / 13000.0, 0.2);
  // Iterations a run of this kind usually takes (explore, settle and descend together;
  // 3D: the continuation's three runs), at most the cap.
  const double usual = dim == 2 ? 100 : (continuation ? 220 : 80);
  const double cap = static_cast<double>(std::max(max_iterations, 0)) * (continuation ? 3 : 1);
  expected_iterations_ = std::min(usual, cap);
  estimate_s_ *= usual > 0 ? expected_iterations_ / usual : 1.0;
  t0_ = last_draw_ = std::chrono::steady_clock::now();
}

void Progress::stage(const char* name) {
  if (!started_) {
    started_ = true;
    t0_ = std::chrono::steady_clock::now();
  }
  const std::string s = name;
  // The run's name comes from the pipeline (run()): the continuation stages of 3D.
  stage_ = continuation_ && !run_label_.empty() ? run_label_ + ", " + s : s;
}

void Progress::run(const char* name) { run_label_ = name; }

void Progress::iteration(int it, double energy, double rel_change) {
  if (quiet_) return;
  ++iterations_;
  const auto now = std::chrono::steady_clock::now();
  const double t = std::chrono::duration<double>(now - t0_).count();
  // ETA: the time per iteration so far times the iterations a run of this size usually
  // takes (the estimate before the first iterations); "?" once past it.
  double eta = iterations_ >= 5 ? t / iterations_ * (expected_iterations_ - iterations_) : estimate_s_ - t;
  std::string eta_s = eta >= 1 ? "ETA ~" + human_seconds(eta) : eta > 0 ? "ETA <1 s" : "ETA ?";
  char buf[256];
  if (tty_) {
    if (std::chrono::duration<double>(now - last_draw_).count() < 0.1 && iterations_ > 1) return;
    last_draw_ = now;
    std::snprintf(buf, sizeof buf, "[%s] iteration %d  E_s %.6e  %.1f s  %s", stage_.c_str(), it, energy, t, eta_s.c_str());
  } else {
    std::snprintf(buf, sizeof buf, "mbo %4d  %-s  E_s = %.6e  decrease = %.3e  %.2f s  %s", it, stage_.c_str(), energy,
                  rel_change, t, eta_s.c_str());
  }
  emit(buf, false);
}

void Progress::step(const std::string& name) {
  if (quiet_) return;
  finish();
  std::fprintf(stderr, "skewframe: %s ...\n", name.c_str());
}

void Progress::emit(const std::string& line, bool) {
  if (tty_) {
    std::fprintf(stderr, "\r\033[K%s", line.c_str());
    std::fflush(stderr);
    live_ = true;
    g_live_line.store(true);
  } else {
    std::fprintf(stderr, "%s\n", line.c_str());
  }
}

void Progress::finish() {
  if (live_ && g_live_line.exchange(false)) std::fputc('\n', stderr);
  live_ = false;
}

}  // namespace skewframe::cli
