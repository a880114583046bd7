// The `skewframe batch` command (see batch_command.h): lists the mesh and model files of
// a folder, runs the field command on each (quietly, one progress line per model), reads
// each report.json back and writes OUT/summary.csv and OUT/summary.md.
#include "cli/batch_command.h"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <cctype>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "skewframe/core/errors.h"
#include "cli/cli_support.h"
#include "cli/run_control.h"
#include "skewframe/io/output_error.h"
#include "skewframe/io/read_mesh.h"

namespace fs = std::filesystem;

namespace skewframe::cli {

namespace {

constexpr const char* kModelExtensions[] = {".step", ".stp", ".brep", ".iges", ".igs", ".geo",
                                            ".msh",  ".mesh", ".vtk", ".obj",  ".off"};

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

bool is_model_file(const fs::path& p) {
  const std::string ext = lower(p.extension().string());
  return std::find(std::begin(kModelExtensions), std::end(kModelExtensions), ext) != std::end(kModelExtensions);
}

std::string extension_list() {
  std::string s;
  for (const char* e : kModelExtensions) s += (s.empty() ? "" : " ") + std::string(e);
  return s;
}

// The regular files of `dir` (not its subfolders) with a model extension, by name.
std::vector<fs::path> list_models(const std::string& dir) {
  std::error_code ec;
  if (!fs::exists(dir, ec)) throw InputError(dir + ": no such folder");
  if (!fs::is_directory(dir, ec)) throw InputError(dir + ": not a folder");
  std::vector<fs::path> models;
  fs::directory_iterator it(dir, ec);
  if (ec) throw InputError(dir + ": cannot list the folder (" + ec.message() + ")");
  for (; it != fs::directory_iterator(); it.increment(ec)) {
    if (ec) break;
    std::error_code fec;
    if (it->is_regular_file(fec) && is_model_file(it->path())) models.push_back(it->path());
  }
  if (ec) throw InputError(dir + ": cannot list the folder (" + ec.message() + ")");
  if (models.empty()) throw InputError(dir + ": no mesh or model files (" + extension_list() + ")");
  std::sort(models.begin(), models.end(),
            [](const fs::path& a, const fs::path& b) { return a.filename().string() < b.filename().string(); });
  return models;
}

// OUT/<file name with every '.' replaced by '_'>.
std::string folder_name(const std::string& file_name) {
  std::string s = file_name;
  std::replace(s.begin(), s.end(), '.', '_');
  return s;
}

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

std::string one_line(std::string s) {
  for (char& c : s) if (c == '\n' || c == '\r' || c == '\t') c = ' ';
  return s;
}

struct Row {
  std::string model, dim, facets, time_s, energy_initial, energy_final, singular, degenerate, status;
  bool ok = false;
  int facets_n = 0, dim_n = 0;
  double seconds = 0;
};

// The summary numbers of a finished run, from its report.json.
void fill_from_report(Row& r, const fs::path& report_path) {
  std::ifstream in(report_path);
  if (!in) throw InputError(report_path.string() + ": cannot read the report of the run");
  const nlohmann::json j = nlohmann::json::parse(in);
  r.dim_n = j.at("dim").get<int>();
  r.facets_n = j.at("facets").get<int>();
  r.dim = std::to_string(r.dim_n);
  r.facets = std::to_string(r.facets_n);
  r.seconds = j.at("timings_s").at("total").get<double>();
  r.time_s = fmt("%.2f", r.seconds);
  r.energy_initial = fmt("%.6g", j.at("energy").at("initial").get<double>());
  r.energy_final = fmt("%.6g", j.at("energy").at("final").get<double>());
  r.degenerate = std::to_string(j.at("frames").at("degenerate").get<long long>());
  if (r.dim_n == 3) {
    const auto& s = j.at("singular_edges");
    r.singular = std::to_string(s.at("valence3").get<long long>()) + "/" + std::to_string(s.at("valence5").get<long long>()) +
                 "/" + std::to_string(s.at("other").get<long long>());
  } else {
    r.singular = std::to_string(j.at("singularity_summary").at("count").get<long long>());
  }
}

// The message report_exception prints, without its "skewframe: " prefix.
std::string error_message(std::exception_ptr e, int code) {
  try {
    std::rethrow_exception(e);
  } catch (const NumericalError& x) {
    return one_line(std::string("numerical failure: ") + x.what());
  } catch (const std::exception& x) {
    return one_line(std::string(code == 1 ? "internal error: " : "") + x.what());
  } catch (...) {
    return "internal error: unknown exception";
  }
}

const char* const kColumns[] = {"model", "dim", "facets", "time_s", "energy_initial", "energy_final",
                                "singular", "degenerate", "status"};

std::vector<std::string> cells(const Row& r) {
  return {r.model, r.dim, r.facets, r.time_s, r.energy_initial, r.energy_final, r.singular, r.degenerate, r.status};
}

// RFC 4180: a field with a comma, quote or line break is quoted, quotes doubled.
std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string md_cell(const std::string& s) {
  std::string q;
  for (char c : s) {
    if (c == '|' || c == '\\') q += '\\';
    q += c;
  }
  return q;
}

void write_csv(const fs::path& path, const std::vector<Row>& rows) {
  std::ofstream out = open_output_file(path.string());
  for (std::size_t i = 0; i < std::size(kColumns); ++i) out << (i ? "," : "") << kColumns[i];
  out << "\n";
  for (const Row& r : rows) {
    const auto c = cells(r);
    for (std::size_t i = 0; i < c.size(); ++i) out << (i ? "," : "") << csv_field(c[i]);
    out << "\n";
  }
  close_output_file(out, path.string());
}

void write_md(const fs::path& path, const std::string& dir, const std::vector<Row>& rows) {
  std::ofstream out = open_output_file(path.string());
  const auto ok = std::count_if(rows.begin(), rows.end(), [](const Row& r) { return r.ok; });
  out << "# skewframe batch: " << md_cell(dir) << "\n\n";
  out << ok << " of " << rows.size() << " models ok. `facets`: tetrahedra (3D) or triangles (2D); "
      << "`singular`: valence 3 / valence 5 / other singular edges (3D) or singular vertices (2D).\n\n";
  out << "|";
  for (const char* c : kColumns) out << " " << c << " |";
  out << "\n|";
  for (std::size_t i = 0; i < std::size(kColumns); ++i) out << (i == 0 || i == std::size(kColumns) - 1 ? "---|" : "---:|");
  out << "\n";
  for (const Row& r : rows) {
    out << "|";
    for (const std::string& c : cells(r)) out << " " << md_cell(c) << " |";
    out << "\n";
  }
  close_output_file(out, path.string());
}

}  // namespace

void add_batch_options(CLI::App* cmd, BatchArgs& a) {
  cmd->add_option("dir", a.dir, "Folder whose mesh and model files (" + extension_list() + ", any case; subfolders are not searched) are each run")->required();
  cmd->add_option("-o,--output", a.output, "Output folder: one subfolder per model (its file name with '.' -> '_', replaced whole), summary.csv, summary.md")->required();
  cmd->add_option("--command", a.command, "What to run on each model: field | quad (2D models only) | hex (solids only)")->capture_default_str();
  cmd->add_option("--jobs", a.jobs, "Models run at the same time, each in its own process (with --threads 0 each uses every core: give --threads too)")->capture_default_str();
  cmd->add_option("--timeout", a.timeout, "Seconds per model; a model still running then is stopped and reported as timed out (0: no limit)")->capture_default_str();
  cmd->add_option("--edge-length", a.edge_length, "--command quad / hex: target quad / hex edge length (default: 3 x the mean triangle / tet edge)");
  add_field_options(cmd, a.field, OptionSet::Batch);
}

namespace {

struct Job {
  pid_t pid = -1;
  std::size_t index = 0;
  int fd = -1;  // read end of the pipe carrying the child's error message
  std::chrono::steady_clock::time_point start;
  bool timed_out = false, killed = false;
};

std::mutex g_jobs_mutex;
std::vector<pid_t> g_children;

// The abort path of an interrupted batch: stop every model still running (each removes
// its staging folder) before the batch exits.
void stop_children() {
  std::vector<pid_t> kids;
  {
    std::lock_guard<std::mutex> l(g_jobs_mutex);
    kids = g_children;
  }
  for (pid_t p : kids) ::kill(p, SIGTERM);
  for (pid_t p : kids) {
    int st = 0;
    ::waitpid(p, &st, 0);
  }
}

// In the child: run one model, send the error message (if any) up the pipe, exit with
// the command's code.
[[noreturn]] void run_child(const BatchArgs& a, const fs::path& model, const fs::path& folder, int fd) {
  start_signal_watch();  // threads do not survive fork: a fresh watcher
  set_abort_hook({});
  int code = 1;
  std::string msg;
  try {
    FieldArgs fa = a.field;
    fa.input = model.string();
    fa.output = folder.string();
    fa.quiet = true;  // no per-iteration lines; batch prints one line per model
    fa.force = true;  // the model's own folder inside OUT
    if (a.command == "quad") {
      QuadArgs q;
      q.field = fa;
      q.edge_length = a.edge_length;
      code = run_quad(q);
    } else if (a.command == "hex") {
      HexArgs h;
      h.field = fa;
      h.edge_length = a.edge_length;
      code = run_hex(h);
    } else {
      code = run_field(fa);
    }
  } catch (...) {
    const std::exception_ptr e = std::current_exception();
    try {
      code = report_exception(e);  // prints the one-line message
    } catch (...) {
      code = 1;
    }
    msg = error_message(e, code);
  }
  std::fflush(stderr);
  for (std::size_t off = 0; off < msg.size();) {
    const ssize_t n = ::write(fd, msg.data() + off, msg.size() - off);
    if (n <= 0) break;
    off += static_cast<std::size_t>(n);
  }
  ::close(fd);
  ::_exit(code);
}

std::string read_all_fd(int fd) {
  std::string s;
  char buf[4096];
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n <= 0) break;
    s.append(buf, static_cast<std::size_t>(n));
  }
  ::close(fd);
  return s;
}

