// What every skewframe run shares beyond its options: the command line and start time
// (report.json `command`, `started_at`, `version`), interrupts (SIGINT / SIGTERM: the
// staging folder is removed and the process exits 130 / 143, or with
// --save-on-interrupt the optimizer stops and the best field so far is written, marked
// `interrupted`), the warnings of a run (stderr and report.json `warnings`) and the
// progress lines (a live line on a terminal, plain lines in a pipe).
#pragma once
#include <chrono>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace skewframe::cli {

// The version of the build (CMake's project version).
const char* version();

// Recorded once by main: argv as a list and the start time.
void set_invocation(int argc, char** argv);
const std::vector<std::string>& invocation();
std::string started_at_utc();  // ISO 8601, e.g. 2026-12-18T06:04:40Z

// Blocks SIGINT and SIGTERM in this thread (and so in every thread it starts later:
// call first in main) and starts a thread that waits for them. A signal the shell set to
// be ignored stays ignored. Call again in a forked child (threads do not survive fork).
void start_signal_watch();

// With save: a signal while the optimizer runs asks it to stop (stop_requested()) and
// the run writes the best field so far; a second signal, or one outside the
// optimization, aborts (staging folders removed, exit 130 / 143).
void set_save_on_interrupt(bool save);
void set_optimizing(bool optimizing);
bool stop_requested();
// 130 (SIGINT) or 143 (SIGTERM) once a signal arrived, else 0.
int interrupt_exit_code();
// Once a signal is ending the process (its files being removed, then _exit with 128 +
// the signal), waits for that end instead of returning: an error the removal caused in
// this thread (gmsh reading a private copy that is gone) must not be reported, nor exit
// with its own code first.
void park_if_aborting();

// Staging folders the abort path removes (StagedOutput registers its own), and a hook
// the abort path runs first (batch: stop its children).
void register_staging(const std::filesystem::path& p);
void unregister_staging(const std::filesystem::path& p);
void set_abort_hook(std::function<void()> hook);
// Held while a staged folder takes its place, so that an abort never sees half a move.
void lock_commit();
void unlock_commit();

// The warnings of one run: printed at once (unless quiet) as "skewframe: warning: ...",
// kept for report.json.
class Warnings {
 public:
  explicit Warnings(bool quiet) : quiet_(quiet) {}
  void add(const std::string& w);
  const std::vector<std::string>& list() const { return list_; }

 private:
  bool quiet_;
  std::vector<std::string> list_;
};

// Progress of the optimizer: stage names (continuation 1/2, explore, settle, descend,
// quad extraction), iteration, energy and an ETA. On a terminal one line rewritten in
// place; otherwise one plain line per iteration; nothing when quiet.
class Progress {
 public:
  // max_iterations: the cap of one optimizer run (the estimate and the ETA count no more).
  Progress(bool quiet, int dim, long facets, bool continuation, int max_iterations);
  // Seconds the optimization is expected to take (a guess from measured runs).
  double estimate_s() const { return estimate_s_; }
  void stage(const char* name);
  // The optimizer run that starts (MboOptions::on_run: "continuation 1/2", ...).
  void run(const char* name);
  void iteration(int it, double energy, double rel_change);
  // A named step outside the optimizer (e.g. "quad extraction").
  void step(const std::string& name);
  // Ends a live line before other output.
  void finish();

 private:
  void emit(const std::string& line, bool final_line);
  bool quiet_, tty_;
  int dim_;
  bool continuation_;
  int iterations_ = 0;
  std::string run_label_;  // the optimizer run in progress (MboOptions::on_run)
  std::string stage_;
  double estimate_s_ = 0, expected_iterations_ = 0;
  std::chrono::steady_clock::time_point t0_, last_draw_;
  bool live_ = false, started_ = false;
};

// "about 40 s", "about 3 min", "about 1.5 h".
std::string human_seconds(double s);

}  // namespace skewframe::cli
