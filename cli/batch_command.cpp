// The `skewframe batch` command (see batch_command.h): lists the mesh and model files of
// a folder, runs the field command on each (quietly, one progress line per model), reads
// each report.json back and writes OUT/summary.csv and OUT/summary.md.
#include "cli/batch_command.h"

#include <algorithm>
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
#include "skewframe/io/output_error.h"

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
  cmd->add_option("-o,--output", a.output, "Output folder: one subfolder per model (its file name with '.' -> '_'), summary.csv, summary.md")->required();
  add_field_options(cmd, a.field, false);
}

int run_batch(const BatchArgs& a) {
  const std::vector<fs::path> models = list_models(a.dir);
  const fs::path out = a.output;
  std::error_code ec;
  const bool created = fs::create_directories(out, ec);
  if (!fs::is_directory(out)) throw OutputError(out.string(), "cannot create the output folder" + (ec ? " (" + ec.message() + ")" : std::string()));

  std::vector<Row> rows;
  std::map<std::string, std::string> folder_owner;  // output subfolder -> model file name
  const bool quiet = a.field.quiet;
  for (std::size_t i = 0; i < models.size(); ++i) {
    const std::string name = models[i].filename().string();
    const std::string folder = folder_name(name);
    Row r;
    r.model = name;
    const auto t0 = std::chrono::steady_clock::now();
    try {
      if (auto it = folder_owner.find(folder); it != folder_owner.end()) {
        throw InputError(models[i].string() + ": its output folder " + (out / folder).string() + " is already that of " + it->second);
      }
      folder_owner[folder] = name;
      FieldArgs fa = a.field;
      fa.input = models[i].string();
      fa.output = (out / folder).string();
      fa.quiet = true;  // no per-iteration lines; batch prints one line per model
      run_field(fa);
      fill_from_report(r, out / folder / "report.json");
      r.status = "ok";
      r.ok = true;
    } catch (const UsageError&) {
      // A bad option fails every model the same way: stop (exit 2), leaving no empty OUT.
      if (created) fs::remove(out, ec);
      throw;
    } catch (...) {
      const std::exception_ptr e = std::current_exception();
      int code = 1;
      try {
        code = report_exception(e);  // prints the one-line message
      } catch (...) {
        std::fprintf(stderr, "skewframe: internal error: unknown exception\n");
      }
      r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      r.time_s = fmt("%.2f", r.seconds);
      r.status = "error (exit " + std::to_string(code) + "): " + error_message(e, code);
    }
    if (!quiet) {
      if (r.ok) {
        std::fprintf(stderr, "[%zu/%zu] %s ... ok, %d %s, %.1f s\n", i + 1, models.size(), name.c_str(), r.facets_n,
                     r.dim_n == 3 ? "tets" : "triangles", r.seconds);
      } else {
        std::fprintf(stderr, "[%zu/%zu] %s ... %s, %.1f s\n", i + 1, models.size(), name.c_str(),
                     r.status.substr(0, r.status.find(')') + 1).c_str(), r.seconds);
      }
    }
    rows.push_back(std::move(r));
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