// The option checks of the field (and quad) command, once, before any model runs.
void check_options(const BatchArgs& a) {
  if (a.command != "field" && a.command != "quad" && a.command != "hex") throw UsageError("unknown --command '" + a.command + "' (field, quad or hex)");
  if (a.jobs < 1) throw UsageError("--jobs must be >= 1");
  if (!(a.timeout >= 0) || !std::isfinite(a.timeout)) throw UsageError("--timeout must be a number of seconds >= 0");
  if (!std::isfinite(a.edge_length) || a.edge_length < 0) throw UsageError("--edge-length must be a positive length");
  if (a.command == "field" && a.edge_length > 0) throw UsageError("--edge-length applies to --command quad and hex only");
  FieldArgs f = a.field;
  if (!(f.continuation >= 0 && f.continuation < 1)) throw UsageError("--continuation must be in [0, 1)");
  apply_common_field_options(f);
  field_options_2d(f);
  if (f.dim != 0 && f.dim != 2 && f.dim != 3) throw UsageError("--dim must be 2 or 3");
  if (a.command == "quad" && f.dim == 3) throw UsageError("--command quad meshes planar 2D domains (--dim 3 given)");
  if (a.command == "hex" && (f.dim == 2 || f.surface)) throw UsageError("--command hex meshes solids (--dim 2 or --surface given)");
  if (f.png_px < 200 || f.png_px > 20000) throw UsageError("--png-size must be in [200, 20000]");
  check_weights(f);
  ReadOptions ro;
  parse_size(f.size, ro);
}

}  // namespace

