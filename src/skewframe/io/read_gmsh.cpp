// gmsh SDK based readers: .msh files (every version gmsh reads) and .geo / CAD files
// (STEP, BREP, IGES through OpenCASCADE) meshed by gmsh. Nodes are renumbered 0-based;
// elements are taken per geometric entity, whose tag becomes the triangle / line tag.
// Points -> corners, lines -> lines, triangles, tets (high-order elements keep their
// corner nodes); other kinds are counted as ignored. gmsh's errors become InputError.
#include <gmsh.h>
#include <stdlib.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <initializer_list>
#include <iostream>
#include <limits>
#include <map>
#include <new>
#include <optional>
#include <set>
#include <sstream>
#include <unordered_map>

#include "skewframe/core/temp_files.h"
#include "skewframe/core/errors.h"
#include "skewframe/io/gmsh_session.h"
#include "skewframe/io/read_mesh.h"

namespace skewframe {

namespace {

// Runs gmsh calls; any exception or logged error becomes an InputError.
void run_gmsh(const GmshSession& session, const std::string& file, const char* verb,
              const std::function<void()>& calls) {
  try {
    calls();
  } catch (const InputError&) {
    throw;
  } catch (const std::bad_alloc&) {
    session.fail(file, verb, "out of memory (does the file declare more data than it holds?)");
  } catch (const std::exception& e) {
    session.fail(file, verb, e.what());
  } catch (...) {
    session.fail(file, verb, "");
  }
  session.throw_on_error(file, verb);
}

// What is kept of an element type: points, lines, triangles and tets (any order, by
// their corner nodes), quads (split into two triangles, add_face in raw_mesh.h); volume
// types other than tets (hexahedra, prisms, pyramids) are counted in ignored_volumes
// (volume), anything else as ignored (dim -1).
struct ElementKind {
  int dim = -1;
  int corners = 0;  // primary nodes we keep
  int nodes = 0;    // nodes per element in gmsh's arrays
  bool volume = false;
};

ElementKind element_kind(int type) {
  std::string name;
  int dim = 0, order = 0, nodes = 0, primary = 0;
  std::vector<double> local;
  gmsh::model::mesh::getElementProperties(type, name, dim, order, nodes, local, primary);
  const bool kept = nodes >= primary && ((dim == 0 && primary == 1) || (dim == 1 && primary == 2) ||
                                        (dim == 2 && (primary == 3 || primary == 4)) || (dim == 3 && primary == 4));
  return {kept ? dim : -1, primary, nodes, dim == 3 && !kept};
}

// Copies the mesh of gmsh's current model.
RawMesh extract_mesh(const std::string& file) {
  RawMesh mesh;
  mesh.source = file;
  std::vector<std::size_t> tags;
  std::vector<double> xyz, param;
  gmsh::model::mesh::getNodes(tags, xyz, param, -1, -1, false, false);
  std::unordered_map<std::size_t, int> index;
  index.reserve(tags.size());
  for (std::size_t i = 0; i < tags.size() && 3 * i + 2 < xyz.size(); ++i) {
    const Vec3 p(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
    if (!p.allFinite())
      throw InputError(file + ": node " + std::to_string(tags[i]) + " has a non-finite coordinate (NaN or Inf)");
    if (index.emplace(tags[i], static_cast<int>(mesh.points.size())).second) mesh.points.push_back(p);
  }

  gmsh::vectorpair entities;
  gmsh::model::getEntities(entities);
  for (const auto& [dim, tag] : entities) {
    std::vector<int> types;
    std::vector<std::vector<std::size_t>> elems, nodes;
    gmsh::model::mesh::getElements(types, elems, nodes, dim, tag);
    for (std::size_t t = 0; t < types.size(); ++t) {
      const ElementKind kind = element_kind(types[t]);
      const std::size_t count = elems[t].size();
      if (kind.dim < 0 || nodes[t].size() != count * kind.nodes) {
        (kind.volume ? mesh.ignored_volumes : mesh.ignored_elements) += count;
        continue;
      }
      for (std::size_t e = 0; e < count; ++e) {
        int v[4] = {0, 0, 0, 0};
        for (int k = 0; k < kind.corners; ++k) {
          const auto it = index.find(nodes[t][e * kind.nodes + k]);
          if (it == index.end())
            throw InputError(file + ": element " + std::to_string(elems[t][e]) + " uses unknown node " +
                             std::to_string(nodes[t][e * kind.nodes + k]));
          v[k] = it->second;
        }
        if (kind.dim == 0) {
          mesh.corners.push_back(v[0]);
        } else if (kind.dim == 1) {
          mesh.lines.push_back({v[0], v[1]});
          mesh.line_tags.push_back(tag);
        } else if (kind.dim == 2) {
          add_face(mesh, v, static_cast<std::size_t>(kind.corners), true, tag);  // a quad: two triangles
        } else {
          mesh.tets.push_back({v[0], v[1], v[2], v[3]});
        }
      }
    }
  }
  return mesh;
}

// A model of its own for one read (the current one while it lives), removed afterwards with any view the file created,
// so that a caller's enclosing GmshSession keeps its current model and views.
class ScopedModel {
 public:
  ScopedModel() {
    gmsh::model::getCurrent(previous_);
    gmsh::view::getTags(views_);
    gmsh::model::add(kName);
  }
  ~ScopedModel() {
    try {
      // gmsh::open() renames the current, empty model after the file: still ours.
      gmsh::model::remove();
      std::vector<int> views;
      gmsh::view::getTags(views);
      for (int v : views)
        if (std::find(views_.begin(), views_.end(), v) == views_.end()) gmsh::view::remove(v);
      std::vector<std::string> models;
      gmsh::model::list(models);
      if (std::find(models.begin(), models.end(), previous_) != models.end())
        gmsh::model::setCurrent(previous_);
    } catch (...) {
    }
  }
  ScopedModel(const ScopedModel&) = delete;
  ScopedModel& operator=(const ScopedModel&) = delete;

 private:
  static constexpr const char* kName = "skewframe_reader";
  std::string previous_;
  std::vector<int> views_;
};

// Restores the size options a read changes (matters inside a caller's session only:
// the outermost session resets every option anyway).
class ScopedOptions {
 public:
  ScopedOptions() {
    for (const char* name : kNames) gmsh::option::getNumber(name, values_.emplace_back());
  }
  ~ScopedOptions() {
    try {
      for (std::size_t i = 0; i < values_.size(); ++i) gmsh::option::setNumber(kNames[i], values_[i]);
    } catch (...) {
    }
  }
  ScopedOptions(const ScopedOptions&) = delete;
  ScopedOptions& operator=(const ScopedOptions&) = delete;

 private:
  static constexpr const char* kNames[] = {"Mesh.MeshSizeMax", "Mesh.MeshSizeMin",
                                           "Mesh.MeshSizeFromPoints"};
  std::vector<double> values_;
};

// OpenCASCADE (gmsh's CAD kernel) prints its own messages on stdout, out of reach of
// gmsh's options: while a CAD read runs, file descriptor 1 goes to a temporary file whose
// text then serves as the error message if the import fails. (Other threads' stdout
// output is diverted too during that time.)
class StdoutCapture {
 public:
  StdoutCapture() {
    std::fflush(stdout);
    std::cout.flush();
    file_ = std::tmpfile();
    saved_ = file_ ? ::dup(1) : -1;
    if (saved_ >= 0 && ::dup2(::fileno(file_), 1) < 0) {
      ::close(saved_);
      saved_ = -1;
    }
  }
  ~StdoutCapture() { finish(); }
  StdoutCapture(const StdoutCapture&) = delete;
  StdoutCapture& operator=(const StdoutCapture&) = delete;

  // Restores stdout; returns the first line worth quoting of what was printed.
  std::string finish() {
    std::string text;
    if (saved_ >= 0) {
      std::fflush(stdout);
      std::cout.flush();
      ::dup2(saved_, 1);
      ::close(saved_);
      saved_ = -1;
      std::rewind(file_);
      char buf[4096];
      text.assign(buf, std::fread(buf, 1, sizeof buf, file_));
    }
    if (file_) std::fclose(file_);
    file_ = nullptr;
    return first_message(text);
  }

 private:
  static std::string first_message(const std::string& text) {
    std::string plain;  // without terminal colour sequences
    for (std::size_t i = 0; i < text.size(); ++i) {
      if (text[i] == '\x1b' && i + 1 < text.size() && text[i + 1] == '[') {
        i += 2;  // ESC [ parameters letter
        while (i < text.size() && !std::isalpha(static_cast<unsigned char>(text[i]))) ++i;
        continue;
      }
      plain += text[i];
    }
    std::istringstream lines(plain);
    std::string line, first;
    while (std::getline(lines, line)) {
      const std::size_t b = line.find_first_not_of("* \t\r"), e = line.find_last_not_of("* \t\r");
      if (b == std::string::npos) continue;
      line = line.substr(b, e - b + 1);
      if (line.find("ERR") != std::string::npos) return line;
      if (first.empty()) first = line;
    }
    return first;
  }

  std::FILE* file_ = nullptr;
  int saved_ = -1;
};

bool is_cad_file(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  for (const char* e : {".step", ".stp", ".brep", ".iges", ".igs"})
    if (ext == e) return true;
  return false;
}

// A uniquely named temporary file ending in `ext` (".geo", ".msh"), holding `content`,
// removed when it goes out of scope.
class TempFile {
 public:
  TempFile(const std::string& content, const std::string& ext) {
    std::error_code ec;
    const std::filesystem::path dir = std::filesystem::temp_directory_path(ec);
    if (ec) {
      const char* env = std::getenv("TMPDIR");
      throw InputError("cannot create a temporary " + ext + " file in " + (env ? env : "/tmp") + ": " + ec.message());
    }
    std::string templ = (dir / ("skewframe-XXXXXX" + ext)).string();
    const int fd = mkstemps(templ.data(), static_cast<int>(ext.size()));
    if (fd < 0) throw InputError("cannot create a temporary " + ext + " file in " + dir.string() + ": " + std::strerror(errno));
    path_ = templ;
    register_temp_file(path_);  // removed by an interrupt too
    const char* p = content.data();
    std::size_t left = content.size();
    while (left > 0) {
      const ssize_t n = ::write(fd, p, left);
      if (n <= 0) break;
      p += n;
      left -= static_cast<std::size_t>(n);
    }
    ::close(fd);
    if (left > 0) {
      std::error_code ec;
      std::filesystem::remove(path_, ec);
      unregister_temp_file(path_);
      throw InputError(path_ + ": cannot write the temporary " + ext + " file (disk full?)");
    }
  }
  ~TempFile() {
    std::error_code ec;
    std::filesystem::remove(path_, ec);
    unregister_temp_file(path_);
  }
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

void replace_all(std::string& s, const std::string& from, const std::string& to) {
  if (from.empty()) return;
  for (std::size_t pos = s.find(from); pos != std::string::npos; pos = s.find(from, pos + to.size()))
    s.replace(pos, from.size(), to);
}

// Counts declared by a .msh file, checked against its size before gmsh sees it: gmsh
// allocates what the section headers declare, so a 200-byte file declaring 1e8 nodes
// would take gigabytes. Checked: the counts on the first line of $Nodes, $Elements,
// $Entities, $PartitionedEntities, $PhysicalNames, $Periodic and $*Data (ASCII, and the
// ASCII counts of binary 2.2 files; the binary 4.x headers too). Each declared item
// needs at least 2 bytes (ASCII) or 8 bytes (binary) of what follows. An MSH 1.0 file
// (first line $NOD) has no header; its sections are walked by MshWalker.
struct MshHeader {
  bool found = false;  // a $MeshFormat header
  double version = 0;
  bool binary = false, swap = false;
  std::size_t dsize = 8;
};

MshHeader check_msh_counts(const std::string& path, const std::string& data) {
  struct Line {
    std::size_t begin, end;  // [begin, end) without the newline (and a trailing CR)
  };
  auto line_at = [&](std::size_t pos) {
    std::size_t e = data.find('\n', pos);
    if (e == std::string::npos) e = data.size();
    std::size_t t = e;
    while (t > pos && (data[t - 1] == '\r' || data[t - 1] == ' ' || data[t - 1] == '\t')) --t;
    return Line{pos, t};
  };
  auto text = [&](const Line& l) { return std::string_view(data).substr(l.begin, l.end - l.begin); };
  auto next_line = [&](const Line& l) {
    const std::size_t e = data.find('\n', l.end);
    return e == std::string::npos ? data.size() : e + 1;
  };
  auto line_number = [&](std::size_t pos) {
    return 1 + static_cast<long long>(std::count(data.begin(), data.begin() + static_cast<long>(pos), '\n'));
  };
  if (data.find_first_not_of(" \t\r\n") == std::string::npos) throw InputError(path + ": file is empty (only blanks)");
  // gmsh decides from the first line alone how to read a .msh file: as a mesh if it
  // starts with $MeshFormat (or $NOD / $NOE: MSH 1.0), else as a .geo script, which
  // may run commands (SystemCall). Only meshes go on.
  const Line first = line_at(0);
  const std::string_view head = text(first);
  std::size_t formats = 0;
  for (std::size_t p = data.find("$MeshFormat"); p != std::string::npos; p = data.find("$MeshFormat", p + 1)) ++formats;
  if (head.substr(0, 4) == "$NOD" || head.substr(0, 4) == "$NOE") {
    if (formats > 0) throw InputError(path + ": an MSH 1.0 file ($NOD) with a $MeshFormat section");
    return {};
  }
  // $Comments first: gmsh reads the file as a mesh too, from its $MeshFormat on.
  if (head.substr(0, 11) != "$MeshFormat" && head.substr(0, 9) != "$Comments")
    throw InputError(path + ": not a gmsh mesh: the first line must be $MeshFormat (or $NOD for MSH 1.0), got '" +
                     detail::printable(head.substr(0, 40)) + "'");
  if (formats == 0) throw InputError(path + ": no $MeshFormat header");
  // gmsh writes the header again before views it appends; gmsh's 2.x reader takes each
  // header it meets (version, binary, byte order): every one must be the first one.
  const std::size_t header = data.find("$MeshFormat");
  const Line fmt = line_at(next_line(line_at(header)));
  auto header_bytes = [&](std::size_t at) {  // the format line and the 4 bytes after it
    const Line f = line_at(next_line(line_at(at)));
    const std::size_t b = std::min(next_line(f), f.begin + 255);
    return std::string(text(f)) + "|" + data.substr(std::min(b, data.size()), 4);
  };
  const std::string first_header = header_bytes(header);
  for (std::size_t p = header; p != std::string::npos; p = data.find("$MeshFormat", p + 1)) {
    if (p > 0 && data[p - 1] != '\n')
      throw InputError(path + ": line " + std::to_string(line_number(p)) + ": $MeshFormat does not start its line");
    if (header_bytes(p) != first_header)
      throw InputError(path + ": line " + std::to_string(line_number(p)) +
                       ": a $MeshFormat header unlike the first one (another version, type or byte order)");
  }
  double version = 0;
  int file_type = 0, data_size = 8;
  {
    std::istringstream is{std::string(text(fmt))};
    if (!(is >> version >> file_type >> data_size))
      throw InputError(path + ": line " + std::to_string(line_number(fmt.begin)) +
                       ": expected 'version file-type data-size' after $MeshFormat");
  }
  const bool binary = file_type != 0;
  const bool v4 = version >= 4;
  bool swap = false;
  if (binary) {
    const std::size_t p = std::min(next_line(fmt), fmt.begin + 255);  // after gmsh's fgets
    if (p + 4 <= data.size()) {
      std::uint32_t one = 0;
      std::memcpy(&one, data.data() + p, 4);
      swap = one != 1;  // as gmsh decides it: any other value swaps every binary value
    }
  }
  const std::size_t dsize = data_size == 4 ? 4 : 8;
  auto fail_count = [&](std::size_t pos, const std::string& section, unsigned long long n, const char* what) {
    throw InputError(path + ": line " + std::to_string(line_number(pos)) + ": " + section + " declares " +
                     std::to_string(n) + " " + what + ", more than the rest of the file can hold (truncated file?)");
  };
  static const char* const kSections[] = {"$Nodes", "$Elements", "$Entities", "$PartitionedEntities",
                                          "$PhysicalNames", "$Periodic", "$NodeData", "$ElementData",
                                          "$ElementNodeData", "$GhostElements", "$Parametrizations",
                                          "$ParametricNodes"};
  for (std::size_t pos = 0; pos < data.size();) {
    const Line l = line_at(pos);
    pos = next_line(l);
    if (l.end == l.begin || data[l.begin] != '$') continue;
    std::string_view name = text(l);
    // gmsh takes any line starting with these (it compares their first letters only).
    for (const char* k : {"$Nodes", "$Elements", "$ParametricNodes"})
      if (name.substr(0, std::strlen(k)) == k) name = k;
    if (std::find_if(std::begin(kSections), std::end(kSections), [&](const char* k) { return name == k; }) ==
        std::end(kSections))
      continue;
    const std::size_t left = data.size() - std::min(pos, data.size());
    const bool binary_header = binary && v4 && (name == "$Nodes" || name == "$Elements" || name == "$Entities" ||
                                                name == "$PartitionedEntities" || name == "$GhostElements");
    std::vector<unsigned long long> counts;
    if (binary_header) {
      // numEntityBlocks numItems minTag maxTag ($Entities: four counts), as size_t.
      const std::size_t k = name == "$Entities" ? 4 : 2;
      for (std::size_t i = 0; i < k && pos + (i + 1) * dsize <= data.size(); ++i) {
        unsigned char b[8] = {};
        std::memcpy(b, data.data() + pos + i * dsize, dsize);
        if (swap) std::reverse(b, b + dsize);
        unsigned long long v = 0;
        for (std::size_t j = dsize; j-- > 0;) v = (v << 8) | b[j];
        counts.push_back(v);
      }
    } else {
      // gmsh reads the count of these with sscanf("%d") from the next line: anything
      // else there leaves it with an undefined count (gigabytes allocated, or a crash).
      const std::string_view count_line = text(line_at(pos));
      const std::size_t first_char = count_line.find_first_not_of(" \t");
      const bool numbered = name == "$Nodes" || name == "$Elements" || name == "$ParametricNodes";
      if (numbered && (first_char == std::string_view::npos || !std::isdigit(static_cast<unsigned char>(count_line[first_char]))))
        throw InputError(path + ": line " + std::to_string(line_number(pos)) + ": " + std::string(name) +
                         ": expected a count on the line after it, got '" + detail::printable(count_line) + "'");
      std::istringstream is{std::string(count_line)};
      for (std::string tok; counts.size() < 4 && is >> tok;) {
        // As gmsh's sscanf("%d") reads it: the leading digits (binary bytes may follow).
        const std::size_t digits = std::min(tok.find_first_not_of("0123456789"), tok.size());
        if (digits == 0) break;
        counts.push_back(digits > 19 ? ~0ULL : std::stoull(tok.substr(0, digits)));
        if (digits < tok.size()) break;
      }
      if (!v4 || name == "$PhysicalNames" || name == "$Periodic" || name == "$NodeData" ||
          name == "$ElementData" || name == "$ElementNodeData")
        counts.resize(std::min<std::size_t>(counts.size(), 1));  // one count
      else if (name != "$Entities" && name != "$PartitionedEntities")
        counts.resize(std::min<std::size_t>(counts.size(), 2));  // blocks, items (then tags)
    }
    const std::size_t per_item = binary ? 8 : 2;
    for (std::size_t i = 0; i < counts.size(); ++i) {
      const bool blocks = v4 && counts.size() >= 2 && i == 0 && name != "$Entities" && name != "$PartitionedEntities";
      const char* what = blocks ? "entity blocks"
                         : name == "$Nodes" ? "nodes"
                         : name == "$Elements" ? "elements"
                         : name == "$Entities" ? "entities"
                                               : "entries";
      if (counts[i] > left / per_item) fail_count(binary_header ? l.begin : pos, std::string(name), counts[i], what);
    }
  }
  return {true, version, binary, swap, dsize};
}

// Walks the $Entities, $Nodes ($ParametricNodes) and $Elements sections before gmsh
// reads them, because gmsh 4.8's .msh readers trust what a file declares:
//  - every count gmsh allocates for (physical and bounding tags of entities, nodes and
//    elements per block) must fit in the bytes left;
//  - in 4.x the blocks must hold exactly the node and element totals of the section
//    header (gmsh fills arrays of the declared total with what the blocks hold, and
//    wrote past their end: tests/io/fuzz_regressions/msh-heapwrite-*.msh);
//  - node tags, and every node an element uses, must be a declared node tag within
//    0..2147483647 (gmsh looks nodes up by an int index into its node array: a larger
//    tag wraps to a negative index);
//  - numbers are read as gmsh's fscanf reads them, so that the walk and gmsh's read
//    see the same values;
//  - 2.x element tags in the layout gmsh writes (partitions), known element types of
//    order 1 or more, parametric nodes of dimension 0..3;
//  - one node and one element section at most.
// Each rule answers a crash of gmsh 4.8 found by fuzzing (tests/io/fuzz_regressions/).
// Versions 1.0 (no $MeshFormat), 2.x and 4.x, ASCII and binary (either byte order).
// Binary 4.0 and 3.0 files, which gmsh writes no more, are refused: they cannot be
// checked. Needs a GmshSession (element types' node counts).
class MshWalker {
 public:
  MshWalker(const std::string& path, const std::string& data, bool binary, bool swap, std::size_t dsize)
      : path_(path), data_(data), binary_(binary), swap_(swap), dsize_(dsize) {}

  // `version` 0: an MSH 1.0 file (no $MeshFormat).
  void walk(double version) {
    if (version < 3) {
      // gmsh's 1.0 / 2.x reader: nodes in a section whose line starts with $NO ($NOD,
      // $NOE), $Nodes or $ParametricNodes, elements in $ELM or $Elements.
      v_ = version <= 1.0 ? 1 : 2;
      version_ = version;
      each("$NO", &MshWalker::nodes_2);
      each("$Nodes", &MshWalker::nodes_2);
      each("$ParametricNodes", &MshWalker::parametric_nodes_2);
      at_most_one({"$NO", "$Nodes", "$ParametricNodes"}, "node");
      each("$ELM", &MshWalker::elements_2);
      each("$Elements", &MshWalker::elements_2);
      at_most_one({"$ELM", "$Elements"}, "element");
    } else if (version < 4) {
      refuse("MSH 3");
    } else {
      v_ = version >= 4.1 ? 41 : 40;
      if (v_ == 40 && binary_) refuse("binary MSH 4.0");
      if (v_ == 41) each("$Entities", &MshWalker::entities);
      each("$Nodes", &MshWalker::nodes_4);
      at_most_one({"$Nodes"}, "node");
      each("$Elements", &MshWalker::elements_4);
      at_most_one({"$Elements"}, "element");
    }
  }

 private:
  static constexpr unsigned long long kMaxTag = 2147483647ULL;

  [[noreturn]] void refuse(const std::string& format) const {
    throw InputError(path_ + ": " + format +
                     " files are not read (save the mesh as MSH 4.1 or 2.2, e.g. gmsh FILE -save -format msh41)");
  }

  // Walks every section gmsh could take for `name`, from the line after it. gmsh
  // compares the first letters of a line only ("$NodesXY" is $Nodes) and reads lines in
  // chunks of 255 characters, so any occurrence counts, not only at a line start.
  void each(const char* name, void (MshWalker::*walker)()) {
    const std::string key = name;
    for (std::size_t p = data_.find(key); p != std::string::npos; p = data_.find(key, p + 1)) {
      const std::size_t e = data_.find('\n', p);
      if (e == std::string::npos) return;
      std::size_t t = p;  // the name, for messages
      while (t < e && t - p < 24 && static_cast<unsigned char>(data_[t]) > ' ') ++t;
      section_ = detail::printable(std::string_view(data_).substr(p, t - p));
      ++sections_[key];
      pos_ = std::min(e + 1, p + 255);  // gmsh's fgets reads 255 characters at most
      (this->*walker)();
    }
  }

  // gmsh reads a second node or element section over the first: one at most.
  void at_most_one(std::initializer_list<const char*> names, const char* what) {
    int n = 0;
    for (const char* k : names) n += sections_[k];
    if (n > 1)
      throw InputError(path_ + ": " + std::to_string(n) + " " + what + " sections (" + *names.begin() +
                       (names.size() > 1 ? " and the like" : "") +
                       "), one expected (gmsh would read the mesh twice: a view appended with its mesh? save the "
                       "mesh alone)");
  }

  [[noreturn]] void fail(const std::string& problem) const {
    std::string where = path_ + ": ";
    if (!binary_) where += "line " + std::to_string(line()) + ": ";
    throw InputError(where + section_ + ": " + problem);
  }

  long long line() const {
    return 1 + std::count(data_.begin(), data_.begin() + static_cast<long>(std::min(pos_, data_.size())), '\n');
  }

  std::size_t left() const { return pos_ < data_.size() ? data_.size() - pos_ : 0; }

  std::string_view token() {
    while (pos_ < data_.size() && static_cast<unsigned char>(data_[pos_]) <= ' ') ++pos_;
    const std::size_t b = pos_;
    while (pos_ < data_.size() && static_cast<unsigned char>(data_[pos_]) > ' ') ++pos_;
    if (b == pos_) fail("unexpected end of file (truncated file?)");
    return std::string_view(data_).substr(b, pos_ - b);
  }

  unsigned long long raw(std::size_t width) {
    if (left() < width) fail("unexpected end of file in binary data (truncated file?)");
    unsigned char b[8] = {};
    std::memcpy(b, data_.data() + pos_, width);
    pos_ += width;
    if (swap_) std::reverse(b, b + width);
    unsigned long long v = 0;
    for (std::size_t j = width; j-- > 0;) v = (v << 8) | b[j];
    return v;
  }

  // ASCII numbers are read as gmsh's fscanf reads them ("%d", "%zu": strtoll; "%lf":
  // strtod), not as whitespace-separated tokens: "0.5-3" is two numbers to gmsh, and
  // reading it as one would leave the walk out of step with gmsh's read.
  long long ascii_integer(const char* what) {
    long long v = 0;
    scan(what, "an integer", [&v](const char* p, char** end) { v = std::strtoll(p, end, 10); });
    return v;
  }

  void ascii_double(const char* what) {
    scan(what, "a number", [](const char* p, char** end) { std::strtod(p, end); });
  }

  // Skips blanks as fscanf does, then converts with `convert` (which sets its end).
  template <class Convert>
  void scan(const char* what, const char* kind, Convert convert) {
    while (pos_ < data_.size() && std::isspace(static_cast<unsigned char>(data_[pos_]))) ++pos_;
    if (pos_ >= data_.size()) fail("unexpected end of file (truncated file?)");
    const char* begin = data_.c_str() + pos_;
    char* end = nullptr;
    convert(begin, &end);
    if (end == begin) {
      std::size_t e = pos_;
      while (e < data_.size() && e - pos_ < 24 && static_cast<unsigned char>(data_[e]) > ' ') ++e;
      fail(std::string("expected ") + kind + " (" + what + "), got '" +
           detail::printable(std::string_view(data_).substr(pos_, e - pos_)) + "'");
    }
    pos_ += static_cast<std::size_t>(end - begin);
  }

  // A node tag on a 4.x element line: gmsh parses the line with sscanf("%zu %[0-9- ]"),
  // which reads "2-3" as 2 and then -3 (a wrapped tag): only plain digits are taken.
  long long line_integer(const char* what) {
    const std::string_view t = token();
    if (t.find_first_not_of("0123456789") != std::string_view::npos || t.size() > 18)
      fail(std::string("expected an unsigned integer (") + what + "), got '" + detail::printable(t) + "'");
    long long v = 0;
    std::from_chars(t.data(), t.data() + t.size(), v);
    return v;
  }

  // An int field (binary: 4 bytes).
  long long integer(const char* what) {
    if (binary_) return static_cast<std::int32_t>(static_cast<std::uint32_t>(raw(4)));
    return ascii_integer(what);
  }

  // A size_t field of 4.x (binary: data-size bytes).
  unsigned long long size_field(const char* what) {
    if (binary_) return raw(dsize_);
    const long long v = ascii_integer(what);
    if (v < 0) fail(std::string("negative ") + what + " " + std::to_string(v));
    return static_cast<unsigned long long>(v);
  }

  // A count of `what` whose items take at least `bytes` each (binary) or 2 (ASCII).
  unsigned long long count(const char* what, std::size_t bytes, bool size_t_field = true) {
    unsigned long long n = 0;
    if (binary_) {
      n = raw(size_t_field ? dsize_ : 4);
      if (!size_t_field && n > 0x7fffffffULL) fail(std::string("negative ") + what + " count");
    } else {
      const long long v = ascii_integer(what);
      if (v < 0) fail(std::string("negative ") + what + " count " + std::to_string(v));
      n = static_cast<unsigned long long>(v);
    }
    const std::size_t each = binary_ ? std::max<std::size_t>(bytes, 1) : 2;
    if (n > left() / each)
      fail(std::to_string(n) + " " + what + " declared, more than the rest of the file can hold (truncated file?)");
    return n;
  }

  // n integers of `width` bytes (binary) or as fscanf reads them (ASCII).
  void skip_ints(unsigned long long n, std::size_t width) {
    if (binary_) {
      if (n > left() / width) fail("unexpected end of file in binary data (truncated file?)");
      pos_ += static_cast<std::size_t>(n) * width;
    } else {
      for (unsigned long long i = 0; i < n; ++i) ascii_integer("tag");
    }
  }

  // n doubles (binary: 8 bytes each).
  void skip_doubles(unsigned long long n) {
    if (binary_) {
      if (n > left() / 8) fail("unexpected end of file in binary data (truncated file?)");
      pos_ += static_cast<std::size_t>(n) * 8;
    } else {
      for (unsigned long long i = 0; i < n; ++i) ascii_double("coordinate");
    }
  }

  // ---- node tags

  void check_tag(long long tag, const char* what) const {
    if (tag < 0 || static_cast<unsigned long long>(tag) > kMaxTag)
      fail(std::string(what) + " tag " + std::to_string(tag) + " out of range (0 to 2147483647)");
  }

  void add_node(long long tag) {
    check_tag(tag, "node");
    node_tags_.push_back(static_cast<std::uint32_t>(tag));
    sorted_ = false;
  }

  void check_node_use(long long element, long long node) {
    if (!sorted_) {
      std::sort(node_tags_.begin(), node_tags_.end());
      node_tags_.erase(std::unique(node_tags_.begin(), node_tags_.end()), node_tags_.end());
      sorted_ = true;
    }
    if (node < 0 || static_cast<unsigned long long>(node) > kMaxTag ||
        !std::binary_search(node_tags_.begin(), node_tags_.end(), static_cast<std::uint32_t>(node)))
      fail("element " + std::to_string(element) + " uses node " + std::to_string(node) +
           ", which is not a node of the file");
  }

  static long long as_signed(unsigned long long v) {
    return v > static_cast<unsigned long long>(std::numeric_limits<long long>::max()) ? -1 : static_cast<long long>(v);
  }

  int nodes_per_element(long long type) {
    std::string name;
    int dim = 0, order = 0, nodes = 0, primary = 0;
    std::vector<double> local;
    try {
      if (type > 0 && type <= 1000)
        gmsh::model::mesh::getElementProperties(static_cast<int>(type), name, dim, order, nodes, local, primary);
    } catch (...) {
      nodes = 0;
    }
    if (type <= 0 || type > 1000 || nodes <= 0) fail("unknown element type " + std::to_string(type));
    // Zero-order elements ("Line 1": one node, two corners) make gmsh 4.8 dereference
    // a null element; no mesh writer uses them.
    if (nodes < primary || (order < 1 && dim != 0))
      fail("element type " + std::to_string(type) + " (" + name + ") is not read");
    return nodes;
  }

  // ---- 4.x

  void entities() {
    unsigned long long n[4];
    for (int d = 0; d < 4; ++d) n[d] = count("entities", 4 + 3 * 8 + dsize_);
    for (int d = 0; d < 4; ++d) {
      for (unsigned long long i = 0; i < n[d]; ++i) {
        integer("entity tag");
        skip_doubles(d == 0 ? 3 : 6);
        skip_ints(count("physical tags", 4), 4);
        if (d > 0) skip_ints(count("bounding entities", 4), 4);
      }
    }
  }

  // 4.1: blocks total min-tag max-tag; per block: dim tag parametric n, n tags, then n
  // coordinate tuples. 4.0 (ASCII): blocks total; per block: tag dim parametric n, then
  // n lines "tag x y z [u [v]]".
  void nodes_4() {
    const unsigned long long blocks = count("node blocks", 3 * 4 + dsize_);
    const unsigned long long total = count("nodes", dsize_ + 3 * 8);
    if (v_ == 41) skip_ints(2, dsize_);  // min and max tag
    unsigned long long seen = 0;
    for (unsigned long long b = 0; b < blocks; ++b) {
      long long dim = integer("entity dimension");
      long long tag = integer("entity tag");
      if (v_ == 40) std::swap(dim, tag);
      const long long parametric = integer("parametric flag");
      if (dim < 0 || dim > 3) fail("entity dimension " + std::to_string(dim) + " (expected 0 to 3)");
      const std::size_t coords = 3 + (parametric ? static_cast<std::size_t>(dim) : 0);
      const unsigned long long n = count("nodes in a block", dsize_ + coords * 8);
      if (n > total - seen)
        fail("the node blocks hold more nodes than the " + std::to_string(total) + " the section declares");
      seen += n;
      if (v_ == 41) {
        for (unsigned long long i = 0; i < n; ++i) add_node(as_signed(size_field("node tag")));
        skip_doubles(n * coords);
      } else {
        for (unsigned long long i = 0; i < n; ++i) {
          add_node(as_signed(size_field("node tag")));
          skip_doubles(coords);
        }
      }
    }
    if (seen != total)
      fail("the node blocks hold " + std::to_string(seen) + " nodes, the section declares " + std::to_string(total));
  }

  // Per block: dim tag type n (4.0: tag dim type n); per element: its tag and node tags
  // (ASCII: one element per line, as gmsh reads them).
  void elements_4() {
    const unsigned long long blocks = count("element blocks", 3 * 4 + dsize_);
    const unsigned long long total = count("elements", 2 * dsize_);
    if (v_ == 41) skip_ints(2, dsize_);
    unsigned long long seen = 0;
    for (unsigned long long b = 0; b < blocks; ++b) {
      integer("entity dimension");
      integer("entity tag");
      const int nodes = nodes_per_element(integer("element type"));
      const unsigned long long n = count("elements in a block", (1 + nodes) * dsize_);
      if (n > total - seen)
        fail("the element blocks hold more elements than the " + std::to_string(total) + " the section declares");
      seen += n;
      for (unsigned long long e = 0; e < n; ++e) {
        const long long element = as_signed(size_field("element tag"));
        check_tag(element, "element");
        for (int k = 0; k < nodes; ++k) {
          const std::size_t from = pos_;
          const long long node = binary_ ? as_signed(size_field("node tag")) : line_integer("node tag");
          if (!binary_ && std::memchr(data_.data() + from, '\n', pos_ - from))
            fail("element " + std::to_string(element) + ": expected its " + std::to_string(nodes) +
                 " node tags on its line");
          check_node_use(element, node);
        }
      }
    }
    if (seen != total)
      fail("the element blocks hold " + std::to_string(seen) + " elements, the section declares " +
           std::to_string(total));
  }

  // ---- 2.x and 1.0

  // The count line of a 2.x section, which gmsh reads with fgets (255 characters at
  // most) and sscanf("%d"), going on after what fgets took.
  long long count_line(const char* what) {
    const std::size_t start = pos_;
    const bool was = binary_;
    binary_ = false;
    const long long n = ascii_integer(what);
    binary_ = was;
    if (n < 0) fail(std::string("negative ") + what + " " + std::to_string(n));
    const std::size_t e = data_.find('\n', start);
    pos_ = std::min(e == std::string::npos ? data_.size() : e + 1, start + 255);
    return n;
  }

  // N, then per node: tag x y z (binary: int32 and three doubles).
  void nodes_2() {
    const long long n = count_line("node count");
    const std::size_t bytes = binary_ ? 4 + 3 * 8 : 8;
    if (static_cast<unsigned long long>(n) > left() / bytes)
      fail(std::to_string(n) + " nodes declared, more than the rest of the file can hold (truncated file?)");
    for (long long i = 0; i < n; ++i) {
      add_node(integer("node tag"));
      skip_doubles(3);
    }
  }

  // N, then per node: tag x y z dim entity, u if dim is 1, u v if dim is 2.
  void parametric_nodes_2() {
    const long long n = count_line("node count");
    const std::size_t bytes = binary_ ? 4 + 3 * 8 + 8 : 12;
    if (static_cast<unsigned long long>(n) > left() / bytes)
      fail(std::to_string(n) + " nodes declared, more than the rest of the file can hold (truncated file?)");
    for (long long i = 0; i < n; ++i) {
      add_node(integer("node tag"));
      skip_doubles(3);
      const long long dim = integer("entity dimension");
      // gmsh creates no node for another dimension, and later dereferences it.
      if (dim < 0 || dim > 3) fail("entity dimension " + std::to_string(dim) + " (expected 0 to 3)");
      integer("entity tag");
      if (dim == 1 || dim == 2) skip_doubles(static_cast<unsigned long long>(dim));
    }
  }

  // The tags of a 2.x element: physical, elementary, then in 2.2 the partition count
  // and the partitions (owner, then ghosts as negative ids), in 2.0 / 2.1 the partition.
  // gmsh takes further tags as parent or domain elements and rebuilds partitions from
  // these ids without checking them (a SEGV in PartitionUsingThisSplit on ghost
  // partition 0), and asserts that a parent exists, so only tags of that layout, with
  // ids 1..100000, are taken.
  void element_tags_2(long long element, unsigned long long n) {
    if (n <= 2) return skip_ints(n, 4);
    skip_ints(2, 4);
    auto bad = [&](const std::string& why) {
      fail("element " + std::to_string(element) + ": " + why + " (its tags: physical, elementary" +
           (version_ >= 2.2 ? ", partition count, partitions)" : ", partition)"));
    };
    constexpr long long kMaxPartition = 100000;
    const long long third = integer("element tag");
    if (version_ < 2.2) {
      if (n > 3) bad(std::to_string(n) + " tags");
      if (third < 0 || third > kMaxPartition) bad("partition " + std::to_string(third));
      return;
    }
    if (n == 3) {  // a third tag alone: ignored in ASCII, a parent element in binary files
      if (binary_ && third != 0) bad("a third tag of " + std::to_string(third) + " (read as a parent element)");
      return;
    }
    if (third < 1 || static_cast<unsigned long long>(third) != n - 3)
      bad(std::to_string(n) + " tags with a partition count of " + std::to_string(third));
    for (long long k = 0; k < third; ++k) {
      const long long id = integer("partition");
      if (k == 0 ? id < 1 || id > kMaxPartition : id > -1 || id < -kMaxPartition)
        bad((k == 0 ? "owner partition " : "ghost partition ") + std::to_string(id));
      const auto part = static_cast<std::size_t>(k == 0 ? id : -id);
      if (part >= owned_.size()) owned_.resize(part + 1, 0);
      if (k == 0) owned_[part] = 1;
      else if (owned_[part] == 0) owned_[part] = 2;  // a ghost partition, owner unknown yet
    }
    ++partitioned_;
  }

  // Partitions as gmsh writes them, which its conversion of 2.2 partitions needs (it
  // read freed memory otherwise): every element in a partition, and partitions 1..P
  // each owning an element.
  void check_partitions_2(long long elements) {
    if (partitioned_ == 0) return;
    if (partitioned_ != elements)
      fail(std::to_string(partitioned_) + " of the " + std::to_string(elements) +
           " elements have partition tags (all or none expected)");
    for (std::size_t p = 1; p < owned_.size(); ++p)
      if (owned_[p] != 1) fail("partition " + std::to_string(p) + " owns no element");
  }

  // ASCII: per element "tag type ntags tags... nodes..." (1.0: "tag type physical
  // elementary node-count nodes..."). Binary: blocks of int32
  // (type, count, ntags), then per element tag, tags, nodes.
  void elements_2() {
    const long long total = count_line("element count");
    if (!binary_) {
      if (static_cast<unsigned long long>(total) > left() / 8)
        fail(std::to_string(total) + " elements declared, more than the rest of the file can hold (truncated file?)");
      for (long long i = 0; i < total; ++i) {
        const long long element = integer("element tag");
        const int nodes = nodes_per_element(integer("element type"));
        if (v_ == 1) {  // physical elementary node-count
          skip_ints(2, 4);
          const long long declared = integer("node count");
          if (declared != nodes)
            fail("element " + std::to_string(element) + " declares " + std::to_string(declared) +
                 " nodes, its type has " + std::to_string(nodes));
        } else {
          element_tags_2(element, count("element tags", 2));
        }
        for (int k = 0; k < nodes; ++k) check_node_use(element, integer("node tag"));
      }
      if (v_ == 2) check_partitions_2(total);
      return;
    }
    long long seen = 0;
    while (seen < total) {
      const int nodes = nodes_per_element(integer("element type"));
      const unsigned long long n = count("elements in a block", 4 * (1 + nodes), false);
      const unsigned long long tags = count("element tags", 4, false);
      if (n == 0) fail("empty element block");
      if (n > left() / (4 * (1 + tags + nodes)))
        fail(std::to_string(n) + " elements declared in a block, more than the rest of the file can hold (truncated file?)");
      for (unsigned long long e = 0; e < n; ++e) {
        const long long element = integer("element tag");
        element_tags_2(element, tags);
        for (int k = 0; k < nodes; ++k) check_node_use(element, integer("node tag"));
      }
      seen += static_cast<long long>(n);
    }
    check_partitions_2(total);
  }

  const std::string& path_;
  const std::string& data_;
  bool binary_, swap_;
  std::size_t dsize_;
  std::size_t pos_ = 0;
  std::string section_;
  int v_ = 0;  // 1, 2, 40 or 41
  double version_ = 0;
  long long partitioned_ = 0;        // 2.x elements with partition tags
  std::vector<unsigned char> owned_;  // per partition id: 1 owns an element, 2 ghost only
  std::map<std::string, int> sections_;
  std::vector<std::uint32_t> node_tags_;
  bool sorted_ = true;
};

}  // namespace

namespace {

// The bytes gmsh reads: the file as checked, with its post-processing sections
// ($NodeData, $ElementData, $ElementNodeData, $InterpolationScheme) renamed out of
// gmsh's sight. skewframe uses none of them, and gmsh 4.8's reader of them (PView)
// overflows its buffers on bad input (fuzz finding: heap corruption).
std::string mesh_sections_only(std::string data) {
  for (const char* name : {"$NodeData", "$ElementData", "$ElementNodeData", "$InterpolationScheme", "$EndNodeData",
                           "$EndElementData", "$EndElementNodeData", "$EndInterpolationScheme"})
    for (std::size_t p = data.find(name); p != std::string::npos; p = data.find(name, p + 1)) data[p] = '#';
  return data;
}

}  // namespace

RawMesh read_msh(const std::string& path) {
  check_input_file(path);
  const std::string data = read_file_contents(path);
  const MshHeader header = check_msh_counts(path, data);
  GmshSession session;
  RawMesh mesh;
  // gmsh reads a private copy: exactly the bytes checked here (the file may change
  // meanwhile), without the sections skewframe does not use.
  std::optional<TempFile> copy;
  try {
    run_gmsh(session, path, "read", [&] {
      const ScopedModel model;
      MshWalker(path, data, header.binary, header.swap, header.dsize).walk(header.found ? header.version : 0);
      copy.emplace(mesh_sections_only(data), ".msh");
      gmsh::open(copy->path());
      mesh = extract_mesh(path);
    });
  } catch (const InputError& e) {
    if (!copy) throw;
    std::string msg = e.what();  // gmsh's messages name the copy
    replace_all(msg, copy->path(), path);
    throw InputError(msg);
  }
  return mesh;
}

// Element sizes of gmsh's meshes at target edge length h, measured on a unit cube and a
// unit square (Mesh.MeshSizeMax = h, MeshSizeMin = h / 4): a tet holds ~0.2 h^3, a
// triangle ~0.45 h^2.
constexpr double kTetVolume = 0.2, kTriangleArea = 0.45;

// The rule text of the budget's two bounds.
std::string budget_rule(bool too_many) {
  return too_many ? "the budget of " + std::to_string(kCadMaxElements) + " elements"
                  : "the floor of " + std::to_string(kCadMinElements) + " elements";
}

CadSize default_cad_size(int dim, double measure, double diagonal, double shortest_curve) {
  CadSize c{diagonal / 40, "1/40 of the bounding box diagonal"};
  if (shortest_curve > 0 && shortest_curve / 2 < c.size) c = {shortest_curve / 2, "half the shortest model curve"};
  if (measure > 0) {
    const double unit = dim == 3 ? kTetVolume : kTriangleArea;
    auto size_for = [&](double elements) { return std::pow(measure / (unit * elements), 1.0 / dim); };
    const double finest = size_for(kCadMaxElements), coarsest = size_for(kCadMinElements);
    if (c.size < finest) c = {finest, budget_rule(true)};
    else if (c.size > coarsest) c = {coarsest, budget_rule(false)};
  }
  return c;
}

namespace {

// The model's volume (dim 3) or area (dim 2), from OpenCASCADE (0 when it does not
// know it: entities read from a STEP file by gmsh::open are not always in its OCC
// model), and its shortest curve, by the diagonal of the curve's bounding box (exact
// for a segment, a lower bound otherwise). `occ` false (a .geo file, maybe of the
// built-in kernel, where asking OpenCASCADE logs an error): the measure is 0.
std::pair<double, double> cad_measures(int dim, bool occ) {
  double measure = 0, shortest = 0;
  gmsh::vectorpair ents, curves;
  gmsh::model::getEntities(ents, dim);
  if (occ) try {
    for (const auto& [d, tag] : ents) {
      double m = 0;
      gmsh::model::occ::getMass(d, tag, m);
      measure += std::abs(m);
    }
  } catch (...) {
    measure = 0;
  }
  gmsh::model::getEntities(curves, 1);
  for (const auto& [d, tag] : curves) {
    double x0, y0, z0, x1, y1, z1;
    gmsh::model::getBoundingBox(d, tag, x0, y0, z0, x1, y1, z1);
    const double len = std::sqrt((x1 - x0) * (x1 - x0) + (y1 - y0) * (y1 - y0) + (z1 - z0) * (z1 - z0));
    if (len > 0 && (shortest == 0 || len < shortest)) shortest = len;
  }
  return {measure, shortest};
}

// The surface of a model with volumes is the boundary of its volumes: surfaces,
// curves and points that bound no volume (a STEP file's construction surfaces or a
// second, unsewn copy of the faces, as in s09o_bridge of the HexMe set: 15 copies of
// each corner) are removed before meshing, or their triangles would overlap the solid's.
// A model without volumes keeps everything.
void keep_only_volume_boundaries() {
  gmsh::vectorpair volumes;
  gmsh::model::getEntities(volumes, 3);
  if (volumes.empty()) return;
  std::set<std::pair<int, int>> keep(volumes.begin(), volumes.end());
  gmsh::vectorpair level = volumes;
  for (int d = 2; d >= 0 && !level.empty(); --d) {
    gmsh::vectorpair below;
    gmsh::model::getBoundary(level, below, false, false, false);
    level.clear();
    for (auto e : below) {
      e.second = std::abs(e.second);
      if (keep.insert(e).second) level.push_back(e);
    }
  }
  gmsh::vectorpair all, stray;
  gmsh::model::getEntities(all);
  for (const auto& e : all)
    if (!keep.count(e)) stray.push_back(e);
  if (stray.empty()) return;
  // Higher dimensions first: an entity is removed only once nothing uses it.
  std::stable_sort(stray.begin(), stray.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  gmsh::model::removeEntities(stray, false);
}

// The elements of the mesh's own dimension (a model without volumes meshed at dim 3
// yields triangles only): their count and that dimension.
std::pair<long, int> element_count(const RawMesh& m) {
  if (!m.tets.empty()) return {static_cast<long>(m.tets.size()), 3};
  return {static_cast<long>(m.triangles.size()), 2};
}

}  // namespace

RawMesh mesh_geo_file(const std::string& path, const ReadOptions& opt) {
  if (opt.dim != 2 && opt.dim != 3)
    throw UsageError("mesh dimension must be 2 or 3, got " + std::to_string(opt.dim));
  if (!std::isfinite(opt.size)) throw UsageError("mesh size must be a finite number");
  check_input_file(path);
  GmshSession session;
  std::optional<ScopedModel> model;
  StdoutCapture capture;
  run_gmsh(session, path, "read", [&] {
    model.emplace();
    gmsh::open(path);
    if (!is_cad_file(path)) return;
    // OpenCASCADE may reject a file without gmsh logging an error.
    gmsh::vectorpair entities;
    gmsh::model::getEntities(entities);
    if (entities.empty()) {
      const std::string why = capture.finish();
      session.fail(path, "read", why.empty() ? "no geometry found" : why + " (no geometry found)");
    }
  });
  RawMesh mesh;
  run_gmsh(session, path, "mesh", [&] {
    if (opt.dim == 2) keep_only_volume_boundaries();
    const ScopedOptions sizes;
    double size = opt.size;
    const double relative = opt.size_relative;
    std::string rule = size > 0 ? "the size given" : "";
    bool cad_default = false;  // the size comes from default_cad_size
    auto model_diagonal = [] {
      double x0, y0, z0, x1, y1, z1;
      gmsh::model::getBoundingBox(-1, -1, x0, y0, z0, x1, y1, z1);
      return std::sqrt((x1 - x0) * (x1 - x0) + (y1 - y0) * (y1 - y0) + (z1 - z0) * (z1 - z0));
    };
    // `occ` false: the model may be of the built-in kernel (cad_measures).
    auto use_cad_default = [&](double diagonal, bool occ) {
      const auto [measure, shortest] = cad_measures(opt.dim, occ);
      const CadSize c = default_cad_size(opt.dim, measure, diagonal, shortest);
      size = c.size;
      rule = c.rule;
      cad_default = true;
    };
    if (!(size > 0) && (relative > 0 || is_cad_file(path))) {
      const double diagonal = model_diagonal();
      if (relative > 0) {
        size = relative * diagonal;
        rule = "the fraction of the diagonal given";
      } else {
        use_cad_default(diagonal, true);
      }
    }
    // Set after open() so that they win over the file's own Mesh.* settings. Point
    // sizes are switched off too: otherwise a size larger than the file's could not
    // coarsen the mesh. Size fields in the file may still refine down to size / 4.
    auto set_size = [](double h) {
      gmsh::option::setNumber("Mesh.MeshSizeMax", h);
      gmsh::option::setNumber("Mesh.MeshSizeMin", h / 4);
      gmsh::option::setNumber("Mesh.MeshSizeFromPoints", 0);
    };
    auto mesh_again = [&] {
      set_size(size);
      gmsh::model::mesh::clear();
      gmsh::model::mesh::generate(opt.dim);
      mesh = extract_mesh(path);
    };
    if (size > 0) set_size(size);
    gmsh::model::mesh::generate(opt.dim);
    mesh = extract_mesh(path);
    std::string too_coarse;  // the file's own sizes gave fewer elements than opt.min_elements
    if (!(size > 0) && opt.min_elements > 0) {
      const auto [own, own_dim] = element_count(mesh);
      if (own > 0 && own < opt.min_elements) {
        // The CAD default (its budget checked below), not the budget's floor: the quad
        // and hex meshes of s01o, s02o and s03o are valid at it, and at the floor (5,000
        // tets) two of the three hex meshes fold.
        use_cad_default(model_diagonal(), false);
        too_coarse = kOwnSizesTooCoarse + std::to_string(own) + (own_dim == 3 ? " tetrahedra" : " triangles") +
                     ", under " + std::to_string(opt.min_elements) + "; meshed again at ";
        mesh_again();
      }
    }
    // The CAD default's budget, checked on the mesh itself (the estimate from the model's
    // measure is not always available, and curvature or small features make gmsh
    // refine): outside it by more than a quarter, mesh once more at the size the count
    // says.
    const auto [count, mesh_dim] = element_count(mesh);
    if (cad_default && count > 0 && (count > 1.25 * kCadMaxElements || count < kCadMinElements / 1.25)) {
      const bool too_many = count > kCadMaxElements;
      size *= std::pow(count / static_cast<double>(too_many ? kCadMaxElements : kCadMinElements), 1.0 / mesh_dim);
      rule = budget_rule(too_many);
      mesh_again();
    }
    mesh.mesh_size = size > 0 ? size : 0;
    mesh.mesh_size_rule = size > 0 ? too_coarse + rule : "the .geo file's own sizes";
  });
  return mesh;
}

RawMesh mesh_geo_source(const std::string& geo_source, const ReadOptions& opt,
                        const std::string& name) {
  const TempFile file(geo_source, ".geo");
  try {
    RawMesh mesh = mesh_geo_file(file.path(), opt);
    mesh.source = name;
    return mesh;
  } catch (const InputError& e) {
    // Name the source, not the temporary file, in the message.
    std::string msg = e.what();
    replace_all(msg, file.path(), name);
    replace_all(msg, std::filesystem::path(file.path()).filename().string(), name);
    throw InputError(msg);
  }
}

}  // namespace skewframe