int run_batch(const BatchArgs& a) {
  check_options(a);
  const std::vector<fs::path> models = list_models(a.dir);
  const fs::path out = a.output;
  std::error_code ec;
  const bool created = fs::create_directories(out, ec);
  if (!fs::is_directory(out)) throw OutputError(out.string(), "cannot create the output folder" + (ec ? " (" + ec.message() + ")" : std::string()));

  std::vector<Row> rows(models.size());
  std::vector<char> done(models.size(), 0);
  std::map<std::string, std::string> folder_owner;  // output subfolder -> model file name
  const bool quiet = a.field.quiet;
  set_abort_hook(stop_children);
  std::vector<Job> running;
  std::size_t next = 0, finished = 0;
  bool usage_failure = false;
  std::string usage_message;

  auto report_row = [&](std::size_t i) {
    const Row& r = rows[i];
    if (quiet) return;
    if (r.ok) {
      std::fprintf(stderr, "[%zu/%zu] %s ... ok, %d %s, %.1f s\n", i + 1, models.size(), r.model.c_str(), r.facets_n,
                   r.dim_n == 3 ? "tets" : "triangles", r.seconds);
    } else {
      std::fprintf(stderr, "[%zu/%zu] %s ... %s, %.1f s\n", i + 1, models.size(), r.model.c_str(),
                   r.status.substr(0, r.status.find(')') + 1).c_str(), r.seconds);
    }
  };

  // Once a signal has arrived, the abort path (another thread) stops the models and ends
  // the process: this thread must neither count the stopped models as failed nor write a
  // summary in the meantime.
  auto park_if_interrupted = [] {
    if (interrupt_exit_code() == 0) return;
    for (;;) ::usleep(100000);
  };
  while (finished < models.size()) {
    park_if_interrupted();
    // Start models while slots are free.
    while (!usage_failure && next < models.size() && static_cast<int>(running.size()) < a.jobs) {
      const std::size_t i = next++;
      const std::string name = models[i].filename().string();
      const std::string folder = folder_name(name);
      Row& r = rows[i];
      r.model = name;
      if (auto it = folder_owner.find(folder); it != folder_owner.end()) {
        const std::string m = models[i].string() + ": its output folder " + (out / folder).string() + " is already that of " + it->second;
        if (!quiet) std::fprintf(stderr, "skewframe: %s\n", m.c_str());
        r.status = "error (exit 3): " + m;
        r.time_s = fmt("%.2f", 0.0);
        done[i] = 1;
        ++finished;
        report_row(i);
        continue;
      }
      folder_owner[folder] = name;
      int fds[2];
      if (::pipe(fds) != 0) throw std::runtime_error("cannot create a pipe");
      std::fflush(stderr);
      std::fflush(stdout);
      Job j;
      j.index = i;
      j.start = std::chrono::steady_clock::now();
      {
        std::lock_guard<std::mutex> l(g_jobs_mutex);
        j.pid = ::fork();
        if (j.pid == 0) {
          ::close(fds[0]);
          run_child(a, models[i], out / folder, fds[1]);
        }
        if (j.pid > 0) g_children.push_back(j.pid);
      }
      ::close(fds[1]);
      if (j.pid < 0) {
        ::close(fds[0]);
        throw std::runtime_error("cannot start a process for " + name);
      }
      j.fd = fds[0];
      running.push_back(j);
    }
    if (usage_failure && running.empty()) break;
    // Collect the finished ones; stop those over the time limit.
    bool any = false;
    for (std::size_t k = 0; k < running.size();) {
      Job& j = running[k];
      int st = 0;
      const pid_t w = ::waitpid(j.pid, &st, WNOHANG);
      const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - j.start).count();
      if (w == 0) {
        if (a.timeout > 0 && secs > a.timeout && !j.timed_out) {
          j.timed_out = true;
          ::kill(j.pid, SIGTERM);  // its staging folder is removed
        } else if (j.timed_out && !j.killed && secs > a.timeout + 10) {
          j.killed = true;
          ::kill(j.pid, SIGKILL);
        }
        ++k;
        continue;
      }
      park_if_interrupted();  // a model the abort path stopped is no failed model
      any = true;
      {
        std::lock_guard<std::mutex> l(g_jobs_mutex);
        g_children.erase(std::remove(g_children.begin(), g_children.end(), j.pid), g_children.end());
      }
      const std::string msg = read_all_fd(j.fd);
      Row& r = rows[j.index];
      r.seconds = secs;
      r.time_s = fmt("%.2f", secs);
      const int code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
      if (j.timed_out) {
        char buf[120];
        std::snprintf(buf, sizeof buf, "timeout: stopped after %.0f s (--timeout %g)", secs, a.timeout);
        r.status = buf;
        if (!quiet) std::fprintf(stderr, "skewframe: %s: %s\n", models[j.index].string().c_str(), buf);
      } else if (code == 0) {
        try {
          fill_from_report(r, out / folder_name(r.model) / "report.json");
          r.status = "ok";
          r.ok = true;
        } catch (const std::exception& e) {
          r.status = std::string("error (exit 1): ") + one_line(e.what());
        }
      } else {
        if (code == kExitUsage) {
          usage_failure = true;
          usage_message = msg;
        }
        r.status = "error (exit " + (code >= 0 ? std::to_string(code) : std::string("signal")) + "): " +
                   (msg.empty() ? std::string("the process ended without a message") : msg);
      }
      done[j.index] = 1;
      ++finished;
      report_row(j.index);
      running.erase(running.begin() + static_cast<std::ptrdiff_t>(k));
    }
    if (!any && !running.empty()) ::usleep(20000);
  }
  park_if_interrupted();
  set_abort_hook({});
  if (usage_failure) {
    // A bad option fails every model the same way: stop (exit 2), leaving no empty OUT.
    if (created) fs::remove_all(out, ec);
    return kExitUsage;
  }

  write_csv(out / "summary.csv", rows);
  write_md(out / "summary.md", a.dir, rows);
  const auto ok = std::count_if(rows.begin(), rows.end(), [](const Row& r) { return r.ok; });
  if (!quiet) {
    std::fprintf(stderr, "skewframe: %ld of %zu models ok; summary in %s and %s\n", static_cast<long>(ok), rows.size(),
                 (out / "summary.csv").string().c_str(), (out / "summary.md").string().c_str());
  }
  return ok == static_cast<long>(rows.size()) ? kExitOk : kExitInput;
}

}  // namespace skewframe::cli
